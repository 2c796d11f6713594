// Region growth: validation, the parts and their fields, the timing, and the frames (the design
// is in region_morph.hpp).
#include "coremorph/region_morph.hpp"


#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/logit_field.hpp"
#include "detail/parallel.hpp"
#include "detail/polygon_area.hpp"
#include "detail/region_mesh.hpp"
#include "detail/stage_timer.hpp"
#include "detail/sublevel_area.hpp"
#include "detail/union_find.hpp"

namespace coremorph {

// What the frames are evaluated from. Output vertices: the mesh's own that some triangle uses
// (those only at the far end of their parts' fields are never a quad's fixed corner), then one per
// part triangle (its corner P2), then one per edge of a part (the point at the part's level on
// that edge).
// A part's field is kept as logit(u) (detail/sublevel_area.hpp), from two solves: for u and for
// 1 − u. The frames stay linear in u on each triangle.
using detail::kLogitBound;
using detail::logit;

class RegionTracks {
 public:
  struct EdgePoint {
    int a, b;  // mesh vertices, u(a) ≤ u(b) in the part's order
    int part;
  };
  struct Corner {  // P2 of a part triangle: on edge 01 (an edge point) up to u1, then on 12
    int edge01, v1, v2;
    int part;
  };
  using Clock = detail::PartClock<detail::SublevelArea>;

  std::vector<Vec2> fixed;           // every mesh vertex
  std::vector<detail::Level> level;  // its field's value (each part vertex is in one field, or on a boundary)
  std::vector<std::int32_t> emitted;  // the mesh vertices output, in output order
  std::vector<EdgePoint> edges;
  std::vector<Corner> corners;
  std::vector<Clock> clocks;
  std::vector<std::int32_t> triangles, part_of;
  std::vector<RegionPiece> pieces;

  std::size_t vertex_count() const { return emitted.size() + edges.size() + corners.size(); }

  void evaluate(double t, double* out) const {
    t = std::clamp(t, 0.0, 1.0);
    std::vector<detail::Level> at(clocks.size());
    for (std::size_t p = 0; p < clocks.size(); ++p) at[p] = detail::level_of(clocks[p].level(t));
    auto put = [&](std::size_t i, Vec2 v) { out[2 * i] = v.x, out[2 * i + 1] = v.y; };
    // The point at level s on the edge a → b; equal values: at a until s reaches them, then at b.
    auto along = [&](int a, int b, const detail::Level& s) {
      const detail::Level &la = level[std::size_t(a)], &lb = level[std::size_t(b)];
      if (s.l <= la.l && la.l < lb.l) return fixed[std::size_t(a)];
      if (s.l >= lb.l) return fixed[std::size_t(b)];
      if (!(lb.l > la.l)) return fixed[std::size_t(a)];
      const detail::EdgeFraction f = detail::level_fractions(la, lb, s);
      const Vec2 &p = fixed[std::size_t(a)], &q = fixed[std::size_t(b)];
      return Vec2{f.at(p.x, q.x), f.at(p.y, q.y)};
    };
    for (std::size_t i = 0; i < emitted.size(); ++i) put(i, fixed[std::size_t(emitted[i])]);
    const std::size_t c0 = emitted.size(), e0 = c0 + corners.size();
    for (std::size_t i = 0; i < edges.size(); ++i) put(e0 + i, along(edges[i].a, edges[i].b, at[std::size_t(edges[i].part)]));
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Corner& c = corners[i];
      const detail::Level& s = at[std::size_t(c.part)];
      if (s.l <= level[std::size_t(c.v1)].l) {
        const std::size_t j = e0 + std::size_t(c.edge01);
        out[2 * (c0 + i)] = out[2 * j], out[2 * (c0 + i) + 1] = out[2 * j + 1];
      } else {
        put(c0 + i, along(c.v1, c.v2, s));
      }
    }
  }
};

RegionMorph::RegionMorph(std::shared_ptr<const RegionTracks> tracks, RegionMorphInfo info)
    : tracks_(std::move(tracks)), info_(std::move(info)) {}
