// Region growth: validation, the mesh, the parts' fields, and the frames' tracks (the design is
// in region_morph.hpp).
#include "coremorph/region_morph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/logit_field.hpp"
#include "detail/parallel.hpp"
#include "detail/polygon_area.hpp"
#include "detail/region_mesh.hpp"
#include "detail/region_parts.hpp"
#include "detail/region_pockets.hpp"
#include "detail/region_tracks.hpp"
#include "detail/stage_timer.hpp"
#include "detail/sublevel_area.hpp"

namespace coremorph {

RegionMorph::RegionMorph(std::shared_ptr<const RegionTracks> tracks, RegionMorphInfo info)
    : tracks_(std::move(tracks)), info_(std::move(info)) {}
std::size_t RegionMorph::vertex_count() const { return tracks_->vertex_count(); }
const std::vector<std::int32_t>& RegionMorph::triangles() const { return tracks_->triangles; }
const std::vector<RegionPiece>& RegionMorph::pieces() const { return tracks_->pieces; }
const std::vector<std::int32_t>& RegionMorph::parts() const { return tracks_->part_of; }
void RegionMorph::evaluate(double t, double* out) const { tracks_->evaluate(t, out); }
void RegionMorph::sample(const double* times, std::size_t count, double* out) const {
  const std::size_t stride = 2 * vertex_count();
  // Blocks of some microseconds: right after a morph the pool's threads are awake, and a block
  // costs them one atomic increment; small blocks share the frames evenly.
  const std::size_t grain = std::max<std::size_t>(1, 8192 / std::max<std::size_t>(1, vertex_count()));
  detail::parallel_for(count, grain, [&](std::size_t k) { tracks_->evaluate(times[k], out + k * stride); });
}

namespace {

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
    std::sort(sorted.begin(), sorted.end(), lexicographically_less);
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

// One part's field: logit(u) at its vertices (local order); u by cotangent weights held above a
// small positive floor, so that the discrete maximum principle holds on any mesh. tris: the
// part's triangles as indices into vs, its vertices; far_run and far_edges: its free core
// contacts (RegionParts).
detail::PartField solve_part(const RegionMesh& m, const std::vector<std::array<int, 3>>& tris, const std::vector<int>& vs,
                             std::vector<double> value, const std::vector<int>& far_run,
                             const std::vector<std::array<int, 2>>& far_edges) {
  detail::PartField f;
  bool has0 = false, has_outer = false;
  for (double v : value) has0 = has0 || v == 0.0, has_outer = has_outer || v > 0.0;
  if (!has0 || !has_outer) {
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
  weights.reserve(3 * tris.size());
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
  auto above = [&](int w, int v) { return f.u[std::size_t(w)] > f.u[std::size_t(v)] || (f.u[std::size_t(w)] == f.u[std::size_t(v)] && w > v); };
  std::vector<int> changes(vs.size(), 0);  // round each vertex, over the far edges of its triangles
  for (const auto& tri : tris)
    for (int k = 0; k < 3; ++k) {
      const int v = tri[std::size_t(k)], a = tri[std::size_t((k + 1) % 3)], b = tri[std::size_t((k + 2) % 3)];
      changes[std::size_t(v)] += above(a, v) != above(b, v);
    }
  const auto free_contact = [&](std::size_t v) { return !far_run.empty() && far_run[v] >= 0; };
  for (std::size_t v = 0; v < vs.size(); ++v)
    if (std::isnan(value[v]) && !free_contact(v) && changes[v] >= 4) f.saddles += changes[v] / 2 - 1;
  // A front first reaches a free contact at its lowest vertex, and joins the core there; at each
  // further local minimum along it, it closes a hole against the core, which then fills.
  std::vector<char> lowest(vs.size(), 1);
  for (const auto& [a, b] : far_edges) lowest[std::size_t(above(a, b) ? a : b)] = 0;
  int runs = 0, minima = 0;
  for (std::size_t v = 0; v < vs.size(); ++v)
    if (free_contact(v)) runs = std::max(runs, far_run[v] + 1), minima += lowest[v];
  f.joins = 2 * minima - runs;
  return f;
}

}  // namespace

RegionMorph morph_regions(const Region& A_in, const Region& B_in, const RegionMorphOptions& options) {
  RegionMorphInfo info;
  detail::StageTimer timer;
  // The parts are solved on the pool after a serial millisecond or so of meshing: keep it awake.
  if (detail::thread_count() > 1) detail::expect_parallel_loop();
  if (options.timing == HarmonicTiming::Speed) throw InputError("speed timing is for 3D growth; 2D takes area or level");
  const Region A = validated(A_in, "source"), B = validated(B_in, "target");
  const FillRule fill_a = fill_rule(A, options.source_fill, "source", info.repairs);
  const FillRule fill_b = fill_rule(B, options.target_fill, "target", info.repairs);
  const double max_edge = max_edge_for(size_of(A, B), options.max_edge);
  const double t_checks = timer.lap();
  std::optional<detail::RegionTriangulation> triangulation(std::in_place, A, fill_a, B, fill_b, max_edge);
  const double t_triangulate = timer.lap();

  RegionMesh mesh = triangulation->mesh();
  detail::RegionParts parts = detail::find_parts(mesh);
  const int added = detail::split_flat_pieces(mesh, parts);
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

  // Each part's field, area table and tracks in one task, the largest parts first: a large part
  // then runs on one thread while the others take the small ones. The last task frees CGAL's
  // triangulation (a tenth of the meshing time), on the thread that runs out of parts first:
  // beside the parts even where they all make one block.
  const std::size_t count = std::size_t(parts.count);
  std::vector<std::size_t> order(count);
  for (std::size_t p = 0; p < count; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return parts.triangles[a].size() > parts.triangles[b].size(); });
  std::vector<detail::PartField> fields(count);
  std::vector<detail::PartFrames> frames(count);
  // A part on a pocket of A∪B notes, as it is graded, how its root would let the frames enclose
  // the pocket; the few parts rerooted after are solved again.
  detail::PocketRoots roots(mesh, parts, options.timing);
  auto solve = [&](std::size_t p) {
    fields[p] = solve_part(mesh, parts.corners[p], parts.vertices[p], parts.value[p], parts.far_run[p], parts.far_edges[p]);
    frames[p] = detail::part_frames(mesh, parts, fields[p], p);
  };
  detail::parallel_for(count + 1, detail::part_grain(parts), [&](std::size_t k) {
    if (k == count) return triangulation.reset();
    const std::size_t p = order[k];
    roots.grade(mesh, parts, int(p));
    solve(p);
  });
  const std::vector<int> rerooted = roots.open(parts);
  detail::parallel_for(rerooted.size(), detail::part_grain(parts, &rerooted), [&](std::size_t k) { solve(std::size_t(rerooted[k])); });
  const double t_parts = timer.lap();
  auto tracks = std::make_shared<RegionTracks>(detail::build_tracks(mesh, parts, fields, std::move(frames), options.timing, info));
  timer.report("regions: checks %.2f ms, triangulation %.2f ms, parts and insertions %.2f ms, fields and tables %.2f ms, "
               "tracks %.2f ms (%zu triangles, %d parts, %d points added)\n", 1e3 * t_checks, 1e3 * t_triangulate,
               1e3 * t_mesh, 1e3 * t_parts, 1e3 * timer.lap(), mesh.triangles.size(), parts.count, added);
  info.core_components = parts.core_components;
  info.mesh_vertices = int(mesh.vertices.size());
  info.mesh_triangles = int(mesh.triangles.size());
  return RegionMorph(std::move(tracks), std::move(info));
}

}  // namespace coremorph
