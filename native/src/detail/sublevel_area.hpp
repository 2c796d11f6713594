#pragma once
// The area of {u ≤ s} for a field u that is linear on each triangle, as a function of s, and
// its inverse. Inside one triangle with corner values u0 ≤ u1 ≤ u2 and area a the swept area is
// a·(s−u0)²/((u1−u0)(u2−u0)) up to u1 and a·(1 − (u2−s)²/((u2−u0)(u2−u1))) up to u2, so the
// total is a quadratic between consecutive corner values (the knots). It is evaluated exactly
// at every knot and half-way between, by a sweep that sums only the triangles the level
// crosses (summing expanded coefficients instead cancels catastrophically where corner values
// nearly coincide), and each piece keeps its three values.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace coremorph::detail {

class SublevelArea {
 public:
  /// corners: per triangle (u0, u1, u2) sorted ascending; areas: per triangle.
  SublevelArea(const std::vector<std::array<double, 3>>& corners, const std::vector<double>& areas) {
    const std::size_t n = corners.size();
    for (std::size_t t = 0; t < n; ++t) {
      total_ += areas[t];
      for (double u : corners[t]) knots_.push_back(u);
    }
    std::sort(knots_.begin(), knots_.end());
    knots_.erase(std::unique(knots_.begin(), knots_.end()), knots_.end());
    // Evaluation points in order: knot 0, mid 0, knot 1, mid 1, …; each knot's value is taken
    // just below it (left limit) and at it.
    std::vector<std::size_t> by_start(n), by_end(n);
    for (std::size_t t = 0; t < n; ++t) by_start[t] = by_end[t] = t;
    std::sort(by_start.begin(), by_start.end(), [&](auto a, auto b) { return corners[a][0] < corners[b][0]; });
    std::sort(by_end.begin(), by_end.end(), [&](auto a, auto b) { return corners[a][2] < corners[b][2]; });
    std::vector<std::size_t> active, slot(n, 0);
    std::size_t next_start = 0, next_end = 0;
    double whole = 0;  // area of the triangles with u2 ≤ the level
    auto partial = [&](double s) {
      double sum = 0;
      for (std::size_t t : active) sum += areas[t] * share_below(corners[t], s);
      return sum;
    };
    values_.resize(knots_.size());
    for (std::size_t k = 0; k < knots_.size(); ++k) {
      const double x = knots_[k];
      // Left limit at x: triangles entered below x, none left yet at x.
      const double left = whole + partial(x);
      // At x: triangles with u2 == x are whole; those with u0 == x join (share 0 there).
      for (; next_end < n && corners[by_end[next_end]][2] <= x; ++next_end) {
        const std::size_t t = by_end[next_end];
        whole += areas[t];
        if (corners[t][0] < x) {  // it was active: swap-remove
          const std::size_t i = slot[t];
          active[i] = active.back(), slot[active[i]] = i, active.pop_back();
        }
      }
      for (; next_start < n && corners[by_start[next_start]][0] <= x; ++next_start) {
        const std::size_t t = by_start[next_start];
        if (corners[t][2] > x) slot[t] = active.size(), active.push_back(t);
      }
      values_[k][0] = left;
      values_[k][1] = whole + partial(x);
      values_[k][2] = k + 1 < knots_.size() ? whole + partial(0.5 * (x + knots_[k + 1])) : values_[k][1];
    }
  }

  double total() const { return total_; }

  /// Area of {u ≤ s}.
  double at(double s) const {
    auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
    if (it == knots_.begin()) return 0.0;
    const std::size_t k = std::size_t(it - knots_.begin()) - 1;
    if (k + 1 == knots_.size()) return total_;
    return piece(k, s);
  }

  /// The least level s whose sublevel set holds `share` of the area (share in (0,1)).
  double level_for(double share) const {
    const double want = share * total_;
    if (knots_.empty()) return 0.0;
    // The first knot whose value (at it) reaches `want`; the level is at it or in the piece before.
    std::size_t lo = 0, hi = knots_.size() - 1;
    if (values_[hi][1] < want) return knots_[hi];
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (values_[mid][1] >= want) hi = mid;
      else lo = mid + 1;
    }
    if (lo == 0 || values_[lo][0] < want) return knots_[lo];  // reached by the jump at the knot
    double a = knots_[lo - 1], b = knots_[lo];
    for (int k = 0; k < 60 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++k) {
      const double m = 0.5 * (a + b);
      (piece(lo - 1, m) >= want ? b : a) = m;
    }
    return b;
  }

 private:
  static double share_below(const std::array<double, 3>& u, double s) {
    if (s <= u[0]) return 0.0;
    if (s >= u[2]) return 1.0;
    const double v = s <= u[1] ? (u[1] > u[0] ? (s - u[0]) * (s - u[0]) / ((u[1] - u[0]) * (u[2] - u[0])) : 0.0)
                               : 1.0 - (u[2] - s) * (u[2] - s) / ((u[2] - u[1]) * (u[2] - u[0]));
    return std::clamp(v, 0.0, 1.0);
  }
  // The quadratic on [knot k, knot k+1) through its value at the knot, half-way and just below
  // the next knot (Lagrange form on the unit interval).
  double piece(std::size_t k, double s) const {
    const double x0 = knots_[k], x1 = knots_[k + 1];
    const double r = std::clamp((s - x0) / (x1 - x0), 0.0, 1.0);
    const double f0 = values_[k][1], fm = values_[k][2], f1 = values_[k + 1][0];
    const double v = f0 * (2 * r - 1) * (r - 1) + fm * 4 * r * (1 - r) + f1 * r * (2 * r - 1);
    return std::clamp(v, std::min(f0, f1), std::max(f0, f1));
  }

  std::vector<double> knots_;
  std::vector<std::array<double, 3>> values_;  ///< per knot: left limit, value, value half-way to the next
  double total_ = 0;
};

}  // namespace coremorph::detail
