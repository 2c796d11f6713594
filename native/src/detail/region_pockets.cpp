// Pockets of A∪B and the choice of roots around them (region_pockets.hpp says why).
#include "detail/region_pockets.hpp"

#include <algorithm>
#include <cmath>

#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

// A root other than the longest contact is at least this share of its length: a part grown
// out of a point or a sliver of contact looks pinned to it.
constexpr double kRootShare = 0.25;
// A new root must open its pocket by this margin: the shares are estimates.
constexpr double kMargin = 0.05;
// Root combinations tried per pocket, at most: a pocket has a few parts on its rim, each a few
// roots.
constexpr std::size_t kMostCombinations = 256;

}  // namespace

PocketRoots::PocketRoots(const RegionMesh& m, const RegionParts& P, HarmonicTiming timing)
    : timing_(timing), choice_(std::size_t(P.count)), pick_(std::size_t(P.count), 0) {
  struct Edge {
    int a, b, t, k;  // a → b as triangle t winds, opposite its corner k; a, b numbered as below
  };
  std::vector<Edge> edges;  // the mesh's boundary
  std::vector<int> slot(m.vertices.size(), -1);  // boundary vertices numbered from 0
  std::vector<int> vertex;                       // and back
  auto number_of = [&](int v) {
    if (slot[std::size_t(v)] < 0) slot[std::size_t(v)] = int(vertex.size()), vertex.push_back(v);
    return slot[std::size_t(v)];
  };
  edges.reserve(P.outline.size());
  for (const auto& [t, k] : P.outline) {
    const auto& v = m.triangles[std::size_t(t)];
    edges.push_back({number_of(v[std::size_t((k + 1) % 3)]), number_of(v[std::size_t((k + 2) % 3)]), t, k});
  }
  // Triangles wind counter-clockwise, so the outside of a component of A∪B winds so too and its
  // holes clockwise. A hole whose rim has absorbed and grown edges is a hole of neither input.
  const std::size_t nb = vertex.size();
  UnionFind loops(nb);
  for (const Edge& e : edges) loops.join(e.a, e.b);
  std::vector<double> area(nb, 0.0);
  std::vector<char> sides(nb, 0);
  for (const Edge& e : edges) {
    const std::size_t r = std::size_t(loops.find(e.a));
    area[r] += cross(m.vertices[std::size_t(vertex[std::size_t(e.a)])], m.vertices[std::size_t(vertex[std::size_t(e.b)])]);
    const RegionPiece kind = m.kind[std::size_t(e.t)];
    sides[r] |= kind == RegionPiece::Absorbed ? 1 : kind == RegionPiece::Grown ? 2 : 0;
  }
  std::vector<int> pocket(nb, -1);
  for (const Edge& e : edges) {
    const std::size_t r = std::size_t(loops.find(e.a));
    const int part = P.of[std::size_t(e.t)];
    if (part < 0 || !(area[r] < 0) || sides[r] != 3) continue;
    if (pocket[r] < 0) pocket[r] = int(rims_.parts.size()), rims_.parts.emplace_back(), rims_.vertices.emplace_back();
    const int q = pocket[r];
    auto& mine = choice_[std::size_t(part)].pockets;  // a part is on a few pockets
    auto entry = std::find_if(mine.begin(), mine.end(), [&](const auto& x) { return x.first == q; });
    if (entry == mine.end()) {
      mine.push_back({q, int(rims_.parts[std::size_t(q)].size())}), entry = mine.end() - 1;
      rims_.parts[std::size_t(q)].push_back(part), rims_.vertices[std::size_t(q)].emplace_back();
    }
    const auto& tris = P.triangles[std::size_t(part)];  // ascending
    const auto& c = P.corners[std::size_t(part)][std::size_t(std::lower_bound(tris.begin(), tris.end(), e.t) - tris.begin())];
    auto& rim = rims_.vertices[std::size_t(q)][std::size_t(entry->second)];
    rim.push_back(c[std::size_t((e.k + 1) % 3)]), rim.push_back(c[std::size_t((e.k + 2) % 3)]);  // twice each: harmless
  }
}

// Part p rooted at `run`: its grades, and per pocket of its the share of its area it shows when
// its rim there shows (under level timing, the largest grade itself).
void PocketRoots::add_root(const RegionParts& P, int p, int run) {
  Choice& c = choice_[std::size_t(p)];
  const PartBoundary& b = c.boundary;
  std::vector<double> reach;
  c.grades.push_back(outer_grades(P, p, b, run, &reach));
  c.runs.push_back(run);
  const std::vector<double>& grade = c.grades.back();
  auto& shares = c.shares.emplace_back();
  for (const auto& [q, entry] : c.pockets) {
    double level = 0;  // a rim all on the core always shows
    for (int v : rims_.vertices[std::size_t(q)][std::size_t(entry)])
      if (std::isfinite(grade[std::size_t(v)])) level = std::max(level, grade[std::size_t(v)]);
    shares.push_back(level);
  }
  if (timing_ != HarmonicTiming::Area) return;
  // The area below each level: a third of each triangle's at each corner, the corners' levels
  // binned between the (few) levels asked for.
  std::vector<double> levels(shares), below(shares.size() + 1, 0.0);
  std::sort(levels.begin(), levels.end());
  double total = 0;
  for (const auto& t : P.corners[std::size_t(p)]) {
    const Vec2 a = b.points[std::size_t(t[0])];
    const double w = std::abs(cross(b.points[std::size_t(t[1])] - a, b.points[std::size_t(t[2])] - a)) / 6;
    for (int v : t) below[std::size_t(std::lower_bound(levels.begin(), levels.end(), reach[std::size_t(v)]) - levels.begin())] += w;
    total += 3 * w;
  }
  for (std::size_t k = 1; k < below.size(); ++k) below[k] += below[k - 1];
  if (total > 0)
    for (double& share : shares) share = below[std::size_t(std::lower_bound(levels.begin(), levels.end(), share) - levels.begin())] / total;
}

