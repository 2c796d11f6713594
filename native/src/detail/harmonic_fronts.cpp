// The fronts of one harmonic part (harmonic_fronts.hpp): the clock's knots, rounds of halving
// where the tracks turn between knots, and the gaps between tracks refined where a front's
// chord strays from its level curve.
#include "detail/harmonic_fronts.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <list>
#include <numeric>

#include "detail/parallel.hpp"
#include "detail/segment_grid.hpp"

namespace coremorph::detail {

double chain_position(const std::vector<std::pair<double, int>>& along, const std::vector<double>& values, double c) {
  auto it = std::lower_bound(values.begin(), values.end(), c);
  if (it == values.begin()) return along.front().first;
  if (it == values.end()) return along.back().first;
  const std::size_t k = std::size_t(it - values.begin());
  const double lambda = values[k] > values[k - 1] ? std::clamp((c - values[k - 1]) / (values[k] - values[k - 1]), 0.0, 1.0) : 0.0;
  return (1 - lambda) * along[k - 1].first + lambda * along[k].first;
}

namespace {

// The levels every track passes through, from 1 (O) down to 0 (I), with the time τ at each:
// levels evenly spaced in u and levels that leave even shares of the part's area swept. The
// latter resolve the levels near 1 where a long protrusion's whole area lies within a hair of
// u = 1. Level timing: τ = 1 - u; Area timing: τ = the share of the area above u, exactly.
// Between two knots a track moves straight, so every knot is a front on its level curve.
struct Knots {
  std::vector<double> level, tau;
};

Knots clock_knots(const HarmonicField& f, const AreaShares& shares_below, HarmonicTiming timing) {
  constexpr int kEven = 16;
  const PartMesh& m = f.mesh;
  std::vector<double> levels;
  for (int j = 1; j < kEven; ++j) levels.push_back(1.0 - double(j) / kEven);
  // Area knots: on the vertices sorted by u, each carrying a third of its triangles' area.
  std::vector<double> mass(m.vertices.size(), 0.0);
  for (const auto& t : m.triangles) {
    const double a = std::abs(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]])) / 6;
    for (int k : t) mass[std::size_t(k)] += a;
  }
  std::vector<int> by_u(m.vertices.size());
  std::iota(by_u.begin(), by_u.end(), 0);
  std::sort(by_u.begin(), by_u.end(), [&](int a, int b) { return f.u[std::size_t(a)] > f.u[std::size_t(b)]; });
  const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
  // Even shares, and shares that halve towards both ends: the last hundredth of a part's area
  // can lie deep in a narrow gap, within 1e-9 of u = 0, and there too the fronts need levels.
  std::vector<double> shares;
  for (int j = 1; j < kEven; ++j) shares.push_back(double(j) / kEven);
  for (int k = 5; k <= 23; k += 2) shares.push_back(std::ldexp(1.0, -k)), shares.push_back(1 - std::ldexp(1.0, -k));
  std::sort(shares.begin(), shares.end());
  double swept = 0;
  std::size_t i = 0;
  for (double share : shares) {
    const double want = total * share;
    while (i < by_u.size() && swept + mass[std::size_t(by_u[i])] < want) swept += mass[std::size_t(by_u[i++])];
    if (i < by_u.size()) levels.push_back(f.u[std::size_t(by_u[i])]);
  }
  std::sort(levels.begin(), levels.end(), std::greater<double>());
  Knots k;
  k.level.push_back(1.0), k.tau.push_back(0.0);
  for (double l : levels) {
    if (!(l > 0 && l < k.level.back())) continue;
    const double tau = timing == HarmonicTiming::Level ? 1.0 - l : 1.0 - shares_below.below(l);
    if (tau <= k.tau.back() || tau >= 1) continue;
    k.level.push_back(l), k.tau.push_back(tau);
  }
  k.level.push_back(0.0), k.tau.push_back(1.0);
  return k;
}

// A knot as it is built: its level and time, its level curves (per segment; none at O and I)
// and every seed's point on them.
struct Knot {
  double level, tau;
  std::vector<LevelCurve> curves;
  std::vector<Vec2> at;
};

class KnotMaker {
 public:
  KnotMaker(const std::vector<Seed>& seeds, const Fronts& fronts, const LevelCurveWalker& walker, const ChainSide& o,
            const ChainSide& i)
      : seeds_(seeds), fronts_(fronts), walker_(walker), o_(o), i_(i) {}

