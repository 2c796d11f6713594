#pragma once
// Levels of a field u in (0, 1) that is linear on each simplex (triangle or tetrahedron), kept
// as logits λ = log(u / (1 − u)): in a long stem fed from one end u is within 1e-12 of 1, where
// u itself has no digits left to order the levels by, while λ and 1 − u keep them.
//
// level_fraction gives where level s lies between levels a and b in u (the simplices are linear
// in u, not in λ). SublevelMeasure is the area (triangles) or volume (tetrahedra) of {u ≤ s} as
// a function of the level, and its inverse. Inside one triangle with corner values
// u0 ≤ u1 ≤ u2 and area a the swept area is a·(s−u0)²/((u1−u0)(u2−u0)) up to u1 and
// a·(1 − (u2−s)²/((u2−u0)(u2−u1))) up to u2, so the total is a quadratic in u between
// consecutive corner values (the knots); in a tetrahedron it is a cubic. The total is evaluated
// exactly at every knot and at the points between that fix the polynomial, by a sweep that sums
// only the simplices the level crosses (summing expanded coefficients instead cancels
// catastrophically where corner values nearly coincide).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "coremorph/polygon_morph.hpp"
#include "detail/logit_field.hpp"
#include "detail/parallel.hpp"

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

/// Where level s lies from level a to level b (a below b), as the fraction from each end, each
/// with its own digits. A point less than 1e-9 of the edge from an end is put on that end: one a
/// few ulps from it lies off its edge by about as much, in a direction that depends on the edge,
/// and neighbouring faces of a frame would cross there. Any points on the edges give a frame
/// without crossings, as long as every tetrahedron (or triangle) round an edge agrees on its point.
struct EdgeFraction {
  double from_a = 0, from_b = 1;
  /// The coordinate at this fraction between coordinates p (at a) and q (at b).
  double at(double p, double q) const { return from_a <= 0.5 ? p + from_a * (q - p) : q + from_b * (p - q); }
};
/// u(b) − u(a) for levels a ≤ b, from the side where u keeps its digits.
inline double rise_in_u(const Level& a, const Level& b) { return std::min(a.l, b.l) >= 0 ? a.w - b.w : b.u - a.u; }

inline EdgeFraction level_fractions(const Level& a, const Level& b, const Level& s) {
  const double whole = rise_in_u(a, b), up = rise_in_u(a, s) / whole, down = rise_in_u(s, b) / whole;
  if (!(std::isfinite(up) && std::isfinite(down))) return s.l >= b.l ? EdgeFraction{1, 0} : EdgeFraction{0, 1};
  constexpr double kSnap = 1e-9;
  if (!(up > kSnap)) return {0, 1};
  if (!(down > kSnap)) return {1, 0};
  return {std::min(up, 1.0), std::min(down, 1.0)};
}

/// The logit at fraction r (in u) from level a to level b.
inline double level_at(double a, double b, double r) {
  if (std::min(a, b) >= 0) {
    const double w = (1 - r) * complement(a) + r * complement(b);
    return std::log1p(-w) - std::log(w);
  }
  const double u = (1 - r) * from_logit(a) + r * from_logit(b);
  return std::log(u) - std::log1p(-u);
}
/// The logit half-way in u between levels a and b.
inline double level_between(double a, double b) { return level_at(a, b, 0.5); }
/// The level at fraction r (in u) from level a to level b, with its u and 1 − u taken from the
/// interpolation itself (no exponentials): level_at's logit, and within an ulp or two of
/// level_of of it.
inline Level level_at(const Level& a, const Level& b, double r) {
  if (std::min(a.l, b.l) >= 0) {
    const double w = (1 - r) * a.w + r * b.w;
    return {std::log1p(-w) - std::log(w), 1 - w, w};
  }
  const double u = (1 - r) * a.u + r * b.u;
  return {std::log(u) - std::log1p(-u), u, 1 - u};
}

