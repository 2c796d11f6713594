// The frames of region growth: building their tracks from the parts' fields, and evaluating them.
#include "detail/region_tracks.hpp"

#include <algorithm>

namespace coremorph {

void RegionTracks::evaluate(double t, double* out) const {
  t = std::clamp(t, 0.0, 1.0);
  // The point at level s between ends at levels la ≤ lb (at pa, pb); equal values: at a until
  // s reaches them, then at b.
  // (s ≤ a with a < b: at a; s ≥ b: at b; a = b below it: at a, in the order of the cases.)
  auto along = [](Vec2 pa, Vec2 pb, const detail::Level& la, const detail::Level& lb, const detail::Level& s) {
    if (s.l >= lb.l) return pb;
    if (s.l <= la.l || !(lb.l > la.l)) return pa;
    const detail::EdgeFraction f = detail::level_fractions(la, lb, s);
    return Vec2{f.at(pa.x, pb.x), f.at(pa.y, pb.y)};
  };
  std::copy(emitted_xy.begin(), emitted_xy.end(), out);
  double* const corner_out = out + 2 * emitted.size();
  double* const edge_out = corner_out + 2 * corners.size();
  for (std::size_t p = 0; p < clocks.size(); ++p) {
    const detail::Level s = clocks[p].shown_level(t);
    for (std::size_t i = std::size_t(edge_start[p]); i < std::size_t(edge_start[p + 1]); ++i) {
      const EdgePoint& e = edges[i];
      const Vec2 q = along(e.pa, e.pb, e.la, e.lb, s);
      edge_out[2 * i] = q.x, edge_out[2 * i + 1] = q.y;
    }
    for (std::size_t i = std::size_t(corner_start[p]); i < std::size_t(corner_start[p + 1]); ++i) {
      const Corner& c = corners[i];
      const Vec2 q = s.l <= c.l1.l ? Vec2{edge_out[2 * std::size_t(c.edge01)], edge_out[2 * std::size_t(c.edge01) + 1]}
                                   : along(c.p1, c.p2, c.l1, c.l2, s);
      corner_out[2 * i] = q.x, corner_out[2 * i + 1] = q.y;
    }
  }
}

namespace detail {
namespace {

// Knots of a large part's area table: enough for timing within a fraction of a percent, and the
// table's cost stays that many passes over the triangles the level crosses. A part of up to
// kExactTriangles triangles has every corner value as a knot, and so exact timing.
constexpr std::size_t kAreaKnots = 256, kExactTriangles = 1000;

double area_of(const RegionMesh& m, const std::array<int, 3>& tri) {
  return 0.5 * cross(m.vertices[std::size_t(tri[1])] - m.vertices[std::size_t(tri[0])],
                     m.vertices[std::size_t(tri[2])] - m.vertices[std::size_t(tri[0])]);
}

// Part p's area table, from its triangles' corner values.
SublevelArea area_table(const RegionMesh& m, const RegionParts& parts, const PartField& f, std::size_t p) {
  std::vector<std::array<double, 3>> corners;
  std::vector<double> areas;
  corners.reserve(parts.triangles[p].size());
  areas.reserve(parts.triangles[p].size());
  for (std::size_t k = 0; k < parts.triangles[p].size(); ++k) {
    const auto& local = parts.corners[p][k];
    std::array<double, 3> c{f.u[std::size_t(local[0])], f.u[std::size_t(local[1])], f.u[std::size_t(local[2])]};
    std::sort(c.begin(), c.end());
    corners.push_back(c);
    areas.push_back(std::abs(area_of(m, m.triangles[std::size_t(parts.triangles[p][k])])));
  }
  return SublevelArea(corners, areas, corners.size() <= kExactTriangles ? 0 : kAreaKnots);
}

// Part p's edge points, corners and quads (into out).
void part_tracks(const RegionMesh& m, const RegionParts& parts, const PartField& f, std::size_t p, PartFrames& out) {
  std::vector<Level> level(f.u.size());
  for (std::size_t i = 0; i < f.u.size(); ++i) level[i] = level_of(f.u[i]);
  // The part's edge points so far, listed from their lower end: (upper end, index), chained.
  struct Link {
    int upper;
    std::int32_t index, next;
  };
  std::vector<std::int32_t> head(f.u.size(), -1);
  std::vector<Link> links;
  links.reserve(2 * parts.triangles[p].size());
  auto edge_point = [&](int a, int b, int la, int lb) {  // mesh vertices a lower than b; local la, lb
    for (std::int32_t k = head[std::size_t(la)]; k >= 0; k = links[std::size_t(k)].next)
      if (links[std::size_t(k)].upper == lb) return links[std::size_t(k)].index;
    links.push_back({lb, std::int32_t(out.edges.size()), head[std::size_t(la)]});
    head[std::size_t(la)] = std::int32_t(links.size() - 1);
    out.edges.push_back({level[std::size_t(la)], level[std::size_t(lb)], m.vertices[std::size_t(a)], m.vertices[std::size_t(b)]});
    return links.back().index;
  };
  out.corners.reserve(parts.triangles[p].size());
  out.quads.reserve(parts.triangles[p].size());
  for (std::size_t k = 0; k < parts.triangles[p].size(); ++k) {
    std::array<int, 3> v = m.triangles[std::size_t(parts.triangles[p][k])], local = parts.corners[p][k];
    auto lower = [&](int i, int j) {  // the part's order: by u, ties by mesh index
      const double ui = f.u[std::size_t(local[std::size_t(i)])], uj = f.u[std::size_t(local[std::size_t(j)])];
      return ui < uj || (ui == uj && v[std::size_t(i)] < v[std::size_t(j)]);
    };
    // Sort the corners by the part's order; an odd permutation flips the orientation.
    bool flipped = false;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2 - i; ++j)
        if (lower(j + 1, j))
          std::swap(v[std::size_t(j)], v[std::size_t(j + 1)]), std::swap(local[std::size_t(j)], local[std::size_t(j + 1)]),
              flipped = !flipped;
    const std::int32_t e01 = edge_point(v[0], v[1], local[0], local[1]), e02 = edge_point(v[0], v[2], local[0], local[2]);
    out.corners.push_back({level[std::size_t(local[1])], level[std::size_t(local[2])], m.vertices[std::size_t(v[1])],
                           m.vertices[std::size_t(v[2])], e01});
    out.quads.push_back({v[0], e01, e02, flipped});
  }
}

// Appends part p's tracks, and its quads as two triangles each, counter-clockwise, with mesh
// vertices for the fixed corner and c0 + corner, e0 + edge point for the moving ones.
void append_part(PartFrames&& part, std::int32_t p, RegionPiece piece, std::int32_t c0, std::int32_t e0, RegionTracks& tr) {
  const std::int32_t first_edge = std::int32_t(tr.edges.size()), first_corner = std::int32_t(tr.corners.size());
  tr.edge_start.push_back(first_edge);
  tr.corner_start.push_back(first_corner);
  tr.edges.insert(tr.edges.end(), part.edges.begin(), part.edges.end());
  for (RegionTracks::Corner& c : part.corners) c.edge01 += first_edge, tr.corners.push_back(c);
  for (std::size_t k = 0; k < part.quads.size(); ++k) {
    const PartFrames::Quad& q = part.quads[k];
    const std::int32_t corner = c0 + first_corner + std::int32_t(k), p1 = e0 + first_edge + q.e01, p3 = e0 + first_edge + q.e02;
    const std::array<std::int32_t, 6> quad = q.flipped ? std::array<std::int32_t, 6>{q.v0, corner, p1, q.v0, p3, corner}
                                                       : std::array<std::int32_t, 6>{q.v0, p1, corner, q.v0, corner, p3};
    tr.triangles.insert(tr.triangles.end(), quad.begin(), quad.end());
    tr.part_of.insert(tr.part_of.end(), 2, p);
    tr.pieces.insert(tr.pieces.end(), 2, piece);
  }
}

// Only the mesh vertices that triangles use are output; corners and edge points move down.
void drop_unused_vertices(std::size_t mesh_vertices, RegionTracks& tr) {
  const std::int32_t nv = std::int32_t(mesh_vertices);
  std::vector<char> used(mesh_vertices, 0);
  for (std::int32_t i : tr.triangles)
    if (i < nv) used[std::size_t(i)] = 1;
  std::vector<std::int32_t> out_index(mesh_vertices, -1);
  const std::size_t kept = std::size_t(std::count(used.begin(), used.end(), 1));
  tr.emitted.reserve(kept), tr.emitted_xy.reserve(2 * kept);
  for (std::int32_t v = 0; v < nv; ++v)
    if (used[std::size_t(v)]) {
      out_index[std::size_t(v)] = std::int32_t(tr.emitted.size()), tr.emitted.push_back(v);
      tr.emitted_xy.insert(tr.emitted_xy.end(), {tr.fixed[std::size_t(v)].x, tr.fixed[std::size_t(v)].y});
    }
  const std::int32_t shift = nv - std::int32_t(tr.emitted.size());
  for (std::int32_t& i : tr.triangles) i = i < nv ? out_index[std::size_t(i)] : i - shift;
}

}  // namespace

PartFrames part_frames(const RegionMesh& mesh, const RegionParts& parts, const PartField& field, std::size_t p) {
  PartFrames out;
  out.table = area_table(mesh, parts, field, p);
  part_tracks(mesh, parts, field, p, out);
  return out;
}

RegionTracks build_tracks(const RegionMesh& mesh, const RegionParts& parts, const std::vector<PartField>& fields,
                          std::vector<PartFrames>&& frames, HarmonicTiming timing, RegionMorphInfo& info) {
  RegionTracks tr;
  tr.fixed = mesh.vertices;
  const std::size_t count = std::size_t(parts.count);
  double total = 0;  // area(A) + area(B)
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    total += std::abs(area_of(mesh, mesh.triangles[t])) * (mesh.kind[t] == RegionPiece::Core ? 2 : 1);
  std::size_t part_triangles = 0;
  for (const auto& ts : parts.triangles) part_triangles += ts.size();
  const std::int32_t c0 = std::int32_t(mesh.vertices.size()), e0 = c0 + std::int32_t(part_triangles);
  tr.corners.reserve(part_triangles);
  tr.edges.reserve(2 * part_triangles);
  std::size_t out_triangles = 0;  // two per quad, and the core's
  for (const PartFrames& f : frames) out_triangles += 2 * f.quads.size();
  for (RegionPiece kind : mesh.kind) out_triangles += kind == RegionPiece::Core;
  tr.triangles.reserve(3 * out_triangles), tr.part_of.reserve(out_triangles), tr.pieces.reserve(out_triangles);
  tr.clocks.reserve(count), tr.edge_start.reserve(count + 1), tr.corner_start.reserve(count + 1);
  for (std::size_t p = 0; p < count; ++p) {
    info.seeded_parts += fields[p].seed >= 0;
    info.topology_events += (fields[p].seed >= 0) + fields[p].saddles;
    // Slivers of rounding (where outlines coincide) are parts too, but not counted as such.
    if (frames[p].table.total() > 1e-12 * total)
      (parts.absorbed[p] ? info.absorbed_parts : info.grown_parts) += 1, info.topology_events += fields[p].joins;
    tr.clocks.push_back({bool(parts.absorbed[p]), timing, std::move(frames[p].table)});
    append_part(std::move(frames[p]), std::int32_t(p), parts.absorbed[p] ? RegionPiece::Absorbed : RegionPiece::Grown, c0, e0, tr);
  }
  tr.edge_start.push_back(std::int32_t(tr.edges.size()));
  tr.corner_start.push_back(std::int32_t(tr.corners.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.kind[t] == RegionPiece::Core) {
      tr.triangles.insert(tr.triangles.end(), mesh.triangles[t].begin(), mesh.triangles[t].end());
      tr.pieces.push_back(RegionPiece::Core);
      tr.part_of.push_back(-1);
    }
  drop_unused_vertices(mesh.vertices.size(), tr);
  return tr;
}

}  // namespace detail
}  // namespace coremorph
