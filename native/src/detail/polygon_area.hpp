#pragma once
// The signed area of a closed polygon (counter-clockwise positive), by the shoelace formula.
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

inline double signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

}  // namespace coremorph::detail
