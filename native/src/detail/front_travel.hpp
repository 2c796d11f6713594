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

/// Front speeds of skin faces, each held to the median over the faces that share a corner with
/// it; and of tetrahedra, each held to the median of its own and its face neighbours'. Where
/// fronts meet (a ridge of the skin's distance, a sheet where two caps merge, a saddle), a
/// simplex's corners carry nearly one value, so its speed is huge, but the front only closes a
/// gap of its own size there, once; counted at every level such simplices cross, they made a
/// front's way up to twice its length. A front that is fast all across (a pocket filling) is
/// fast in its neighbours too, and keeps its speed.
inline std::vector<double> calmed_speeds(const std::vector<std::array<int, 3>>& faces, const std::vector<double>& speed) {
  const auto [at, star] = corner_stars(faces);
  std::vector<double> held(speed.size()), near;
  std::vector<int> around;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    around.clear();
    for (int v : faces[i])
      for (std::size_t k = at[std::size_t(v)]; k < at[std::size_t(v) + 1]; ++k)
        if (star[k] != int(i)) around.push_back(star[k]);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    near.assign(1, speed[i]);
    for (int j : around) near.push_back(speed[std::size_t(j)]);
    std::nth_element(near.begin(), near.begin() + std::ptrdiff_t(near.size() / 2), near.end());
    held[i] = std::min(speed[i], near[near.size() / 2]);
  }
  return held;
}

inline std::vector<double> calmed_speeds(const std::vector<std::array<int, 4>>& tets, const std::vector<double>& speed) {
  constexpr std::size_t kTetsPerTask = 8192;
  const auto [at, star] = corner_stars(tets);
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
  /// A simplex the front crosses: its range of u and its front speed (1/|∇u|, length per unit u).
  struct Span {
    double lo, hi, speed;
  };

  FrontTravel() = default;
  explicit FrontTravel(const std::vector<Span>& spans, std::size_t bins = 1024) : travel_(bins + 1, 0.0) {
    std::vector<double> step(bins, 0.0);
    const double width = 1.0 / double(bins);
    for (const Span& s : spans) {
      if (!(s.hi > s.lo) || !std::isfinite(s.speed)) continue;
      const std::size_t first = std::min(bins - 1, std::size_t(std::max(0.0, s.lo) * double(bins)));
      const std::size_t last = std::min(bins - 1, std::size_t(std::max(0.0, s.hi) * double(bins)));
      for (std::size_t b = first; b <= last; ++b) {
        const double overlap = std::min(s.hi, double(b + 1) * width) - std::max(s.lo, double(b) * width);
        if (overlap > 0) step[b] = std::max(step[b], s.speed * overlap);
      }
    }
    for (std::size_t b = 0; b < bins; ++b) travel_[b + 1] = travel_[b] + step[b];
  }

  /// The level (a logit) at which the front has covered `share` of its way; a part whose front
  /// never moves (no span) is timed by its level.
  double level_for(double share) const {
    const double total = travel_.empty() ? 0.0 : travel_.back();
    if (!(total > 0)) return logit(share);
    const double want = share * total;
    const std::size_t b = std::size_t(std::upper_bound(travel_.begin(), travel_.end(), want) - travel_.begin());
    const std::size_t i = std::clamp<std::size_t>(b, 1, travel_.size() - 1) - 1;
    const double rise = travel_[i + 1] - travel_[i];
    const double f = rise > 0 ? std::clamp((want - travel_[i]) / rise, 0.0, 1.0) : 0.0;
    return logit((double(i) + f) / double(travel_.size() - 1));
  }

  /// The share of the whole way done at level l (a logit); a front that never moves, u itself.
  double share_at(double l) const {
    const double u = 1.0 / (1.0 + std::exp(-l));
    const double total = travel_.empty() ? 0.0 : travel_.back();
    if (!(total > 0)) return u;
    const double x = std::clamp(u, 0.0, 1.0) * double(travel_.size() - 1);
    const std::size_t i = std::min(std::size_t(x), travel_.size() - 2);
    return (travel_[i] + (x - double(i)) * (travel_[i + 1] - travel_[i])) / total;
  }

  /// The whole way, in lengths (the fastest point's).
  double total() const { return travel_.empty() ? 0.0 : travel_.back(); }

 private:
  std::vector<double> travel_;  // at each bin edge of u
};

}  // namespace coremorph::detail
