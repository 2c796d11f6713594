// Harmonic growing of one part: the field u (harmonic_field.cpp), its flux through the chains
// (the stream function ψ, level_curve.hpp), one track per chain vertex, the fronts at the
// knots (harmonic_fronts.cpp) through which every track moves, and tracks added where the
// fronts' chords stray.
#include "detail/harmonic_part.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "detail/chain_thinning.hpp"
#include "detail/harmonic_fronts.hpp"
#include "detail/level_curve.hpp"
#include "detail/stage_timer.hpp"

namespace coremorph::detail {
namespace {

// Values along a sequence made non-decreasing by changing only the free ones: each is clamped
// between the fixed values around it, then raised to the running maximum.
void make_monotone(std::vector<double>& v, const std::vector<char>& is_fixed) {
  const std::size_t n = v.size();
  std::vector<double> next_fixed(n + 1, std::numeric_limits<double>::infinity());
  for (std::size_t k = n; k-- > 0;) next_fixed[k] = is_fixed[k] ? v[k] : next_fixed[k + 1];
  double run = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_fixed[k]) v[k] = std::min(std::max(v[k], run), next_fixed[k + 1]);
    run = std::max(run, v[k]);
  }
}

// The boundary vertices of one chain in order along it: (arc length along the meshed chain,
// mesh vertex). The intersection vertices and pinches are on both chains.
std::vector<std::pair<double, int>> chain_vertices(const PartMesh& m, bool outer) {
  std::vector<std::pair<double, int>> out;
  const BoundaryRole role = outer ? BoundaryRole::Outer : BoundaryRole::Inner;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (m.role[v] == role || m.role[v] == BoundaryRole::Corner)
      out.push_back({outer ? m.outer_pos[v] : m.inner_pos[v], int(v)});
  std::sort(out.begin(), out.end());
  return out;
}

// ψ at each boundary vertex of one chain (parallel to `along`): the mean of its values at the
// vertex on the chain's edges before and after it (x and y have one).
std::vector<double> chain_values(const std::vector<std::pair<double, int>>& along, const MeshAdjacency& adjacency,
                                 const StreamFunction& psi) {
  std::vector<double> out(along.size());
  for (std::size_t k = 0; k < along.size(); ++k) {
    double sum = 0;
    int count = 0;
    const Vec2 p = psi.f->mesh.vertices[std::size_t(along[k].second)];
    for (std::size_t j : {k - 1, k + 1}) {
      if (j >= along.size()) continue;  // (k - 1 wraps for k = 0)
      int edge = 0;
      const int t = adjacency.boundary_triangle(along[k].second, along[j].second, &edge);
      if (t >= 0) sum += psi.on_edge(std::size_t(t), edge, p), ++count;
    }
    if (count == 0) throw PartNotMeshed(HarmonicFallback::BoundaryLost, "a chain edge is on no triangle");
    out[k] = sum / count;
  }
  return out;
}

