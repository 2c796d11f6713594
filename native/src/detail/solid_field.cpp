// Part meshes and fields for harmonic growth in 3D (design in solid_field.hpp).
#include "detail/solid_field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "detail/logit_field.hpp"
#include "detail/mesh_cgal.hpp"
#include "detail/parallel.hpp"
#include "detail/stage_timer.hpp"
#include "detail/sublevel_area.hpp"
#include "detail/tet_faces.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// One part's mesh, numbered locally: its boundary points first (in the order of `global`).
struct PartMesh {
  std::vector<int> global;  // per boundary point: its index in SolidParts::points
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
  std::vector<double> value;  // boundary values; NaN inside
  std::vector<Tri> faces;     // the part's faces, local
  std::vector<double> logit;
  bool seeded = false;
};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// The tetrahedra inside the part: TetGen fills the cavities of a part with cavities too. A
// tetrahedron that has a boundary face facing its own way is inside; so is everything reached
// from one without crossing a boundary face.
std::vector<std::array<int, 4>> inside_tets(const std::vector<std::array<int, 4>>& tets, const std::vector<Tri>& faces) {
  std::unordered_map<FaceKey, Tri, FaceKeyHash> boundary;
  for (const Tri& f : faces) boundary.emplace(sorted_key(f), f);
  UnionFind uf(tets.size());
  std::unordered_map<FaceKey, int, FaceKeyHash> open;
  std::vector<char> in(tets.size(), 0);
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Tri f = outward_face(tets[t], i);
      const FaceKey key = sorted_key(f);
      auto b = boundary.find(key);
      if (b != boundary.end()) {
        if (same_orientation(b->second, f)) in[t] = 1;
        continue;
      }
      auto [it, fresh] = open.emplace(key, int(t));
      if (!fresh) uf.join(int(t), it->second);
    }
  std::vector<char> keep(tets.size(), 0);
  for (std::size_t t = 0; t < tets.size(); ++t)
    if (in[t]) keep[std::size_t(uf.find(int(t)))] = 1;
  std::vector<std::array<int, 4>> out;
  for (std::size_t t = 0; t < tets.size(); ++t)
    if (keep[std::size_t(uf.find(int(t)))]) out.push_back(tets[t]);
  return out;
}

// Splits interior edges whose ends carry the same boundary value, at their midpoints (whose
// value the field sets), longest first and one per edge ring and round, for up to four rounds.
void split_flat_edges(PartMesh& m) {
  std::unordered_map<std::uint64_t, char> on_boundary;
  for (const Tri& f : m.faces)
    for (int k = 0; k < 3; ++k) on_boundary.emplace(edge_key(f[std::size_t(k)], f[std::size_t((k + 1) % 3)]), 1);
  auto flat = [&](int a, int b) {
    const double x = m.value[std::size_t(a)], y = m.value[std::size_t(b)];
    return !std::isnan(x) && x == y && !on_boundary.count(edge_key(a, b));
  };
  for (int round = 0; round < 4; ++round) {
    std::unordered_map<std::uint64_t, std::vector<int>> ring;
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (const auto& e : kTetEdges) {
        const int a = m.tets[t][std::size_t(e[0])], b = m.tets[t][std::size_t(e[1])];
        if (flat(a, b)) ring[edge_key(a, b)].push_back(int(t));
      }
    if (ring.empty()) return;
    std::vector<std::pair<double, std::uint64_t>> todo;
    for (const auto& [key, tets] : ring) {
      const Vec3 &x = m.points[std::size_t(key >> 32)], &y = m.points[std::size_t(key & 0xffffffffu)];
      todo.emplace_back(-std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]), key);
    }
    std::sort(todo.begin(), todo.end());  // longest first; ties by edge, so the order is fixed
    std::vector<char> taken(m.tets.size(), 0);
    for (const auto& [length, key] : todo) {
      const auto& r = ring[key];
      if (std::any_of(r.begin(), r.end(), [&](int t) { return taken[std::size_t(t)] != 0; })) continue;
      const int a = int(key >> 32), b = int(key & 0xffffffffu), mid = int(m.points.size());
      const Vec3 &x = m.points[std::size_t(a)], &y = m.points[std::size_t(b)];
      m.points.push_back({0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1]), 0.5 * (x[2] + y[2])});
      m.value.push_back(kNone);
      for (int t : r) {
        taken[std::size_t(t)] = 1;
        std::array<int, 4> first = m.tets[std::size_t(t)], second = first;  // a → mid, b → mid: both keep their orientation
        for (int& v : first)
          if (v == a) v = mid;
        for (int& v : second)
          if (v == b) v = mid;
        m.tets[std::size_t(t)] = first;
        m.tets.push_back(second);
        taken.push_back(1);
      }
    }
  }
}

