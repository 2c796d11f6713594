#pragma once
// Levels of a field u in (0, 1) that is linear on each triangle, kept as logits
// λ = log(u / (1 − u)): in a long stem fed from one end u is within 1e-12 of 1, where u itself
// has no digits left to order the levels by, while λ and 1 − u keep them.
//
// level_fraction gives where level s lies between levels a and b in u (the triangles are linear
// in u, not in λ). SublevelArea is the area of {u ≤ s} as a function of the level, and its
// inverse. Inside one triangle with corner values u0 ≤ u1 ≤ u2 and area a the swept area is
// a·(s−u0)²/((u1−u0)(u2−u0)) up to u1 and a·(1 − (u2−s)²/((u2−u0)(u2−u1))) up to u2, so the
// total is a quadratic in u between consecutive corner values (the knots). It is evaluated
// exactly at every knot and half-way between, by a sweep that sums only the triangles the
// level crosses (summing expanded coefficients instead cancels catastrophically where corner
// values nearly coincide), and each piece keeps its three values.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace coremorph::detail {

/// u from its logit: exact for u ≤ ½; complement(λ) = 1 − u, exact for u ≥ ½.
inline double from_logit(double l) { return 1.0 / (1.0 + std::exp(-l)); }
inline double complement(double l) { return 1.0 / (1.0 + std::exp(l)); }

/// A level three ways: its logit, u and 1 − u (computed once, read by many fractions).
struct Level {
  double l = 0, u = 0.5, w = 0.5;
};
inline Level level_of(double l) { return {l, from_logit(l), complement(l)}; }

/// The fraction (s − a) / (b − a) in u (a ≠ b), clamped to [0, 1].
inline double level_fraction(const Level& a, const Level& b, const Level& s) {
  const double f = std::min({a.l, b.l, s.l}) >= 0 ? (a.w - s.w) / (a.w - b.w)  // all above ½: 1 − u keeps the digits
                                                  : (s.u - a.u) / (b.u - a.u);
  return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : (s.l >= b.l ? 1.0 : 0.0);
}
inline double level_fraction(double a, double b, double s) { return level_fraction(level_of(a), level_of(b), level_of(s)); }

/// The logit half-way in u between levels a and b.
inline double level_between(double a, double b) {
  if (std::min(a, b) >= 0) {
    const double w = 0.5 * (complement(a) + complement(b));
    return std::log1p(-w) - std::log(w);
  }
  const double u = 0.5 * (from_logit(a) + from_logit(b));
  return std::log(u) - std::log1p(-u);
}

class SublevelArea {
 public:
  /// corners: per triangle its levels (logits λ0 ≤ λ1 ≤ λ2); areas: per triangle.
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
    std::vector<std::array<Level, 3>> at(n);
    for (std::size_t t = 0; t < n; ++t)
      for (int k = 0; k < 3; ++k) at[t][std::size_t(k)] = level_of(corners[t][std::size_t(k)]);
    auto partial = [&](double s) {
      const Level level = level_of(s);
      double sum = 0;
      for (std::size_t t : active) sum += areas[t] * share_below(at[t], level);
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
      values_[k][2] = k + 1 < knots_.size() ? whole + partial(level_between(x, knots_[k + 1])) : values_[k][1];
    }
  }

  double total() const { return total_; }

  /// Area of {u ≤ s} (s a logit).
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
  // The share of a triangle below level s: the triangle v0, P1, P3 (fractions along 01 and 02)
  // up to λ1, the whole less the one at v2 above.
  static double share_below(const std::array<Level, 3>& c, const Level& s) {
    if (s.l <= c[0].l) return 0.0;
    if (s.l >= c[2].l) return 1.0;
    const double v = s.l <= c[1].l
                         ? (c[1].l > c[0].l ? level_fraction(c[0], c[1], s) * level_fraction(c[0], c[2], s) : 0.0)
                         : 1.0 - level_fraction(c[2], c[1], s) * level_fraction(c[2], c[0], s);
    return std::clamp(v, 0.0, 1.0);
  }
  // The quadratic on [knot k, knot k+1) through its value at the knot, half-way (in u) and just
  // below the next knot (Lagrange form in the fraction of u).
  double piece(std::size_t k, double s) const {
    const double x0 = knots_[k], x1 = knots_[k + 1];
    const double r = level_fraction(x0, x1, s);
    const double f0 = values_[k][1], fm = values_[k][2], f1 = values_[k + 1][0];
    const double v = f0 * (2 * r - 1) * (r - 1) + fm * 4 * r * (1 - r) + f1 * r * (2 * r - 1);
    return std::clamp(v, std::min(f0, f1), std::max(f0, f1));
  }

  std::vector<double> knots_;
  std::vector<std::array<double, 3>> values_;  ///< per knot: left limit, value, value half-way to the next
  double total_ = 0;
};

}  // namespace coremorph::detail
