#pragma once
// The CGAL-backed steps of the 2D morph (exact Boolean operations, simplicity checks).
// Only plain Vec2 arrays cross this header, so no CGAL type leaks into other units.
#include <string>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

/// Throws InputError naming `which` if the polygon self-intersects.
void check_simple(const std::vector<Vec2>& polygon, const std::string& which);

/// Components of A∩B (regularized, exact-constructions kernel), each as its outer boundary
/// in counter-clockwise order. A, B: simple counter-clockwise polygons.
std::vector<std::vector<Vec2>> intersect(const std::vector<Vec2>& A, const std::vector<Vec2>& B);

}  // namespace coremorph::detail