// The stiffness weights of one tetrahedron: −|T| ∇φ_i·∇φ_j for each of its six edges.
std::array<double, 6> stiffness(const std::vector<Vec3>& p, const std::array<int, 4>& t) {
  const Vec3& o = p[std::size_t(t[0])];
  Eigen::Matrix3d E;
  for (int k = 1; k < 4; ++k)
    for (int c = 0; c < 3; ++c) E(k - 1, c) = p[std::size_t(t[std::size_t(k)])][std::size_t(c)] - o[std::size_t(c)];
  const double det = E.determinant();
  std::array<double, 6> w{};
  if (!(std::abs(det) > 0)) return w;
  const Eigen::Matrix3d G = E.inverse();  // column k: ∇φ_{k+1}
  const std::array<Eigen::Vector3d, 4> g{-(G.col(0) + G.col(1) + G.col(2)), G.col(0), G.col(1), G.col(2)};
  const double vol = std::abs(det) / 6.0;
  for (std::size_t e = 0; e < 6; ++e) w[e] = -vol * g[std::size_t(kTetEdges[e][0])].dot(g[std::size_t(kTetEdges[e][1])]);
  return w;
}

void solve_field(PartMesh& m) {
  std::unordered_map<std::uint64_t, double> weight;
  for (const auto& t : m.tets) {
    const std::array<double, 6> w = stiffness(m.points, t);
    for (std::size_t e = 0; e < 6; ++e) weight[edge_key(t[std::size_t(kTetEdges[e][0])], t[std::size_t(kTetEdges[e][1])])] += w[e];
  }
  std::vector<WeightedEdge> edges, lengths;
  edges.reserve(weight.size());
  for (const auto& [key, w] : weight) {
    const int a = int(key >> 32), b = int(key & 0xffffffffu);
    const Vec3 &x = m.points[std::size_t(a)], &y = m.points[std::size_t(b)];
    lengths.push_back({a, b, std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2])});
    edges.push_back({a, b, w});
  }
  // The edges in a fixed order (the map's is not), so that the solve's rounding is too.
  auto by_ends = [](const WeightedEdge& x, const WeightedEdge& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); };
  std::sort(edges.begin(), edges.end(), by_ends);
  std::sort(lengths.begin(), lengths.end(), by_ends);
  bool has0 = false, has_skin = false;
  for (double v : m.value) has0 = has0 || v == 0, has_skin = has_skin || v > 0;
  std::vector<double> value = m.value;
  if (!has0 || !has_skin) {
    const int seed = farthest_unvalued(value, lengths);
    if (seed >= 0) value[std::size_t(seed)] = has0 ? 1.0 : 0.0, m.seeded = true;
  }
  m.logit = harmonic_logits(value, edges);
}

// A number in [-1, 1) from lattice indices (splitmix64): the same for the same point in any run.
double jitter(long i, long j, long k, int axis) {
  std::uint64_t x = std::uint64_t(i) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(j) * 0xC2B2AE3D27D4EB4Full ^
                    std::uint64_t(k) * 0x165667B19E3779F9ull ^ std::uint64_t(axis + 1) * 0x27D4EB2F165667C5ull;
  x ^= x >> 30, x *= 0xBF58476D1CE4E5B9ull, x ^= x >> 27, x *= 0x94D049BB133111EBull, x ^= x >> 31;
  return double(x >> 11) * 0x1p-52 - 1.0;
}