std::size_t RegionMorph::vertex_count() const { return tracks_->vertex_count(); }
const std::vector<std::int32_t>& RegionMorph::triangles() const { return tracks_->triangles; }
const std::vector<RegionPiece>& RegionMorph::pieces() const { return tracks_->pieces; }
const std::vector<std::int32_t>& RegionMorph::parts() const { return tracks_->part_of; }
void RegionMorph::evaluate(double t, double* out) const { tracks_->evaluate(t, out); }
void RegionMorph::sample(const double* times, std::size_t count, double* out) const {
  const std::size_t stride = 2 * vertex_count();
  detail::parallel_for(count, 8, [&](std::size_t k) { tracks_->evaluate(times[k], out + k * stride); });
}

namespace {

// Knots of a part's area table: enough for timing within a fraction of a percent, and the
// table's cost stays that many passes over the triangles the level crosses.
constexpr std::size_t kAreaKnots = 256;

using detail::RegionMesh;

// Finite, ≥ 3 distinct points, non-zero area; consecutive repeats and a closing repeat removed.
Region validated(const Region& in, const std::string& which) {
  if (in.empty()) throw InputError(which + " region is empty: it has no contours");
  Region out;
  double max_abs = 0, lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (std::size_t c = 0; c < in.size(); ++c) {
    auto where = [&] {
      std::ostringstream m;
      m << which << " contour " << c;
      return m.str();
    };
    std::vector<Vec2> p;
    for (std::size_t i = 0; i < in[c].size(); ++i) {
      const Vec2 v = in[c][i];
      if (!std::isfinite(v.x) || !std::isfinite(v.y))
        throw InputError(where() + " has a non-finite coordinate at point " + std::to_string(i));
      if (p.empty() || v.x != p.back().x || v.y != p.back().y) p.push_back(v);
      max_abs = std::max({max_abs, std::abs(v.x), std::abs(v.y)});
      lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x), lo_y = std::min(lo_y, v.y), hi_y = std::max(hi_y, v.y);
    }
    while (p.size() > 1 && p.back().x == p.front().x && p.back().y == p.front().y) p.pop_back();
    std::vector<Vec2> sorted = p;
    std::sort(sorted.begin(), sorted.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const auto distinct = std::unique(sorted.begin(), sorted.end(), [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }) - sorted.begin();
    if (distinct < 3)
      throw InputError(where() + " has fewer than 3 distinct points (" + std::to_string(distinct) + ")");
    bool collinear = true;
    for (const Vec2& v : p) collinear = collinear && cross(p[1] - p[0], v - p[0]) == 0.0;
    if (collinear) throw InputError(where() + " has zero area: its points are collinear");
    out.push_back(std::move(p));
  }
  detail::check_coordinate_range(max_abs, std::max(hi_x - lo_x, hi_y - lo_y), which + " region");
  return out;
}

// Even-odd contours that cross are filled by the nonzero rule; the repair is reported.
FillRule fill_rule(const Region& r, FillRule asked, const std::string& which, std::vector<std::string>& repairs) {
  if (asked == FillRule::NonZero) return asked;
  auto crossing = detail::find_crossing(r);
  if (!crossing) return FillRule::EvenOdd;
  std::ostringstream m;
  if (crossing->a == crossing->b) m << which << " contour " << crossing->a << " crosses or touches itself";
  else m << which << " contours " << crossing->a << " and " << crossing->b << " cross or touch";
  m << ": " << which << " is filled by the nonzero rule instead of even-odd";
  repairs.push_back(m.str());
  return FillRule::NonZero;
}

// The contours' total area (each counted whole), perimeter and bounding-box diagonal.
struct Size {
  double area = 0, perimeter = 0, diagonal = 0;
};

Size size_of(const Region& A, const Region& B) {
  Size out;
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const Region* r : {&A, &B})
    for (const auto& c : *r) {
      out.area += std::abs(detail::signed_area(c));
      for (std::size_t i = 0, n = c.size(); i < n; ++i) {
        out.perimeter += distance(c[i], c[(i + 1) % n]);
        lo_x = std::min(lo_x, c[i].x), hi_x = std::max(hi_x, c[i].x), lo_y = std::min(lo_y, c[i].y), hi_y = std::max(hi_y, c[i].y);
      }
    }
  out.diagonal = std::hypot(hi_x - lo_x, hi_y - lo_y);
  return out;
}

