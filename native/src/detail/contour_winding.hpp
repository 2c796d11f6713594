#pragma once
// Winding numbers of points with respect to a set of closed contours, with the edges bucketed
// by rows so that a query reads only the edges that span its height.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

class ContourWinding {
 public:
  explicit ContourWinding(const std::vector<std::vector<Vec2>>& contours) {
    std::size_t edges = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& c : contours)
      for (const Vec2& p : c) lo = std::min(lo, p.y), hi = std::max(hi, p.y), ++edges;
    if (edges == 0) return;
    lo_ = lo, rows_ = int(std::clamp(std::sqrt(double(edges)), 1.0, 4096.0));
    step_ = hi > lo ? (hi - lo) / rows_ : 1.0;
    std::vector<std::int32_t> count(std::size_t(rows_) + 1, 0);
    for (const auto& c : contours)
      for (std::size_t i = 0, n = c.size(); i < n; ++i) {
        a_.push_back(c[i]), b_.push_back(c[(i + 1) % n]);
        auto [r0, r1] = span(c[i].y, c[(i + 1) % n].y);
        for (int r = r0; r <= r1; ++r) ++count[std::size_t(r) + 1];
      }
    for (int r = 0; r < rows_; ++r) count[std::size_t(r) + 1] += count[std::size_t(r)];
    start_ = count;
    items_.resize(std::size_t(count.back()));
    for (std::size_t e = 0; e < a_.size(); ++e) {
      auto [r0, r1] = span(a_[e].y, b_[e].y);
      for (int r = r0; r <= r1; ++r) items_[std::size_t(count[std::size_t(r)]++)] = std::int32_t(e);
    }
  }

  /// The winding number at p (contours counter-clockwise wind +1 around their inside). p should
  /// not lie on an edge; there the answer is that of one side.
  int at(Vec2 p) const {
    if (a_.empty()) return 0;
    const int r = row(p.y);
    int w = 0;
    for (std::int32_t k = start_[std::size_t(r)]; k < start_[std::size_t(r) + 1]; ++k) {
      const Vec2 a = a_[std::size_t(items_[std::size_t(k)])], b = b_[std::size_t(items_[std::size_t(k)])];
      if ((a.y > p.y) == (b.y > p.y)) continue;
      const double side = cross(b - a, p - a);  // > 0: p left of the edge a→b
      if (b.y > a.y && side > 0) ++w;           // upward, p to its left
      else if (b.y < a.y && side < 0) --w;      // downward, p to its right
    }
    return w;
  }

 private:
  int row(double y) const { return int(std::clamp(std::floor((y - lo_) / step_), 0.0, double(rows_ - 1))); }
  std::pair<int, int> span(double y0, double y1) const { return std::minmax(row(y0), row(y1)); }

  double lo_ = 0, step_ = 1;
  int rows_ = 1;
  std::vector<Vec2> a_, b_;
  std::vector<std::int32_t> start_, items_;
};

}  // namespace coremorph::detail