// Points of a body-centred cubic lattice of spacing h (aligned to `origin`) in the part's box,
// each moved by up to a tenth of h (a lattice's coplanar and cospherical points stop TetGen's
// point insertion on an assertion), at least 0.3 h from its surface: TetGen keeps those inside.
std::vector<Vec3> lattice_inside(const PartMesh& m, const Vec3& origin, double h) {
  Vec3 lo = m.points[0], hi = m.points[0];
  for (const Vec3& p : m.points)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  std::vector<Vec3> candidates;
  std::array<long, 3> first{}, last{};
  for (std::size_t k = 0; k < 3; ++k) first[k] = long(std::floor((lo[k] - origin[k]) / h)), last[k] = long(std::ceil((hi[k] - origin[k]) / h));
  for (long i = first[0]; i <= last[0]; ++i)
    for (long j = first[1]; j <= last[1]; ++j)
      for (long k = first[2]; k <= last[2]; ++k)
        for (int half = 0; half < 2; ++half) {
          const long ii = 2 * i + half, jj = 2 * j + half, kk = 2 * k + half;  // one index per point
          const Vec3 p{origin[0] + (0.5 * double(ii) + 0.1 * jitter(ii, jj, kk, 0)) * h,
                       origin[1] + (0.5 * double(jj) + 0.1 * jitter(ii, jj, kk, 1)) * h,
                       origin[2] + (0.5 * double(kk) + 0.1 * jitter(ii, jj, kk, 2)) * h};
          if (p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1] && p[2] > lo[2] && p[2] < hi[2]) candidates.push_back(p);
        }
  if (candidates.empty()) return candidates;
  const SurfaceLocator surface(TriangleMesh{m.points, m.faces});
  std::vector<Vec3> out;
  for (const Vec3& p : candidates) {
    const MeshPoint c = surface.closest(p);
    const Tri& f = m.faces[std::size_t(c.tri)];
    Vec3 q{0, 0, 0};
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t d = 0; d < 3; ++d) q[d] += c.bary[k] * m.points[std::size_t(f[k])][d];
    if (std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) > 0.3 * h) out.push_back(p);
  }
  return out;
}

PartMesh mesh_part(const SolidParts& parts, const SolidPart& part, const Vec3& origin, double spacing, TetMeshOptions options) {
  PartMesh m;
  std::unordered_map<int, int> local;
  for (const Tri& f : part.faces) {
    Tri g{};
    for (std::size_t k = 0; k < 3; ++k) {
      auto [it, fresh] = local.emplace(f[k], int(m.global.size()));
      if (fresh) m.global.push_back(f[k]), m.points.push_back(parts.points[std::size_t(f[k])]);
      g[k] = it->second;
    }
    m.faces.push_back(g);
  }
  if (spacing > 0) options.interior = lattice_inside(m, origin, spacing);
  TetMesh tm = tetrahedralise_surface(m.points, m.faces, options);
  m.tets = inside_tets(tm.tets, m.faces);
  // Interior points of the cavities' tetrahedra go with them (the surface's points stay first).
  std::vector<int> keep(tm.points.size(), -1);
  for (std::size_t i = 0; i < m.global.size(); ++i) keep[i] = int(i);
  for (const auto& t : m.tets)
    for (int v : t)
      if (keep[std::size_t(v)] < 0) keep[std::size_t(v)] = -2;
  for (std::size_t i = m.global.size(); i < tm.points.size(); ++i)
    if (keep[i] == -2) keep[i] = int(m.points.size()), m.points.push_back(tm.points[i]);
  for (auto& t : m.tets)
    for (int& v : t) v = keep[std::size_t(v)];
  m.value.assign(m.points.size(), kNone);
  for (std::size_t i = 0; i < m.global.size(); ++i) m.value[i] = parts.value[std::size_t(m.global[i])];
  return m;
}

}  // namespace