  // Every seed's point at knot k, or every stride-th (a trial knot).
  // The seeds are in the order of ψ, as are each curve's points: one sweep places them all.
  void place(Knot& k, const std::vector<Vec2>* previous, std::size_t stride) const {
    std::size_t segment = std::size_t(-1), hint = 0;
    for (std::size_t i = 0; i < seeds_.size(); i += stride) {
      const std::size_t s = fronts_.segment_of(seeds_[i].c);
      if (s != segment) segment = s, hint = 0;
      const LevelCurve& curve = k.curves[s];
      k.at[i] = seeds_[i].fixed ? seeds_[i].exact : curve.pts.empty() ? (*previous)[i] : curve.at(seeds_[i].c, hint);
    }
  }

  Knot at(double level, double tau, const std::vector<Vec2>* previous, std::size_t stride = 1) const {
    Knot k{level, tau, {}, std::vector<Vec2>(seeds_.size())};
    if (level >= 1 || level <= 0) {
      for (std::size_t i = 0; i < seeds_.size(); ++i) {
        const Seed& s = seeds_[i];
        k.at[i] = s.fixed ? s.exact : level >= 1 ? (s.kind == Seed::Outer ? s.exact : o_.point_of(s.c))
                                                 : (s.kind == Seed::Inner ? s.exact : i_.point_of(s.c));
      }
      return k;
    }
    k.curves.resize(walker_.segments());
    for (std::size_t s = 0; s < walker_.segments(); ++s) k.curves[s] = walker_.walk(level, s);
    place(k, previous, stride);
    return k;
  }

 private:
  const std::vector<Seed>& seeds_;
  const Fronts& fronts_;
  const LevelCurveWalker& walker_;
  const ChainSide &o_, &i_;
};

// Rounds of halving: every open interval is tried at its middle level (side by side, on a
// sample of the seeds); the strayest are kept, within the knot budget, and their halves open
// in the next round.
void halve_where_tracks_stray(std::list<Knot>& knots, const KnotMaker& make, std::size_t seed_count,
                              const std::function<double(double)>& tau_at, double knot_tol) {
  const std::size_t stride = std::max<std::size_t>(1, seed_count / 2048);
  constexpr std::size_t kMaxKnots = 144;
  std::vector<std::list<Knot>::iterator> open;
  for (auto it = knots.begin(); std::next(it) != knots.end(); ++it) open.push_back(it);
  for (int round = 0; round < 30 && !open.empty() && knots.size() < kMaxKnots; ++round) {
    std::vector<Knot> mids(open.size());
    std::vector<double> stray(open.size(), 0.0);
    parallel_for(open.size(), 1, [&](std::size_t q) {
      const Knot &a = *open[q], &b = *std::next(open[q]);
      if (!(a.level - b.level > 1e-15)) return;
      mids[q] = make.at(0.5 * (a.level + b.level), tau_at(0.5 * (a.level + b.level)), &a.at, stride);
      if (!(mids[q].tau > a.tau && mids[q].tau < b.tau)) return;
      const double w = (mids[q].tau - a.tau) / (b.tau - a.tau);
      for (std::size_t i = 0; i < seed_count; i += stride) stray[q] = std::max(stray[q], distance(mids[q].at[i], lerp(a.at[i], b.at[i], w)));
    });
    std::vector<std::size_t> order(open.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return stray[x] > stray[y]; });
    std::vector<std::list<Knot>::iterator> next;
    for (std::size_t q : order) {
      if (stray[q] <= knot_tol || knots.size() >= kMaxKnots) break;
      if (stride > 1) make.place(mids[q], &open[q]->at, 1);
      auto mid = knots.insert(std::next(open[q]), std::move(mids[q]));
      next.push_back(open[q]), next.push_back(mid);
    }
    open = std::move(next);
  }
}

// Refinement of one gap between neighbouring tracks (values ca < cb of one segment, with their
// points at every knot): where some front's chord strays from its level curve by more than
// `tol`, the value of v at the farthest point of the curve gets a track, and both halves are
// refined again, within `budget` added tracks.
void refine_gap(const Fronts& fronts, std::size_t segment, double ca, double cb, const Vec2* pa, const Vec2* pb,
                std::size_t K, double tol, std::size_t& budget, std::vector<double>& added) {
  if (budget == 0 || !(cb - ca > 1e-12)) return;
  double worst = tol, worst_c = ca;
  for (std::size_t j = 1; j + 1 < K; ++j) {
    const LevelCurve& curve = fronts.curves[j][segment];
    if (curve.pts.empty()) continue;
    auto first = std::upper_bound(curve.w.begin(), curve.w.end(), ca);
    for (auto it = first; it != curve.w.end() && *it < cb; ++it) {
      const double d = point_segment(curve.pts[std::size_t(it - curve.w.begin())], pa[j], pb[j]).dist;
      if (d > worst) worst = d, worst_c = *it;
    }
  }
  if (worst_c <= ca || worst_c >= cb) return;
  --budget;
  std::vector<Vec2> pm(K);
  pm.front() = lerp(pa[0], pb[0], 0.5), pm.back() = lerp(pa[K - 1], pb[K - 1], 0.5);  // ends: unused
  for (std::size_t j = 1; j + 1 < K; ++j) pm[j] = fronts.at(j, worst_c, pm[j - 1]);
  refine_gap(fronts, segment, ca, worst_c, pa, pm.data(), K, tol, budget, added);
  added.push_back(worst_c);
  refine_gap(fronts, segment, worst_c, cb, pm.data(), pb, K, tol, budget, added);
}

}  // namespace