// The chain's seeds: its inner vertices, each with its value of ψ: its mesh vertex's, or, when
// the thinned mesh left it out, interpolated along the boundary edge that holds it.
void add_seeds(std::vector<Seed>& seeds, const std::vector<Vec2>& chain, const ThinChain& thin,
               const ThinChain& other, bool outer, const HarmonicField& f,
               const std::vector<std::pair<double, int>>& along, const std::vector<double>& values) {
  const PartMesh& m = f.mesh;
  const std::vector<int>& mesh_vertex = outer ? m.outer_vertex : m.inner_vertex;
  std::vector<double> value_of(m.vertices.size(), 0.0);
  for (std::size_t k = 0; k < along.size(); ++k) value_of[std::size_t(along[k].second)] = values[k];
  for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
    Seed seed{outer ? Seed::Outer : Seed::Inner, thin.full_cum[k], chain[k]};
    const int j = thin.kept_index[k];
    if (j >= 0) {
      const int vertex = mesh_vertex[std::size_t(j)];
      seed.c = value_of[std::size_t(vertex)];
      if (m.role[std::size_t(vertex)] == BoundaryRole::Corner) {
        seed.fixed = true;
        if (!outer) seed.c = std::numeric_limits<double>::quiet_NaN();  // set from O's values below
        const double other_pos = other.full_position(outer ? m.inner_pos[std::size_t(vertex)] : m.outer_pos[std::size_t(vertex)]);
        seed.fixed_outer = outer ? seed.pos : other_pos;
        seed.fixed_inner = outer ? other_pos : seed.pos;
      }
    } else {
      const double s = thin.thin_position(int(k));
      auto it = std::upper_bound(along.begin(), along.end(), std::pair{s, std::numeric_limits<int>::max()});
      const std::size_t hi = std::clamp(std::size_t(it - along.begin()), std::size_t(1), along.size() - 1);
      const double s0 = along[hi - 1].first, s1 = along[hi].first;
      const double lambda = s1 > s0 ? std::clamp((s - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
      seed.c = (1 - lambda) * values[hi - 1] + lambda * values[hi];
    }
    seeds.push_back(seed);
  }
}

// The part's field. Dense chains are meshed thinned; should the thin chains cross, the part is
// meshed whole.
struct MeshedPart {
  ThinChain thin_o, thin_i;
  HarmonicField field;
};

MeshedPart mesh_and_solve(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  std::pair<ThinChain, ThinChain> thin = thin_for_meshing(O, I);
  MeshedPart part{std::move(thin.first), std::move(thin.second), {}};
  if (part.thin_o.thinned() || part.thin_i.thinned()) {
    try {
      part.field = solve_harmonic(part.thin_o.points, part.thin_i.points);
    } catch (const PartNotMeshed& e) {
      if (e.reason != HarmonicFallback::ChainsCross) throw;
      part.thin_o = ThinChain::whole(O), part.thin_i = ThinChain::whole(I);
    }
  }
  if (part.field.mesh.vertices.empty()) part.field = solve_harmonic(O, I);
  return part;
}

// The corners in order, with the vertex after each along O and along I.
std::vector<LevelCurveWalker::Corner> chain_corners(const PartMesh& m, const ChainSide& o, const ChainSide& i) {
  std::vector<LevelCurveWalker::Corner> corners;
  std::vector<std::size_t> co, ci;
  for (std::size_t k = 0; k < o.along.size(); ++k)
    if (m.role[std::size_t(o.along[k].second)] == BoundaryRole::Corner) co.push_back(k);
  for (std::size_t k = 0; k < i.along.size(); ++k)
    if (m.role[std::size_t(i.along[k].second)] == BoundaryRole::Corner) ci.push_back(k);
  if (co.size() != ci.size() || co.size() < 2)
    throw PartNotMeshed(HarmonicFallback::BoundaryLost, "the part's chains do not share their corners");
  for (std::size_t j = 0; j < co.size(); ++j)
    corners.push_back({o.along[co[j]].second, co[j] + 1 < o.along.size() ? o.along[co[j] + 1].second : -1,
                       ci[j] + 1 < i.along.size() ? i.along[ci[j] + 1].second : -1});
  return corners;
}

// ψ, run on across the pinches and turned to increase from x to y, and its values along both
// chains (in o.values and i.values).
StreamFunction oriented_stream_function(const HarmonicField& field, const MeshAdjacency& adjacency, ChainSide& o, ChainSide& i) {
  const PartMesh& m = field.mesh;
  std::vector<std::pair<int, int>> links;
  for (std::size_t k = 1; k + 1 < o.along.size(); ++k)
    if (m.role[std::size_t(o.along[k].second)] == BoundaryRole::Corner)
      links.push_back({adjacency.boundary_triangle(o.along[k - 1].second, o.along[k].second),
                       adjacency.boundary_triangle(o.along[k].second, o.along[k + 1].second)});
  const int first = adjacency.boundary_triangle(o.along[0].second, o.along[1].second);
  if (first < 0 || std::any_of(links.begin(), links.end(), [](auto l) { return l.first < 0 || l.second < 0; }))
    throw PartNotMeshed(HarmonicFallback::BoundaryLost, "a chain edge is on no triangle");
  StreamFunction psi = stream_function(field, adjacency, first, links);
  o.values = chain_values(o.along, adjacency, psi), i.values = chain_values(i.along, adjacency, psi);
  if (o.values.back() < o.values.front()) {  // ψ is to increase from x to y
    for (double& p : psi.psi) p = -p;
    psi.sign = -1;
    o.values = chain_values(o.along, adjacency, psi), i.values = chain_values(i.along, adjacency, psi);
  }
  return psi;
}

// Every seed of both chains, in the order of ψ, which is that of both chains.
std::vector<Seed> part_seeds(const std::vector<Vec2>& O, const std::vector<Vec2>& I, const MeshedPart& part,
                             const ChainSide& o, const ChainSide& i, const Fronts& fronts) {
  std::vector<Seed> seeds;
  add_seeds(seeds, O, part.thin_o, part.thin_i, true, part.field, o.along, o.values);
  add_seeds(seeds, I, part.thin_i, part.thin_o, false, part.field, i.along, i.values);
  for (Seed& s : seeds) {  // a pinch seen from I: O's value, so that both copies sort together
    if (!std::isnan(s.c)) continue;
    std::size_t nearest = 0;
    for (std::size_t p = 1; p < fronts.pinch_c.size(); ++p)
      if (distance(s.exact, fronts.corner[p + 1]) < distance(s.exact, fronts.corner[nearest + 1])) nearest = p;
    s.c = fronts.pinch_c.empty() ? 0.0 : fronts.pinch_c[nearest];
  }
  std::stable_sort(seeds.begin(), seeds.end(), [](const Seed& a, const Seed& b) { return a.c < b.c; });
  return seeds;
}

// The diagonal of the part's bounding box.
double part_size(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  double lo_x = O[0].x, hi_x = lo_x, lo_y = O[0].y, hi_y = lo_y;
  for (const auto* chain : {&O, &I})
    for (Vec2 p : *chain) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  return std::hypot(hi_x - lo_x, hi_y - lo_y);
}

// Every track in order, the seeds with those added between them, and each one's point at
// every knot: its head and tail, and the point of each level curve where ψ equals its value.
struct PartTracks {
  std::vector<Seed> seeds;
  std::vector<std::vector<Vec2>> points;
};

PartTracks with_added(const std::vector<Seed>& seeds, const std::vector<std::vector<double>>& added, const KnotTable& knots,
                      const Fronts& fronts, const ChainSide& o, const ChainSide& i) {
  const std::size_t K = knots.K;
  PartTracks all;
  for (std::size_t k = 0; k <= seeds.size(); ++k) {
    for (double c : added[k]) {
      Seed s{Seed::Between, 0.0, {}};
      s.c = c;
      all.seeds.push_back(s);
      std::vector<Vec2>& pts = all.points.emplace_back(K);
      pts[0] = o.point_of(c);
      pts[K - 1] = i.point_of(c);
      for (std::size_t j = 1; j + 1 < K; ++j) pts[j] = fronts.at(j, c, pts[j - 1]);
    }
    if (k < seeds.size()) {
      all.seeds.push_back(seeds[k]);
      all.points.emplace_back(knots.points.begin() + std::ptrdiff_t(k * K), knots.points.begin() + std::ptrdiff_t((k + 1) * K));
    }
  }
  return all;
}

// The ends in the chains' order, exactly: rounding in the inverse maps must not swap two.
void keep_ends_in_chain_order(PartTracks& all, const ChainSide& o, const ChainSide& i) {
  const std::size_t n = all.seeds.size();
  std::vector<double> on_o(n), on_i(n);
  std::vector<char> o_fixed(n), i_fixed(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Seed& s = all.seeds[k];
    on_o[k] = s.fixed ? s.fixed_outer : s.kind == Seed::Outer ? s.pos : o.position_of(s.c);
    on_i[k] = s.fixed ? s.fixed_inner : s.kind == Seed::Inner ? s.pos : i.position_of(s.c);
    o_fixed[k] = s.fixed || s.kind == Seed::Outer;
    i_fixed[k] = s.fixed || s.kind == Seed::Inner;
  }
  make_monotone(on_o, o_fixed);
  make_monotone(on_i, i_fixed);
  for (std::size_t k = 0; k < n; ++k) {
    if (all.seeds[k].fixed) continue;
    if (!o_fixed[k]) all.points[k].front() = o.full.point_at(on_o[k]);
    if (!i_fixed[k]) all.points[k].back() = i.full.point_at(on_i[k]);
  }
}

// The tracks, each moving one on a timed spine (its arc-length table holds the knots' times).
std::vector<Track> timed_tracks(PartTracks& all, const std::vector<double>& taus, VertexTracks& out) {
  std::vector<Track> tracks;
  tracks.reserve(all.seeds.size());
  for (std::size_t k = 0; k < all.seeds.size(); ++k) {
    if (all.seeds[k].fixed) {
      tracks.push_back(Track::fixed(all.seeds[k].exact));
      continue;
    }
    Polyline spine;
    spine.pts = std::move(all.points[k]);
    spine.cum = taus;
    const Vec2 head = spine.pts.front(), tail = spine.pts.back();
    out.spines.push_back(std::move(spine));
    tracks.push_back(Track::make(head, tail, int(out.spines.size() - 1), 0.0, 1.0));
  }
  return tracks;
}

}  // namespace