Vec3 field_gradient(const SolidMesh& m, const std::array<int, 4>& t) {
  const Vec3& o = m.points[std::size_t(t[0])];
  Eigen::Matrix3d E;
  Eigen::Vector3d du;
  const double u0 = from_logit(m.logit[std::size_t(t[0])]);
  for (int k = 1; k < 4; ++k) {
    for (int c = 0; c < 3; ++c) E(k - 1, c) = m.points[std::size_t(t[std::size_t(k)])][std::size_t(c)] - o[std::size_t(c)];
    du[k - 1] = from_logit(m.logit[std::size_t(t[std::size_t(k)])]) - u0;
  }
  if (!(std::abs(E.determinant()) > 0)) return {0, 0, 0};
  const Eigen::Vector3d g = E.partialPivLu().solve(du);
  return g.allFinite() ? Vec3{g[0], g[1], g[2]} : Vec3{0, 0, 0};
}

SolidMesh mesh_parts(const SolidParts& parts, double spacing, const TetMeshOptions& options) {
  Vec3 origin = parts.points.empty() ? Vec3{0, 0, 0} : parts.points[0];
  for (const Vec3& p : parts.points)
    for (std::size_t k = 0; k < 3; ++k) origin[k] = std::min(origin[k], p[k]);
  std::vector<PartMesh> meshes(parts.parts.size());
  parallel_for(parts.parts.size(), 1, [&](std::size_t p) {
    StageTimer timer;
    meshes[p] = mesh_part(parts, parts.parts[p], origin, spacing, options);
    const double meshed = timer.lap();
    split_flat_edges(meshes[p]);
    const double split = timer.lap();
    solve_field(meshes[p]);
    timer.report("    part %zu: %zu faces, TetGen %.3f s (%zu points, %zu tetrahedra), split %.3f s, field %.3f s\n", p,
                 parts.parts[p].faces.size(), meshed, meshes[p].points.size(), meshes[p].tets.size(), split, timer.lap());
  });
  SolidMesh out;
  out.points = parts.points;
  out.logit.assign(out.points.size(), 0.0);
  out.part_tets.resize(meshes.size());
  for (std::size_t p = 0; p < meshes.size(); ++p) {
    PartMesh& m = meshes[p];
    std::vector<int> id(m.points.size());
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      if (i < m.global.size()) {
        id[i] = m.global[i];
      } else {
        id[i] = int(out.points.size());
        out.points.push_back(m.points[i]);
        out.logit.push_back(0.0);
      }
      // Points two parts share (chains, contacts) are 0 in both.
      out.logit[std::size_t(id[i])] = m.logit[i];
    }
    std::unordered_map<FaceKey, std::pair<int, int>, FaceKeyHash> face_of;  // the part's faces of its tetrahedra
    for (const auto& t : m.tets) {
      std::array<int, 4> g{id[std::size_t(t[0])], id[std::size_t(t[1])], id[std::size_t(t[2])], id[std::size_t(t[3])]};
      const int tet = int(out.tets.size());
      out.tets.push_back(g);
      out.part_of.push_back(int(p));
      out.part_tets[p].push_back(tet);
      for (int i = 0; i < 4; ++i) face_of.emplace(sorted_key(outward_face(g, i)), std::pair{tet, i});
    }
    const SolidPart& part = parts.parts[p];
    for (std::size_t f = 0; f < part.faces.size(); ++f) {
      if (part.kind[f] != PartFace::Skin) continue;
      auto it = face_of.find(sorted_key(part.faces[f]));
      if (it == face_of.end()) throw TetMeshFailed("a face of a part's surface is missing from its tetrahedra");
      out.skin.push_back({it->second.first, it->second.second, part.source[f]});
    }
    out.seeded.push_back(m.seeded);
  }
  return out;
}

}  // namespace coremorph::detail