/// A triangle's corner levels (ascending) with the reciprocals of their differences in u and in
/// 1 − u, so that the share of it below a level is a few products.
struct TriangleLevels {
  TriangleLevels(const std::array<Level, 3>& c) : at(c) {
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, lo = std::min(i, j), hi = std::max(i, j);
      inv_u[std::size_t(i)] = 1.0 / (c[std::size_t(hi)].u - c[std::size_t(lo)].u);
      inv_w[std::size_t(i)] = 1.0 / (c[std::size_t(lo)].w - c[std::size_t(hi)].w);
    }
  }
  std::array<Level, 3> at;
  std::array<double, 3> inv_u, inv_w;  // of pairs 01, 12, 02 (index i: corners i and i + 1 mod 3)
};

/// N = 3: areas of triangles; N = 4: volumes of tetrahedra.
template <std::size_t N>
class SublevelMeasure {
  static_assert(N == 3 || N == 4, "triangles or tetrahedra");
  static constexpr std::size_t kLast = N - 1;
  using Corners = std::conditional_t<N == 3, TriangleLevels, std::array<Level, N>>;

  // Simplices from which a table's sorts run side by side on the pool's threads: a smaller one
  // would wait longer for the pool than they take.
  static constexpr std::size_t kSideBySide = 20000;

  // What every sweep reads, made once: the simplices in order of their first and of their last
  // corner, and their corners as levels.
  struct Order {
    std::vector<std::size_t> by_start, by_end;
    std::vector<std::array<Level, N>> at;
    // levels: those of the distinct corner values, ascending; rank: per corner (simplex t,
    // corner k at N·t + k) the index of its value among them.
    Order(const std::vector<std::array<double, N>>& corners, const std::vector<Level>& levels, const std::vector<std::uint32_t>& rank)
        : by_start(corners.size()), by_end(corners.size()), at(corners.size()) {
      const std::size_t n = corners.size();
      for (std::size_t t = 0; t < n; ++t) by_start[t] = by_end[t] = t;
      // The two orders and the levels are independent: made side by side, each as it would be alone.
      parallel_for(3, n >= kSideBySide ? 1 : 3, [&](std::size_t job) {
        if (job == 0) std::sort(by_start.begin(), by_start.end(), [&](auto a, auto b) { return corners[a][0] < corners[b][0]; });
        if (job == 1) std::sort(by_end.begin(), by_end.end(), [&](auto a, auto b) { return corners[a][kLast] < corners[b][kLast]; });
        if (job == 2)
          for (std::size_t t = 0; t < n; ++t)
            for (std::size_t k = 0; k < N; ++k) at[t][k] = levels[rank[N * t + k]];
      });
    }
  };

