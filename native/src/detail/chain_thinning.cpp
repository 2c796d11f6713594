#include "detail/chain_thinning.hpp"

#include <algorithm>
#include <unordered_set>

#include "detail/polyline.hpp"
#include "detail/segment_grid.hpp"
#include "detail/point_hash.hpp"

namespace coremorph::detail {
namespace {

ThinChain from_kept(const std::vector<Vec2>& chain, std::vector<int> kept) {
  ThinChain c;
  c.full_cum = Polyline(chain).cum;
  c.kept = std::move(kept);
  c.kept_index.assign(chain.size(), -1);
  for (std::size_t j = 0; j < c.kept.size(); ++j) {
    c.points.push_back(chain[std::size_t(c.kept[j])]);
    c.kept_index[std::size_t(c.kept[j])] = int(j);
  }
  // The same sum, in the same order, as the mesher's arc lengths along the chain it is given.
  c.thin_cum = Polyline(c.points).cum;
  return c;
}

// Greedy: from each kept vertex, the longest run whose inner vertices all lie within tol of
// the segment that skips them, and where the part is wider than twice the segment (`room`:
// each vertex's distance to the other chain), so that the thin mesh stays as fine as the
// full one where the part is thin, as near x and y.
std::vector<int> thin_one(const std::vector<Vec2>& chain, const std::vector<char>& must_keep,
                          const std::vector<double>& room, double tol, int max_run) {
  const int n = int(chain.size());
  std::vector<int> kept{0};
  int a = 0;
  while (a < n - 1) {
    int b = a + 1;
    double narrowest = std::min(room[std::size_t(a)], room[std::size_t(b)]);
    while (b < n - 1 && !must_keep[std::size_t(b)] && b + 1 - a <= max_run) {
      const Vec2 from = chain[std::size_t(a)], to = chain[std::size_t(b + 1)];
      if (2 * distance(from, to) > std::min(narrowest, room[std::size_t(b + 1)])) break;
      bool close = true;
      for (int k = a + 1; k <= b && close; ++k) close = point_segment(chain[std::size_t(k)], from, to).dist <= tol;
      if (!close) break;
      ++b;
      narrowest = std::min(narrowest, room[std::size_t(b)]);
    }
    kept.push_back(b);
    a = b;
  }
  return kept;
}

}  // namespace

ThinChain ThinChain::whole(const std::vector<Vec2>& chain) {
  std::vector<int> all(chain.size());
  for (std::size_t k = 0; k < chain.size(); ++k) all[k] = int(k);
  return from_kept(chain, std::move(all));
}

double ThinChain::thin_position(int k) const {
  const int j_kept = kept_index[std::size_t(k)];
  if (j_kept >= 0) return thin_cum[std::size_t(j_kept)];
  // The kept vertex before k, and the one after it.
  const std::size_t j = std::size_t(std::upper_bound(kept.begin(), kept.end(), k) - kept.begin()) - 1;
  const double run = full_cum[std::size_t(kept[j + 1])] - full_cum[std::size_t(kept[j])];
  const double f = run > 0 ? (full_cum[std::size_t(k)] - full_cum[std::size_t(kept[j])]) / run : 0.0;
  return thin_cum[j] + f * (thin_cum[j + 1] - thin_cum[j]);
}

double ThinChain::full_position(double s) const {
  if (!thinned()) return s;
  s = std::clamp(s, 0.0, thin_cum.back());
  // The thin edge j holding s (thinned, so there are at least two kept vertices).
  const std::size_t j = std::size_t(std::upper_bound(thin_cum.begin() + 1, thin_cum.end() - 1, s) - thin_cum.begin()) - 1;
  const double len = thin_cum[j + 1] - thin_cum[j];
  const double f = len > 0 ? (s - thin_cum[j]) / len : 0.0;
  const double from = full_cum[std::size_t(kept[j])], to = full_cum[std::size_t(kept[j + 1])];
  return from + f * (to - from);
}

std::pair<ThinChain, ThinChain> thin_chains(const std::vector<Vec2>& O, const std::vector<Vec2>& I, double tol,
                                            int max_run, double reach) {
  // Pinches: inner vertices of one chain that are vertices of the other.
  auto shared_with = [](const std::vector<Vec2>& chain, const std::vector<Vec2>& other) {
    std::unordered_set<Vec2, ExactPointHash, ExactPointEqual> there(other.begin(), other.end());
    std::vector<char> keep(chain.size(), 0);
    for (std::size_t k = 0; k < chain.size(); ++k) keep[k] = there.count(chain[k]) > 0;
    return keep;
  };
  // Each vertex's distance to the other chain (a there-and-back polygon, so that the grid's
  // closing edge is one of the chain's own).
  // Only widths up to `reach` matter (longer segments are not taken), so the search stops there.
  auto room_to = [reach](const std::vector<Vec2>& chain, const std::vector<Vec2>& other) {
    std::vector<Vec2> there_and_back(other.begin(), other.end());
    for (std::size_t k = other.size() - 1; k-- > 1;) there_and_back.push_back(other[k]);
    const SegmentGrid grid(there_and_back);
    std::vector<double> room(chain.size());
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const EdgeHit hit = grid.nearest_within(chain[k], reach);
      room[k] = hit.edge >= 0 ? hit.dist : reach;
    }
    return room;
  };
  return {from_kept(O, thin_one(O, shared_with(O, I), room_to(O, I), tol, max_run)),
          from_kept(I, thin_one(I, shared_with(I, O), room_to(I, O), tol, max_run))};
}

std::pair<ThinChain, ThinChain> thin_for_meshing(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  if (O.size() + I.size() < 400) return {ThinChain::whole(O), ThinChain::whole(I)};
  std::vector<double> lengths;
  lengths.reserve(O.size() + I.size());
  for (const auto* chain : {&O, &I})
    for (std::size_t k = 1; k < chain->size(); ++k) lengths.push_back(distance((*chain)[k - 1], (*chain)[k]));
  auto mid = lengths.begin() + std::ptrdiff_t(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  // Runs of up to 8 edges, mostly near the median length: widths beyond 40 of them do not matter.
  return thin_chains(O, I, 0.05 * *mid, 8, 40 * *mid);
}

}  // namespace coremorph::detail