std::vector<Track> harmonic_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I, VertexTracks& out,
                                 HarmonicTiming timing) {
  StageTimer timer;
  const MeshedPart part = mesh_and_solve(O, I);
  const double solve_seconds = timer.lap();
  const PartMesh& m = part.field.mesh;
  ChainSide o{chain_vertices(m, true), {}, &part.thin_o, Polyline(O)};
  ChainSide i{chain_vertices(m, false), {}, &part.thin_i, Polyline(I)};
  const MeshAdjacency adjacency(m);
  std::vector<LevelCurveWalker::Corner> corners = chain_corners(m, o, i);
  const StreamFunction psi = oriented_stream_function(part.field, adjacency, o, i);
  Fronts fronts;
  for (const auto& c : corners) fronts.corner.push_back(m.vertices[std::size_t(c.vertex)]);
  const LevelCurveWalker walker(part.field, adjacency, psi, std::move(corners));
  make_increasing(o.values), make_increasing(i.values);
  for (std::size_t k = 1; k + 1 < o.along.size(); ++k)
    if (m.role[std::size_t(o.along[k].second)] == BoundaryRole::Corner) fronts.pinch_c.push_back(o.values[k]);
  const std::vector<Seed> seeds = part_seeds(O, I, part, o, i, fronts);

  // The knots: the clock's, and more wherever the tracks' straight moves between two knots
  // stray from the level curve halfway (in u) between them by more than `knot_tol`, as where a
  // track turns a corner between two levels. Finer wobbles are the mesh's: a level set of ψ
  // crosses each triangle straight, so tracks wander by a fraction of a triangle between
  // levels, and halving would not settle them. Both tolerances are shares of the part's size:
  // `tol` is how far a front's chord may stray from its level curve (the frames' bar is 0.5 %).
  const double size = part_size(O, I), tol = 1e-3 * size, knot_tol = 5e-3 * size;
  KnotTable knots = make_knots(seeds, fronts, walker, o, i, part.field, timing, knot_tol);
  const double curve_seconds = timer.lap();
  const std::vector<std::vector<double>> added =
      refine_gaps(fronts, walker.segments(), seeds, knots, o.values.front(), o.values.back(), tol);
  PartTracks all = with_added(seeds, added, knots, fronts, o, i);
  knots.points = std::vector<Vec2>();
  keep_ends_in_chain_order(all, o, i);
  timer.report("  harmonic part |O|=%zu |I|=%zu (meshed %zu, %zu): %zu vertices, %zu knots; mesh+solve %.1f ms, "
               "level curves %.1f ms, tracks (%zu added) %.1f ms\n",
               O.size(), I.size(), part.thin_o.points.size(), part.thin_i.points.size(), m.vertices.size(), knots.K,
               1e3 * solve_seconds, 1e3 * curve_seconds, all.seeds.size() - seeds.size(), 1e3 * timer.lap());
  return timed_tracks(all, knots.taus, out);
}

}  // namespace coremorph::detail
