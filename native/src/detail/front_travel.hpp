#pragma once
// How far a part's front has travelled as its level rises, for timing that moves the front at
// an even pace. Where the front crosses a simplex whose field has gradient ∇u, it moves 1/|∇u|
// per unit of level; the front's largest move over a level step is the largest such move among
// the simplices the step crosses. Summed over steps (bins of the level), that is the distance
// the front's fastest point has covered; its inverse gives the level at which a share of the
// whole way is done, so that equal steps of time move the front by equal largest distances:
// no jump where a part fills quickly (a fat end, a flat field), no crawl where it is thin.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "detail/logit_field.hpp"
#include "detail/parallel.hpp"
#include "detail/sublevel_area.hpp"

namespace coremorph::detail {

// The simplices around each corner (corners are indices of one mesh), as CSR lists.
template <std::size_t K>
std::pair<std::vector<std::size_t>, std::vector<int>> corner_stars(const std::vector<std::array<int, K>>& simplices) {
  int top = -1;
  for (const auto& s : simplices)
    for (int v : s) top = std::max(top, v);
  std::vector<std::size_t> start(std::size_t(top + 2), 0);
  std::vector<int> star(K * simplices.size());
  for (const auto& s : simplices)
    for (int v : s) ++start[std::size_t(v) + 1];
  for (std::size_t v = 0; v + 1 < start.size(); ++v) start[v + 1] += start[v];
  std::vector<std::size_t> at(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < simplices.size(); ++i)
    for (int v : simplices[i]) star[at[std::size_t(v)]++] = int(i);
  return {std::move(start), std::move(star)};
}

/// Front speeds of tetrahedra, each held to the median of its own and its face neighbours'.
/// Where fronts meet (a sheet where two caps merge, a saddle), a tetrahedron's corners carry
/// nearly one value, so its speed is huge, but the front only closes a gap of its own size
/// there, once; counted at every level such tetrahedra cross, they made a front's way up to
/// twice its length. A front that is fast all across (a pocket filling) is fast in its
/// neighbours too, and keeps its speed.
inline std::vector<double> calmed_speeds(const std::vector<std::array<int, 4>>& tets, const std::vector<double>& speed) {
  constexpr std::size_t kTetsPerTask = 8192;
  // Named, not bound: a C++17 lambda cannot capture a structured binding.
  const auto stars = corner_stars(tets);
  const std::vector<std::size_t>& at = stars.first;
  const std::vector<int>& star = stars.second;
  auto has = [&](int t, int v) {
    const auto& c = tets[std::size_t(t)];
    return c[0] == v || c[1] == v || c[2] == v || c[3] == v;
  };
  std::vector<double> held(speed.size());
  parallel_for(tets.size(), kTetsPerTask, [&](std::size_t i) {
    std::array<double, 5> near{speed[i]};
    std::size_t n = 1;
    // Across each face: the other tetrahedron around the face's first corner that holds all three.
    for (std::size_t k = 0; k < 4; ++k) {
      const int a = tets[i][(k + 1) % 4], b = tets[i][(k + 2) % 4], c = tets[i][(k + 3) % 4];
      for (std::size_t j = at[std::size_t(a)]; j < at[std::size_t(a) + 1]; ++j)
        if (star[j] != int(i) && has(star[j], b) && has(star[j], c)) {
          near[n++] = speed[std::size_t(star[j])];
          break;
        }
    }
    std::nth_element(near.begin(), near.begin() + std::ptrdiff_t(n / 2), near.begin() + std::ptrdiff_t(n));
    held[i] = std::min(speed[i], near[n / 2]);
  });
  return held;
}

class FrontTravel {
 public:
  /// A simplex the front crosses: its range of levels (logits) and its front speed (1/|∇u|,
  /// length per unit u).
  struct Span {
    double lo, hi, speed;
  };