// The longest mesh edge: by default half the mean stroke width (2·area / perimeter), so that
// thin strokes get a few triangles across, within 1/400 and 1/40 of the regions' diagonal.
double max_edge_for(const Size& size, double asked) {
  if (!(asked >= 0) || !std::isfinite(asked))
    throw InputError("max_edge must be a non-negative number, got " + std::to_string(asked));
  const double h = asked > 0 ? asked : std::clamp(0.5 * size.area / size.perimeter, size.diagonal / 400, size.diagonal / 40);
  if (size.perimeter / h + size.area / (0.8 * h * h) > 2e7)
    throw InputError("max_edge " + std::to_string(h) + " would mesh the regions with over 20,000,000 points; "
                     "choose a larger one");
  return h;
}

// The parts of a mesh and the boundary values of their fields.
struct Parts {
  std::vector<int> of;         // per triangle: its part, -1 for core
  std::vector<bool> absorbed;  // per part
  int count = 0, core_components = 0;
  // Per part: its triangles, its vertices (mesh indices) and their values: 0 (touches the
  // core), 1 (rest of the boundary) or NaN (interior, free), and its triangles' corners as
  // indices into its vertices.
  std::vector<std::vector<int>> triangles, vertices;
  std::vector<std::vector<std::array<int, 3>>> corners;
  std::vector<std::vector<double>> value;
};

Parts find_parts(const RegionMesh& m) {
  const std::size_t nt = m.triangles.size(), nv = m.vertices.size();
  detail::UnionFind uf(nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int n = m.neighbours[t][std::size_t(k)];
      if (n >= 0 && m.kind[std::size_t(n)] == m.kind[t]) uf.join(int(t), n);
    }
  Parts P;
  P.of.assign(nt, -1);
  std::unordered_map<int, int> part_of_root, core_roots;
  for (std::size_t t = 0; t < nt; ++t) {
    const int root = uf.find(int(t));
    if (m.kind[t] == RegionPiece::Core) {
      core_roots.emplace(root, 0);
      continue;
    }
    auto [it, fresh] = part_of_root.emplace(root, P.count);
    if (fresh) ++P.count, P.absorbed.push_back(m.kind[t] == RegionPiece::Absorbed);
    P.of[t] = it->second;
  }
  P.core_components = int(core_roots.size());
  // Per vertex: touches core, lies on the outside of A∪B; per (part, vertex): incident count.
  std::vector<char> core(nv, 0), outside(nv, 0);
  std::vector<int> degree(nv, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = m.triangles[t][std::size_t(k)];
      ++degree[std::size_t(v)];
      if (m.kind[t] == RegionPiece::Core) core[std::size_t(v)] = 1;
      if (m.neighbours[t][std::size_t(k)] < 0)  // the edge opposite corner k
        outside[std::size_t(m.triangles[t][std::size_t((k + 1) % 3)])] = 1,
            outside[std::size_t(m.triangles[t][std::size_t((k + 2) % 3)])] = 1;
    }
  P.vertices.resize(std::size_t(P.count));
  P.value.resize(std::size_t(P.count));
  std::vector<int> local_degree(nv, 0), stamp(nv, -1), slot(nv, -1);
  P.triangles.resize(std::size_t(P.count));
  P.corners.resize(std::size_t(P.count));
  for (std::size_t t = 0; t < nt; ++t)
    if (P.of[t] >= 0) P.triangles[std::size_t(P.of[t])].push_back(int(t));
  for (int p = 0; p < P.count; ++p) {
    auto& vs = P.vertices[std::size_t(p)];
    for (int t : P.triangles[std::size_t(p)]) {
      std::array<int, 3> local;
      for (int k = 0; k < 3; ++k) {
        const int v = m.triangles[std::size_t(t)][std::size_t(k)];
        if (stamp[std::size_t(v)] != p)
          stamp[std::size_t(v)] = p, local_degree[std::size_t(v)] = 0, slot[std::size_t(v)] = int(vs.size()), vs.push_back(v);
        ++local_degree[std::size_t(v)];
        local[std::size_t(k)] = slot[std::size_t(v)];
      }
      P.corners[std::size_t(p)].push_back(local);
    }
    auto& val = P.value[std::size_t(p)];
    for (int v : vs) {
      const bool interior = local_degree[std::size_t(v)] == degree[std::size_t(v)] && !outside[std::size_t(v)];
      val.push_back(interior ? NAN : core[std::size_t(v)] ? 0.0 : 1.0);
    }
  }
  return P;
}

