#pragma once
// The points region growth's triangulation gets inside its parts: a hexagonal lattice, kept off
// the contours. No CGAL here.
#include <vector>

#include "coremorph/region_morph.hpp"

namespace coremorph::detail {

/// Whether a point of winding number `winding` is inside under `rule`.
inline bool filled(int winding, FillRule rule) { return rule == FillRule::EvenOdd ? (winding & 1) != 0 : winding != 0; }

/// Points of a hexagonal lattice of spacing h inside the parts (in A or in B, not both: the core
/// needs no points, its triangles never move), none nearer than 0.45·h to a contour.
std::vector<Vec2> part_lattice(const Region& A, const Region& B, FillRule fa, FillRule fb, double h);

}  // namespace coremorph::detail