void PocketRoots::grade(const RegionMesh& m, RegionParts& P, int p) {
  Choice& c = choice_[std::size_t(p)];
  if (c.pockets.empty()) return grade_outer_values(m, P, p);
  c.boundary = part_boundary(m, P, p);
  if (!c.boundary.rooted()) {  // no root: C_out keeps 1, shown at the ends only
    c.runs = {-1}, c.grades = {{}}, c.shares = {std::vector<double>(c.pockets.size(), 1.0)}, c.all_roots = true;
    return;
  }
  add_root(P, p, longest_run(c.boundary.runs));
  root_part_at(P, p, c.boundary, c.runs[0], c.grades[0]);
}

double PocketRoots::rim_sum(const RegionParts& P, int q) const {
  double absorbed = 0, grown = 0;
  for (int p : rims_.parts[std::size_t(q)]) {
    const Choice& c = choice_[std::size_t(p)];
    const auto at = std::find_if(c.pockets.begin(), c.pockets.end(), [&](const auto& e) { return e.first == q; }) - c.pockets.begin();
    double& side = P.absorbed[std::size_t(p)] ? absorbed : grown;
    side = std::max(side, c.shares[std::size_t(pick_[std::size_t(p)])][std::size_t(at)]);
  }
  return absorbed + grown;
}

std::vector<int> PocketRoots::open(RegionParts& P) {
  for (int q = 0; q < int(rims_.parts.size()); ++q) {
    if (rim_sum(P, q) > 1) continue;
    const auto& parts = rims_.parts[std::size_t(q)];
    std::size_t combinations = 1;
    for (int p : parts) {
      Choice& c = choice_[std::size_t(p)];
      if (!c.all_roots) {
        const ContactRuns& runs = c.boundary.runs;
        const double longest = runs.length[std::size_t(c.runs[0])];
        for (int r = 0; r < int(runs.length.size()); ++r)
          if (r != c.runs[0] && runs.length[std::size_t(r)] > 0 && runs.length[std::size_t(r)] >= kRootShare * longest) add_root(P, p, r);
        c.all_roots = true;
      }
      combinations = std::min(kMostCombinations + 1, combinations * c.runs.size());
    }
    if (combinations > kMostCombinations) continue;
    std::vector<int> kept, best;
    for (int p : parts) kept.push_back(pick_[std::size_t(p)]);
    std::vector<int> open_now;  // the other pockets of these parts that are open now
    for (int p : parts)
      for (const auto& [o, entry] : choice_[std::size_t(p)].pockets)
        if (o != q && rim_sum(P, o) > 1) open_now.push_back(o);
    int best_changes = int(parts.size()) + 1;
    double best_sum = 1 + kMargin;
    for (std::size_t code = 0; code < combinations; ++code) {
      int changes = 0;
      for (std::size_t e = 0, rest = code; e < parts.size(); ++e) {
        const std::size_t n = choice_[std::size_t(parts[e])].runs.size();
        pick_[std::size_t(parts[e])] = int(rest % n), rest /= n;
        changes += pick_[std::size_t(parts[e])] != kept[e];
      }
      const double sum = rim_sum(P, q);
      if (sum <= 1 + kMargin || changes > best_changes || (changes == best_changes && sum <= best_sum)) continue;
      if (std::any_of(open_now.begin(), open_now.end(), [&](int o) { return rim_sum(P, o) <= 1; })) continue;
      best_changes = changes, best_sum = sum, best.clear();
      for (int p : parts) best.push_back(pick_[std::size_t(p)]);
    }
    const auto& chosen = best.empty() ? kept : best;
    for (std::size_t e = 0; e < parts.size(); ++e) pick_[std::size_t(parts[e])] = chosen[e];
  }
  std::vector<int> changed;  // every part was graded from its longest contact, pick 0
  for (int p = 0; p < P.count; ++p)
    if (pick_[std::size_t(p)] != 0) changed.push_back(p);
  for (int p : changed) {
    const Choice& c = choice_[std::size_t(p)];
    const std::size_t k = std::size_t(pick_[std::size_t(p)]);
    root_part_at(P, p, c.boundary, c.runs[k], c.grades[k]);
  }
  return changed;
}

}  // namespace coremorph::detail