  // The measure of {u ≤ y} for rising y: the simplices the level crosses are kept in a list,
  // those wholly below it summed once.
  class Sweep {
   public:
    Sweep(const Order& order, const std::vector<std::array<double, N>>& corners, const std::vector<double>& areas)
        : corners_(corners), areas_(areas), by_start_(order.by_start), by_end_(order.by_end), at_(order.at),
          slot_(corners.size(), 0), state_(corners.size(), 0) {}
    // Moves the level up to y: simplices whose last corner is below y (or at it, inclusive) are
    // whole, those whose first is are crossed (a simplex between two evaluation points goes
    // straight to whole).
    void advance(double y, bool inclusive) {
      const std::size_t n = corners_.size();
      auto below = [&](double c) { return inclusive ? c <= y : c < y; };
      for (; next_end_ < n && below(corners_[by_end_[next_end_]][kLast]); ++next_end_) {
        const std::size_t t = by_end_[next_end_];
        whole_ += areas_[t];
        if (state_[t] == 1) {  // swap-remove
          const std::size_t i = slot_[t];
          active_[i] = active_.back(), slot_[active_[i].simplex] = i, active_.pop_back();
        }
        state_[t] = 2;
      }
      for (; next_start_ < n && below(corners_[by_start_[next_start_]][0]); ++next_start_) {
        const std::size_t t = by_start_[next_start_];
        if (state_[t] == 0) state_[t] = 1, slot_[t] = active_.size(), active_.push_back({t, areas_[t], at_[t]});
      }
    }
    /// Whether advance(y, inclusive) would leave the sweep as it is.
    bool still(double y, bool inclusive) const {
      const std::size_t n = corners_.size();
      auto below = [&](double c) { return inclusive ? c <= y : c < y; };
      return !(next_end_ < n && below(corners_[by_end_[next_end_]][kLast])) &&
             !(next_start_ < n && below(corners_[by_start_[next_start_]][0]));
    }
    /// The measure at each of `count` levels at which the sweep stands still, in one
    /// pass over the crossed simplices: the same sums, in the same order, as one pass per level.
    static constexpr std::size_t kBatch = 8;  ///< levels per pass at most
    void measure(const Level* const* level, std::size_t count, double* const* out) const {
      std::array<double, kBatch> sum;
      for (std::size_t j = 0; j < count; ++j) sum[j] = whole_;
      for (const Active& a : active_)
        for (std::size_t j = 0; j < count; ++j) sum[j] += a.size * share_below(a.at, *level[j]);
      for (std::size_t j = 0; j < count; ++j) *out[j] = sum[j];
    }

   private:
    struct Active {  // a crossed simplex, copied so that a measure reads one array in order
      Active(std::size_t t, double size_, const std::array<Level, N>& at_) : simplex(t), size(size_), at(at_) {}
      std::size_t simplex;
      double size;
      Corners at;
    };
    const std::vector<std::array<double, N>>& corners_;
    const std::vector<double>& areas_;
    const std::vector<std::size_t>&by_start_, &by_end_;
    const std::vector<std::array<Level, N>>& at_;
    std::vector<std::size_t> slot_;
    std::vector<Active> active_;
    std::vector<char> state_;  // 0 not reached, 1 crossed by the level, 2 wholly below it
    std::size_t next_start_ = 0, next_end_ = 0;
    double whole_ = 0;  // size of the simplices wholly below the level
  };

 public:
  /// The share of one simplex below level s, its corner levels ascending: the one formula the
  /// tables and a direct sum over simplices (the outline engine's AreaShares) both use.
  static double simplex_share_below(const std::array<Level, N>& corners, const Level& s) { return share_below(corners, s); }
  static double simplex_share_below(const TriangleLevels& corners, const Level& s) { return share_below(corners, s); }