KnotTable make_knots(const std::vector<Seed>& seeds, Fronts& fronts, const LevelCurveWalker& walker, const ChainSide& o,
                     const ChainSide& i, const HarmonicField& field, HarmonicTiming timing, double knot_tol) {
  const KnotMaker make(seeds, fronts, walker, o, i);
  const AreaShares shares_below(field);
  const std::function<double(double)> tau_at = [&](double level) {
    return timing == HarmonicTiming::Level ? 1.0 - level : 1.0 - shares_below.below(level);
  };
  const Knots clock = clock_knots(field, shares_below, timing);
  std::vector<Knot> base(clock.level.size());  // the clock's knots
  base[0] = make.at(1.0, 0.0, nullptr);
  base.back() = make.at(0.0, 1.0, nullptr);
  parallel_for(base.size() - 2, 2, [&](std::size_t k) { base[k + 1] = make.at(clock.level[k + 1], clock.tau[k + 1], &base[0].at); });
  for (std::size_t j = 1; j + 1 < base.size(); ++j)  // a missing curve keeps the knot before
    for (std::size_t s = 0; s < seeds.size(); ++s)
      if (base[j].curves[fronts.segment_of(seeds[s].c)].pts.empty()) base[j].at[s] = base[j - 1].at[s];
  std::list<Knot> knots(std::make_move_iterator(base.begin()), std::make_move_iterator(base.end()));
  halve_where_tracks_stray(knots, make, seeds.size(), tau_at, knot_tol);
  KnotTable table;
  table.K = knots.size();
  fronts.curves.reserve(table.K);
  table.points.resize(seeds.size() * table.K);
  std::size_t j = 0;
  for (Knot& k : knots) {
    fronts.curves.push_back(std::move(k.curves));
    table.taus.push_back(k.tau);
    for (std::size_t s = 0; s < seeds.size(); ++s) table.points[s * table.K + j] = k.at[s];
    ++j;
  }
  return table;
}

std::vector<std::vector<double>> refine_gaps(const Fronts& fronts, std::size_t segments, const std::vector<Seed>& seeds,
                                             const KnotTable& knots, double first_c, double last_c, double tol) {
  const std::size_t K = knots.K;
  const std::vector<Vec2>& points = knots.points;
  // The gaps at the corners are bounded by the corner itself, a fixed point of the superpolygon.
  std::vector<std::vector<double>> added(seeds.size() + 1);
  parallel_for(seeds.size() + 1, 16, [&](std::size_t k) {
    // Gap k: between seed k - 1 (or the corner before) and seed k (or the corner after).
    const bool left_corner = k == 0 || seeds[k - 1].fixed, right_corner = k == seeds.size() || seeds[k].fixed;
    // A corner gap spans ψ from the corner's own value (the chains' first and last values of ψ
    // for x and y; a pinch's ψ) to its neighbour's.
    const double ca = k == 0 ? first_c : seeds[k - 1].c;
    const double cb = k == seeds.size() ? last_c : seeds[k].c;
    const std::size_t segment = k == 0 ? 0 : fronts.segment_of(seeds[k - 1].c);
    if (!right_corner && fronts.segment_of(cb) != segment) return;  // a gap across a pinch
    const std::vector<Vec2> corner_a(left_corner ? K : 0, fronts.corner[segment]);
    const std::vector<Vec2> corner_b(right_corner ? K : 0, fronts.corner[std::min(segment + 1, segments)]);
    const Vec2* pa = left_corner ? corner_a.data() : &points[(k - 1) * K];
    const Vec2* pb = right_corner ? corner_b.data() : &points[k * K];
    double longest = 0;
    for (std::size_t j = 1; j + 1 < K; ++j) longest = std::max(longest, distance(pa[j], pb[j]));
    if (longest <= 2 * tol) return;  // a chord this short cannot stray from its curve by more
    std::size_t budget = 64;
    refine_gap(fronts, segment, ca, cb, pa, pb, K, tol, budget, added[k]);
  });
  return added;
}

}  // namespace coremorph::detail
