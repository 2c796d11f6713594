#pragma once
// How far a part's front has travelled as its level rises, for timing that moves the front at
// an even pace. Where the front crosses a simplex whose field has gradient ∇u, it moves 1/|∇u|
// per unit of level; the front's largest move over a level step is the largest such move among
// the simplices the step crosses. Summed over steps (bins of the level), that is the distance
// the front's fastest point has covered; its inverse gives the level at which a share of the
// whole way is done, so that equal steps of time move the front by equal largest distances:
// no jump where a part fills quickly (a fat end, a flat field), no crawl where it is thin.
#include <algorithm>
#include <cmath>
#include <vector>

#include "detail/logit_field.hpp"

namespace coremorph::detail {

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