  /// corners: per simplex its levels (logits, sorted ascending); sizes: per simplex. With
  /// max_knots > 0, at most that many of the corner values (evenly spread in rank, the first and
  /// last kept) are knots: the measure is exact at them and interpolated between, and the sweep
  /// costs that many passes over the simplices the level crosses instead of one per corner value.
  SublevelMeasure() = default;  ///< of nothing
  SublevelMeasure(const std::vector<std::array<double, N>>& corners, const std::vector<double>& areas,
                  std::size_t max_knots = 0) {
    const std::size_t n = corners.size();
    // The distinct corner values, and their levels (each made once), from one sort of the
    // corners, which also ranks each corner among them.
    std::vector<std::pair<double, std::uint32_t>> sorted(N * n);
    for (std::size_t t = 0; t < n; ++t) {
      total_ += areas[t];
      for (std::size_t k = 0; k < N; ++k) sorted[N * t + k] = {corners[t][k], std::uint32_t(N * t + k)};
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<double> values;
    std::vector<std::uint32_t> rank(N * n);
    for (const auto& [value, slot] : sorted) {
      if (values.empty() || value != values.back()) values.push_back(value);
      rank[slot] = std::uint32_t(values.size() - 1);
    }
    std::vector<Level> levels(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) levels[i] = level_of(values[i]);
    if (max_knots >= 2 && values.size() > max_knots) {
      for (std::size_t i = 0; i < max_knots; ++i) {
        const std::size_t k = i * (values.size() - 1) / (max_knots - 1);
        knots_.push_back(values[k]), knot_levels_.push_back(levels[k]);
      }
    } else {
      knots_ = values, knot_levels_ = levels;
    }
    sweep_values(corners, areas, Order(corners, levels, rank));
  }

  double total() const { return total_; }

  /// Size of {u ≤ s} (s a logit).
  double at(double s) const {
    auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
    if (it == knots_.begin()) return 0.0;
    const std::size_t k = std::size_t(it - knots_.begin()) - 1;
    if (k + 1 == knots_.size()) return total_;
    return piece(k, s);
  }

  /// The least level s whose sublevel set holds `share` of the total (share in (0,1)).
  double level_for(double share) const { return level_for_share(share).l; }
  /// The same with its u and 1 − u.
  Level level_for_share(double share) const {
    const double want = share * total_;
    if (knots_.empty()) return level_of(0.0);
    // The first knot whose value (at it) reaches `want`; the level is at it or in the piece before.
    std::size_t lo = 0, hi = knots_.size() - 1;
    if (values_[hi][1] < want) return knot_levels_[hi];
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (values_[mid][1] >= want) hi = mid;
      else lo = mid + 1;
    }
    if (lo == 0 || values_[lo][0] < want) return knot_levels_[lo];  // reached by the jump at the knot
    return level_at(knot_levels_[lo - 1], knot_levels_[lo], fraction_for(lo - 1, want));
  }

 private:
  // The table's values at the knots (and their left limits) and at the points inside each piece.
  void sweep_values(const std::vector<std::array<double, N>>& corners, const std::vector<double>& areas, const Order& order) {
    const std::size_t n = corners.size();
    // Evaluation points in order: knot 0, the points inside piece 0, knot 1, …; each knot's
    // value is taken at it, and its left limit is that less the simplices flat at it (the only
    // ones whose share jumps there).
    struct Task {
      Level s;
      double* out;
    };
    values_.resize(knots_.size());
    std::vector<Task> tasks;
    tasks.reserve((N - 1) * knots_.size());
    for (std::size_t k = 0; k < knots_.size(); ++k) {
      tasks.push_back({knot_levels_[k], &values_[k][1]});
      if (k + 1 < knots_.size())
        for (std::size_t i = 1; i + 1 < N; ++i)
          tasks.push_back({level_at(knot_levels_[k], knot_levels_[k + 1], double(i) / double(N - 1)), &values_[k][1 + i]});
    }
    // Tables are swept in contiguous runs of points, on several threads when some are free,
    // each run with its own sweep from the lowest level (advancing is cheap next to measuring).
    // A run's sums depend on where it starts (the crossed simplices are added in the order its
    // sweep left them), so the runs are fixed by the size alone, never by the thread count.
    constexpr std::size_t kRuns = 16, kSimplicesPerRun = 200;
    const std::size_t runs = std::min({kRuns, tasks.size(), std::max<std::size_t>(1, n / kSimplicesPerRun)});
    parallel_for(runs, 1, [&](std::size_t r) {
      Sweep sweep(order, corners, areas);
      std::array<const Level*, Sweep::kBatch> levels;
      std::array<double*, Sweep::kBatch> outs;
      for (std::size_t i = r * tasks.size() / runs, end = (r + 1) * tasks.size() / runs; i < end;) {
        sweep.advance(tasks[i].s.l, true);
        // The points up to the next corner value share this sweep's crossed simplices: a knot and
        // the points inside its piece, when every corner value is a knot.
        std::size_t count = 0;
        for (; i < end && count < levels.size() && (count == 0 || sweep.still(tasks[i].s.l, true)); ++i, ++count)
          levels[count] = &tasks[i].s, outs[count] = tasks[i].out;
        sweep.measure(levels.data(), count, outs.data());
      }
    });
    for (auto& v : values_) v[0] = v[1];
    for (std::size_t t = 0; t < n; ++t)
      if (corners[t][0] == corners[t][kLast]) {
        const auto k = std::lower_bound(knots_.begin(), knots_.end(), corners[t][0]);
        if (k != knots_.end() && *k == corners[t][0]) {
          double& left = values_[std::size_t(k - knots_.begin())][0];
          left = std::max(0.0, left - areas[t]);
        }
      }
    if (!knots_.empty())
      for (std::size_t i = 1; i + 1 < N; ++i) values_.back()[1 + i] = values_.back()[1];
  }