// Points to add so that every part's field is non-constant on every triangle and edge inside
// it: the centroid of a triangle whose corners are all boundary with one value (an ear), and the
// midpoint of an inner edge whose ends are (a chord).
std::vector<Vec2> points_to_add(const RegionMesh& m, const Parts& P) {
  std::vector<Vec2> out;
  std::vector<double> value(m.vertices.size(), NAN);
  for (int p = 0; p < P.count; ++p) {
    const auto& vs = P.vertices[std::size_t(p)];
    for (std::size_t i = 0; i < vs.size(); ++i) value[std::size_t(vs[i])] = P.value[std::size_t(p)][i];
    for (int t : P.triangles[std::size_t(p)]) {
      const auto& tri = m.triangles[std::size_t(t)];
      const double a = value[std::size_t(tri[0])], b = value[std::size_t(tri[1])], c = value[std::size_t(tri[2])];
      if (a == b && b == c) {  // NaN never compares equal: interior corners are never ears
        out.push_back((1.0 / 3.0) * (m.vertices[std::size_t(tri[0])] + m.vertices[std::size_t(tri[1])] + m.vertices[std::size_t(tri[2])]));
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int n = m.neighbours[std::size_t(t)][std::size_t(k)];
        const int u = tri[std::size_t((k + 1) % 3)], v = tri[std::size_t((k + 2) % 3)];
        if (n > t && P.of[std::size_t(n)] == p && value[std::size_t(u)] == value[std::size_t(v)])
          out.push_back(0.5 * (m.vertices[std::size_t(u)] + m.vertices[std::size_t(v)]));
      }
    }
  }
  return out;
}

// The interior vertex farthest (along edges) from the part's boundary, or -1.
// One part's field: logit(u) at its vertices (local order); u by cotangent weights held above a
// small positive floor, so that the discrete maximum principle holds on any mesh.
struct Field {
  std::vector<double> u;
  int seed = -1;     // local index, or -1
  int saddles = 0;
};

// tris: the part's triangles as indices into vs, its vertices.
Field solve_part(const RegionMesh& m, const std::vector<std::array<int, 3>>& tris, const std::vector<int>& vs,
                 std::vector<double> value) {
  Field f;
  bool has0 = false, has1 = false;
  for (double v : value) has0 = has0 || v == 0.0, has1 = has1 || v == 1.0;
  if (!has0 || !has1) {
    std::vector<detail::WeightedEdge> lengths;
    for (const auto& tri : tris)
      for (int k = 0; k < 3; ++k) {
        const int a = tri[std::size_t(k)], b = tri[std::size_t((k + 1) % 3)];
        lengths.push_back({a, b, distance(m.vertices[std::size_t(vs[std::size_t(a)])], m.vertices[std::size_t(vs[std::size_t(b)])])});
      }
    f.seed = detail::farthest_unvalued(value, lengths);
    if (f.seed >= 0) value[std::size_t(f.seed)] = has0 ? 1.0 : 0.0;
  }
  std::vector<detail::WeightedEdge> weights;
  for (const auto& tri : tris)
    for (int k = 0; k < 3; ++k) {
      const int i = tri[std::size_t((k + 1) % 3)], j = tri[std::size_t((k + 2) % 3)];
      const Vec2 o = m.vertices[std::size_t(vs[std::size_t(tri[std::size_t(k)])])];
      const Vec2 a = m.vertices[std::size_t(vs[std::size_t(i)])] - o, b = m.vertices[std::size_t(vs[std::size_t(j)])] - o;
      const double c = std::abs(cross(a, b));
      // Half the cotangent of the angle at o, held above a floor: a negative weight breaks the
      // maximum principle, and a constrained Delaunay mesh has obtuse angles at constraints.
      weights.push_back({i, j, std::max(0.5 * dot(a, b) / std::max(c, 1e-300), 1e-6)});
    }
  f.u = detail::harmonic_logits(value, weights);
  // Saddles: interior vertices round which u − u(v) changes sign four or more times (ties
  // broken by index, as the frames order equal values).
  std::vector<std::vector<std::pair<int, int>>> link(vs.size());
  for (const auto& tri : tris)
    for (int k = 0; k < 3; ++k) link[std::size_t(tri[std::size_t(k)])].push_back({tri[std::size_t((k + 1) % 3)], tri[std::size_t((k + 2) % 3)]});
  auto above = [&](int w, int v) { return f.u[std::size_t(w)] > f.u[std::size_t(v)] || (f.u[std::size_t(w)] == f.u[std::size_t(v)] && w > v); };
  for (std::size_t v = 0; v < vs.size(); ++v) {
    if (!std::isnan(value[v])) continue;
    int changes = 0;
    for (auto [a, b] : link[v]) changes += above(a, int(v)) != above(b, int(v));
    if (changes >= 4) f.saddles += changes / 2 - 1;
  }
  return f;
}

}  // namespace

