#pragma once
// Closed planar outlines for the tests: an axis-aligned rectangle and a regular polygon round a
// circle, both counter-clockwise.
#include <cmath>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::test_inputs {

inline std::vector<Vec2> rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

inline std::vector<Vec2> circle(double r, Vec2 c, int n = 64) {
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) p.push_back({c.x + r * std::cos(2 * M_PI * k / n), c.y + r * std::sin(2 * M_PI * k / n)});
  return p;
}

}  // namespace coremorph::test_inputs
