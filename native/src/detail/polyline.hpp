#pragma once
// An open polyline with cumulative arc length, for arc-length lookups along chains and spines.
#include <algorithm>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

struct Polyline {
  std::vector<Vec2> pts;
  std::vector<double> cum;  ///< cum[i]: arc length from pts[0] to pts[i]

  Polyline() = default;
  explicit Polyline(std::vector<Vec2> points) : pts(std::move(points)) { update(); }

  void update() {
    cum.assign(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + distance(pts[i - 1], pts[i]);
  }
  double length() const { return cum.empty() ? 0.0 : cum.back(); }

  /// Index i of the segment [i, i+1] that holds arc length s (clamped to the polyline).
  std::size_t segment_at(double s) const {
    if (pts.size() < 2) return 0;
    auto it = std::upper_bound(cum.begin(), cum.end(), s);
    std::size_t i = it == cum.begin() ? 0 : std::size_t(it - cum.begin()) - 1;
    return std::min(i, pts.size() - 2);
  }

  /// segment_at(s), searched outward from segment `hint` (which is updated): sweeping along
  /// monotone positions then costs O(1) per query instead of O(log n).
  std::size_t segment_near(double s, std::size_t& hint) const {
    if (pts.size() < 2) return 0;
    const std::size_t last = pts.size() - 2;  // segments 0..last; cum has last + 2 entries
    std::size_t lo = std::min(hint, last), hi = lo + 1, step = 1;
    if (cum[lo] <= s) {  // gallop forward until cum[hi] > s
      while (hi <= last && cum[hi] <= s) lo = hi, hi = std::min(last + 1, lo + (step *= 2));
    } else {             // gallop backward until cum[lo] <= s
      hi = lo;
      while (lo > 0 && cum[lo] > s) hi = lo, lo = lo > (step *= 2) ? lo - step : 0;
    }
    auto it = std::upper_bound(cum.begin() + lo, cum.begin() + hi, s);
    std::size_t i = it == cum.begin() ? 0 : std::size_t(it - cum.begin()) - 1;
    return hint = std::min(std::max(i, lo), last);
  }

  /// The point at arc length s. A vertex's own arc length gives that vertex exactly.
  Vec2 point_at(double s) const {
    if (pts.size() < 2) return pts.empty() ? Vec2{} : pts[0];
    return point_on_segment(segment_at(s), s);
  }
  Vec2 point_at(double s, std::size_t& hint) const {
    if (pts.size() < 2) return pts.empty() ? Vec2{} : pts[0];
    return point_on_segment(segment_near(s, hint), s);
  }
  Vec2 point_on_segment(std::size_t i, double s) const {
    double len = cum[i + 1] - cum[i];
    double u = len > 0 ? std::clamp((s - cum[i]) / len, 0.0, 1.0) : 0.0;
    return lerp(pts[i], pts[i + 1], u);
  }
};

}  // namespace coremorph::detail