RegionMorph morph_regions(const Region& A_in, const Region& B_in, const RegionMorphOptions& options) {
  RegionMorphInfo info;
  detail::StageTimer timer;
  if (options.timing == HarmonicTiming::Speed) throw InputError("speed timing is for 3D growth; 2D takes area or level");
  const Region A = validated(A_in, "source"), B = validated(B_in, "target");
  const FillRule fill_a = fill_rule(A, options.source_fill, "source", info.repairs);
  const FillRule fill_b = fill_rule(B, options.target_fill, "target", info.repairs);
  const double max_edge = max_edge_for(size_of(A, B), options.max_edge);
  const double t_checks = timer.lap();
  detail::RegionTriangulation triangulation(A, fill_a, B, fill_b, max_edge);
  const double t_triangulate = timer.lap();

  RegionMesh mesh = triangulation.mesh();
  Parts parts = find_parts(mesh);
  int added = 0;
  for (int round = 0; round < 8; ++round) {
    const std::vector<Vec2> extra = points_to_add(mesh, parts);
    if (extra.empty()) break;
    triangulation.insert(extra);
    added += int(extra.size());
    mesh = triangulation.mesh();
    parts = find_parts(mesh);
  }
  const double t_mesh = timer.lap();
  double area_a = 0, area_b = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double a = 0.5 * cross(mesh.vertices[std::size_t(tri[1])] - mesh.vertices[std::size_t(tri[0])],
                                 mesh.vertices[std::size_t(tri[2])] - mesh.vertices[std::size_t(tri[0])]);
    if (mesh.kind[t] != RegionPiece::Grown) area_a += a;
    if (mesh.kind[t] != RegionPiece::Absorbed) area_b += a;
  }
  if (!(area_a > 0)) throw InputError("source region is empty: its contours enclose no area under its fill rule");
  if (!(area_b > 0)) throw InputError("target region is empty: its contours enclose no area under its fill rule");

  const std::vector<std::vector<int>>& tris = parts.triangles;
  std::vector<Field> fields(std::size_t(parts.count));
  detail::parallel_for(std::size_t(parts.count), 4, [&](std::size_t p) {
    fields[p] = solve_part(mesh, parts.corners[p], parts.vertices[p], parts.value[p]);
  });

  const double t_solve = timer.lap();
  auto tracks = std::make_shared<RegionTracks>();
  tracks->fixed = mesh.vertices;
  // Output vertices: the mesh's, then one corner per part triangle, then the edge points.
  std::size_t part_triangles = 0;
  for (const auto& ts : tris) part_triangles += ts.size();
  const int c0 = int(mesh.vertices.size()), e0 = c0 + int(part_triangles);
  std::vector<double> u_of(mesh.vertices.size(), 0.0);
  for (int p = 0; p < parts.count; ++p) {
    const Field& f = fields[std::size_t(p)];
    const auto& vs = parts.vertices[std::size_t(p)];
    for (std::size_t i = 0; i < vs.size(); ++i) u_of[std::size_t(vs[i])] = f.u[i];
    info.seeded_parts += f.seed >= 0;
    info.topology_events += (f.seed >= 0) + f.saddles;

    // The part's clock, from its triangles' corner values.
    std::vector<std::array<double, 3>> corners;
    std::vector<double> areas;
    for (int t : tris[std::size_t(p)]) {
      const auto& tri = mesh.triangles[std::size_t(t)];
      std::array<double, 3> c{u_of[std::size_t(tri[0])], u_of[std::size_t(tri[1])], u_of[std::size_t(tri[2])]};
      std::sort(c.begin(), c.end());
      corners.push_back(c);
      areas.push_back(0.5 * std::abs(cross(mesh.vertices[std::size_t(tri[1])] - mesh.vertices[std::size_t(tri[0])],
                                           mesh.vertices[std::size_t(tri[2])] - mesh.vertices[std::size_t(tri[0])])));
    }
    tracks->clocks.push_back({bool(parts.absorbed[std::size_t(p)]), options.timing, detail::SublevelArea(corners, areas, kAreaKnots)});
    // Slivers of rounding (where outlines coincide) are parts too, but not counted as such.
    if (tracks->clocks.back().measure.total() > 1e-12 * (area_a + area_b))
      (parts.absorbed[std::size_t(p)] ? info.absorbed_parts : info.grown_parts) += 1;
    // Edge points (shared by the part's triangles) and the output triangles.
    std::unordered_map<std::uint64_t, int> edge_index;
    auto lower = [&](int a, int b) {  // the part's order: by u, ties by index
      return u_of[std::size_t(a)] < u_of[std::size_t(b)] || (u_of[std::size_t(a)] == u_of[std::size_t(b)] && a < b);
    };
    auto edge_point = [&](int a, int b) {  // a lower than b
      const std::uint64_t key = (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
      auto [it, fresh] = edge_index.emplace(key, int(tracks->edges.size()));
      if (fresh) tracks->edges.push_back({a, b, p});
      return it->second;
    };
    for (int t : tris[std::size_t(p)]) {
      std::array<int, 3> v = mesh.triangles[std::size_t(t)];
      // Sort the corners by the part's order; an odd permutation flips the orientation.
      bool flipped = false;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
          if (lower(v[std::size_t(j + 1)], v[std::size_t(j)])) std::swap(v[std::size_t(j)], v[std::size_t(j + 1)]), flipped = !flipped;
      const int e01 = edge_point(v[0], v[1]), e02 = edge_point(v[0], v[2]);
      const int corner = c0 + int(tracks->corners.size());
      tracks->corners.push_back({e01, v[1], v[2], p});
      // The quad v0, P1, P2, P3 as two triangles, counter-clockwise.
      const int p1 = e0 + e01, p3 = e0 + e02;
      const std::array<int, 6> quad = flipped ? std::array<int, 6>{v[0], corner, p1, v[0], p3, corner}
                                              : std::array<int, 6>{v[0], p1, corner, v[0], corner, p3};
      tracks->triangles.insert(tracks->triangles.end(), quad.begin(), quad.end());
      for (int k = 0; k < 2; ++k) {
        tracks->part_of.push_back(p);
        tracks->pieces.push_back(parts.absorbed[std::size_t(p)] ? RegionPiece::Absorbed : RegionPiece::Grown);
      }
    }
  }
  for (double u : u_of) tracks->level.push_back(detail::level_of(u));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.kind[t] == RegionPiece::Core) {
      for (int v : mesh.triangles[t]) tracks->triangles.push_back(v);
      tracks->pieces.push_back(RegionPiece::Core);
      tracks->part_of.push_back(-1);
    }
  timer.report("regions: checks %.2f ms, triangulation %.2f ms, parts and insertions %.2f ms, fields %.2f ms, "
               "tracks %.2f ms (%zu triangles, %d parts, %d points added)\n", 1e3 * t_checks, 1e3 * t_triangulate,
               1e3 * t_mesh, 1e3 * t_solve, 1e3 * timer.lap(), mesh.triangles.size(), parts.count, added);
  // Only the mesh vertices that triangles use are output; corners and edge points move down.
  {
    const int nv = int(mesh.vertices.size());
    std::vector<char> used(mesh.vertices.size(), 0);
    for (std::int32_t i : tracks->triangles)
      if (i < nv) used[std::size_t(i)] = 1;
    std::vector<std::int32_t> out_index(mesh.vertices.size(), -1);
    for (int v = 0; v < nv; ++v)
      if (used[std::size_t(v)]) out_index[std::size_t(v)] = std::int32_t(tracks->emitted.size()), tracks->emitted.push_back(v);
    const int shift = nv - int(tracks->emitted.size());
    for (std::int32_t& i : tracks->triangles) i = i < nv ? out_index[std::size_t(i)] : i - shift;
  }
  info.core_components = parts.core_components;
  info.mesh_vertices = int(mesh.vertices.size());
  info.mesh_triangles = int(mesh.triangles.size());
  return RegionMorph(std::move(tracks), std::move(info));
}

}  // namespace coremorph
