#pragma once
// Welding points that corefinement rounded to within a few ulps of each other.
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// Per point, the lowest-indexed point within `eps` of it (transitively): corefinement rounds its
/// intersection points to doubles, and two of them, or one and a vertex, can land within a few
/// ulps or on each other, which TetGen cannot mesh.
std::vector<int> close_points(const std::vector<Vec3>& p, double eps);

}  // namespace coremorph::detail