  // The share of a simplex below level s. A triangle: the triangle v0, P1, P3 (fractions along
  // 01 and 02) up to λ1, the whole less the one at v2 above. A tetrahedron: the corner
  // tetrahedron at v0 up to λ1, the whole less the one at v3 from λ2, and between them the prism
  // v0 E02 E03 | v1 E12 E13 as three tetrahedra, whose volumes are products of fractions.
  // The same for a triangle, from the reciprocals: the fraction from corner i towards j (i < j)
  // and from j down towards i, each in u below ½ and in 1 − u above, as level_fraction.
  static double share_below(const TriangleLevels& t, const Level& s) {
    const auto& c = t.at;
    if (s.l <= c[0].l) return 0.0;
    if (s.l >= c[2].l) return 1.0;
    // With c0 < s < c2 the least of the three levels each fraction compares is known: c0 for
    // those from or to corner 0, c1 for the one from 2 down to 1.
    auto clamped = [](double f, bool reached) { return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : (reached ? 1.0 : 0.0); };
    if (s.l <= c[1].l) {
      if (!(c[1].l > c[0].l)) return 0.0;
      const bool by_w = c[0].l >= 0;
      const double f01 = by_w ? (c[0].w - s.w) * t.inv_w[0] : (s.u - c[0].u) * t.inv_u[0];
      const double f02 = by_w ? (c[0].w - s.w) * t.inv_w[2] : (s.u - c[0].u) * t.inv_u[2];
      return std::clamp(clamped(f01, s.l >= c[1].l) * clamped(f02, s.l >= c[2].l), 0.0, 1.0);
    }
    const double f21 = c[1].l >= 0 ? (s.w - c[2].w) * t.inv_w[1] : (c[2].u - s.u) * t.inv_u[1];
    const double f20 = c[0].l >= 0 ? (s.w - c[2].w) * t.inv_w[2] : (c[2].u - s.u) * t.inv_u[2];
    return std::clamp(1.0 - clamped(f21, s.l >= c[1].l) * clamped(f20, s.l >= c[0].l), 0.0, 1.0);
  }
  static double share_below(const std::array<Level, N>& c, const Level& s) {
    if (s.l <= c[0].l) return 0.0;
    if (s.l >= c[kLast].l) return 1.0;
    auto f = [&](std::size_t i, std::size_t j) { return c[j].l > c[i].l ? level_fraction(c[i], c[j], s) : 1.0; };
    auto g = [&](std::size_t i, std::size_t j) { return level_fraction(c[i], c[j], s); };  // from the top corner down
    double v;
    if constexpr (N == 3) {
      v = s.l <= c[1].l ? (c[1].l > c[0].l ? g(0, 1) * g(0, 2) : 0.0) : 1.0 - g(2, 1) * g(2, 0);
    } else {
      if (s.l <= c[1].l) v = c[1].l > c[0].l ? g(0, 1) * g(0, 2) * g(0, 3) : 0.0;
      else if (s.l >= c[2].l) v = 1.0 - g(3, 2) * g(3, 1) * g(3, 0);
      else {
        const double f02 = f(0, 2), f03 = f(0, 3), f12 = f(1, 2), f13 = f(1, 3);
        v = f02 * f03 * (1 - f13) + f02 * f13 * (1 - f12) + f12 * f13;
      }
    }
    return std::clamp(v, 0.0, 1.0);
  }
  // The polynomial on [knot k, knot k+1) through its value at the knot, at the points inside
  // (equally spaced in u) and just below the next knot (Lagrange form in the fraction of u).
  double piece(std::size_t k, double s) const { return piece_at(k, level_fraction(knots_[k], knots_[k + 1], s)); }
  // The least fraction r in u of piece k where it reaches `want` (between its ends' values): the
  // quadratic's root for triangles (by the stable form), bisection for the cubic of tetrahedra
  // and where the root is not in the piece; no logits either way.
  double fraction_for(std::size_t k, double want) const {
    if constexpr (N == 3) {
      const double f0 = values_[k][1], fm = values_[k][2], f1 = values_[k + 1][0];
      const double qa = 2 * f0 - 4 * fm + 2 * f1, qb = -3 * f0 + 4 * fm - f1, qc = f0 - want;
      double r = -qc / qb;
      if (std::abs(qa) > 1e-12 * (std::abs(qb) + std::abs(qc))) {
        const double q = -0.5 * (qb + std::copysign(std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc)), qb));
        const double r1 = q / qa, r2 = qc / q;
        r = r1 >= 0 && r1 <= 1 ? (r2 >= 0 && r2 <= 1 ? std::min(r1, r2) : r1) : r2;
      }
      if (r >= 0 && r <= 1) return r;
    }
    double a = 0, b = 1;
    for (int i = 0; i < 56 && b - a > 1e-16; ++i) {
      const double m = 0.5 * (a + b);
      (piece_at(k, m) >= want ? b : a) = m;
    }
    return b;
  }
  // The same at fraction r in u of the piece.
  double piece_at(std::size_t k, double r) const {
    const double f0 = values_[k][1], f1 = values_[k + 1][0];
    double v;
    if constexpr (N == 3) {
      const double fm = values_[k][2];
      v = f0 * (2 * r - 1) * (r - 1) + fm * 4 * r * (1 - r) + f1 * r * (2 * r - 1);
    } else {
      const double fa = values_[k][2], fb = values_[k][3];  // at r = 1/3 and 2/3
      const double x = 3 * r;                                // nodes 0, 1, 2, 3
      v = -f0 * (x - 1) * (x - 2) * (x - 3) / 6 + fa * x * (x - 2) * (x - 3) / 2 - fb * x * (x - 1) * (x - 3) / 2 +
          f1 * x * (x - 1) * (x - 2) / 6;
    }
    return std::clamp(v, std::min(f0, f1), std::max(f0, f1));
  }

  std::vector<double> knots_;
  std::vector<Level> knot_levels_;
  std::vector<std::array<double, N>> values_;  ///< per knot: left limit, value, values inside the piece to the next
  double total_ = 0;
};

using SublevelArea = SublevelMeasure<3>;
using SublevelVolume = SublevelMeasure<4>;

/// A part's level at morph time t: the share of its measure shown is t (grown parts) or 1 − t
/// (absorbed), by the measure's inverse (even timing) or as the level itself (Level timing).
template <class Measure>
struct PartClock {
  bool absorbed;
  HarmonicTiming timing;
  Measure measure;
  double level(double t) const {
    const double share = absorbed ? 1.0 - t : t;
    if (share <= 0) return -2 * kLogitBound;  // exact ends: nothing of the part, or all of it
    if (share >= 1) return 2 * kLogitBound;
    return timing == HarmonicTiming::Level ? logit(share) : measure.level_for(share);
  }
  /// The same with its u and 1 − u (interpolated with the table's, not made again from the logit).
  Level shown_level(double t) const {
    const double share = absorbed ? 1.0 - t : t;
    if (share <= 0) return level_of(-2 * kLogitBound);  // exact ends: nothing of the part, or all of it
    if (share >= 1) return level_of(2 * kLogitBound);
    return timing == HarmonicTiming::Level ? level_of(logit(share)) : measure.level_for_share(share);
  }
};

}  // namespace coremorph::detail