  FrontTravel() = default;
  explicit FrontTravel(const std::vector<Span>& spans, std::size_t bins = 1024) : edges_(level_edges(bins)) {
    const std::size_t steps = edges_.size() - 1;
    std::vector<double> step(steps, 0.0);
    std::vector<Level> at(edges_.size());
    for (std::size_t e = 0; e < at.size(); ++e) at[e] = level_of(edges_[e]);
    auto bin = [&](double l) {
      const auto above = std::upper_bound(edges_.begin(), edges_.end(), l) - edges_.begin();
      return std::min(steps - 1, std::size_t(std::max<std::ptrdiff_t>(above, 1) - 1));
    };
    for (const Span& s : spans) {
      if (!(s.hi > s.lo) || !std::isfinite(s.speed)) continue;
      const Level lo = level_of(s.lo), hi = level_of(s.hi);
      for (std::size_t b = bin(s.lo), last = bin(s.hi); b <= last; ++b) {
        const double overlap = rise_in_u(s.lo > edges_[b] ? lo : at[b], s.hi < edges_[b + 1] ? hi : at[b + 1]);
        if (overlap > 0) step[b] = std::max(step[b], s.speed * overlap);
      }
    }
    travel_.assign(steps + 1, 0.0);
    for (std::size_t b = 0; b < steps; ++b) travel_[b + 1] = travel_[b] + step[b];
  }

  /// The level (a logit) at which the front has covered `share` of its way; a part whose front
  /// never moves (no span) is timed by its level.
  double level_for(double share) const {
    const double total = this->total();
    if (!(total > 0)) return logit(share);
    const double want = share * total;
    const std::size_t b = std::size_t(std::upper_bound(travel_.begin(), travel_.end(), want) - travel_.begin());
    const std::size_t i = std::clamp<std::size_t>(b, 1, travel_.size() - 1) - 1;
    const double step = travel_[i + 1] - travel_[i];
    const double f = step > 0 ? std::clamp((want - travel_[i]) / step, 0.0, 1.0) : 0.0;
    return edges_[i] + f * (edges_[i + 1] - edges_[i]);
  }

  /// The share of the whole way done at level l (a logit); a front that never moves, u itself.
  double share_at(double l) const {
    const double total = this->total();
    if (!(total > 0)) return from_logit(l);
    if (!(l > edges_.front())) return 0.0;
    if (!(l < edges_.back())) return 1.0;
    const std::size_t i = std::size_t(std::upper_bound(edges_.begin(), edges_.end(), l) - edges_.begin()) - 1;
    const double f = (l - edges_[i]) / (edges_[i + 1] - edges_[i]);
    return (travel_[i] + f * (travel_[i + 1] - travel_[i])) / total;
  }

  /// The whole way, in lengths (the fastest point's).
  double total() const { return travel_.empty() ? 0.0 : travel_.back(); }

 private:
  // Logit steps of the end bins: a quarter, so that u changes by at most 28 % of itself there.
  static constexpr double kEndStep = 0.25;

  // The level steps, as logits: `bins` steps even in u, whose first and last are cut further in
  // even steps of the logit down to the boundary's values. A slot walled by u = 0 (two surfaces
  // of the core that nearly touch) fills at u ~ 1e-5, deep in the first even step, which
  // spread its time evenly in u: the slot filled within a hundredth of that step's time.
  static std::vector<double> level_edges(std::size_t bins) {
    const double end = logit(1.0 / double(bins));
    std::vector<double> e;
    for (double l = -kLogitBound; l < end; l += kEndStep) e.push_back(l);
    const std::size_t low = e.size();
    for (std::size_t k = 1; k < bins; ++k) e.push_back(logit(double(k) / double(bins)));
    for (std::size_t k = low; k-- > 0;) e.push_back(-e[k]);  // the top mirrors the bottom
    return e;
  }

  std::vector<double> edges_;   // the steps' ends, as logits
  std::vector<double> travel_;  // at each edge
};

}  // namespace coremorph::detail
