// Part meshes and fields for harmonic growth in 3D (design in solid_field.hpp).
#include "detail/solid_field.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "coremorph/errors.hpp"
#include "detail/logit_field.hpp"
#include "detail/interior_lattice.hpp"
#include "detail/parallel.hpp"
#include "detail/stage_timer.hpp"
#include "detail/sublevel_area.hpp"
#include "detail/tet_faces.hpp"
#include "detail/tet_inside.hpp"

namespace coremorph::detail {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// Parts thinner than this share of their extent (3·volume/area against their box's diagonal)
// are filled by a fan instead of TetGen.
constexpr double kSliver = 1e-3;

// Whether a part is a sliver: its mean thickness against its extent.
bool sliver(const std::vector<Vec3>& p, const std::vector<Tri>& faces, double volume) {
  double area = 0;
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& v : p)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  for (const Tri& f : faces) {
    const Vec3 &a = p[std::size_t(f[0])], &b = p[std::size_t(f[1])], &c = p[std::size_t(f[2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    area += 0.5 * std::hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
  }
  return !(3 * volume > kSliver * area * std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
}

// One part's mesh, numbered locally: its boundary points first (in the order of `global`).
struct PartMesh {
  std::vector<int> global;  // per boundary point: its index in SolidParts::points
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
  std::vector<double> value;  // boundary values; NaN inside
  std::vector<Tri> faces;     // the part's faces, local
  std::vector<double> logit;
  std::vector<std::pair<int, int>> face_tet;  // per face: (tetrahedron, the corner across from it)
  bool seeded = false;
  bool fanned = false;  // filled by a fan from its centroid
};

// Tetrahedra from each face to the points' centroid, positively oriented.
TetMesh fan(const std::vector<Vec3>& points, const std::vector<Tri>& faces) {
  TetMesh m;
  m.points = points;
  Vec3 c{0, 0, 0};
  for (const Vec3& p : points)
    for (std::size_t d = 0; d < 3; ++d) c[d] += p[d] / double(points.size());
  m.points.push_back(c);
  const int mid = int(points.size());
  for (const Tri& f : faces) {
    std::array<int, 4> t{f[0], f[1], f[2], mid};
    const Vec3 &a = m.points[std::size_t(t[0])], &b = m.points[std::size_t(t[1])], &q = m.points[std::size_t(t[2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]},
                 w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    if (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]) < 0) std::swap(t[0], t[1]);
    m.tets.push_back(t);
  }
  return m;
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

InputError cannot_mesh(const SolidPart& part, const std::string& why) {
  return InputError(std::string("harmonic growing cannot tetrahedralise a part of the ") + (part.absorbed ? "source" : "target") +
                    " outside the other (" + why + "); try Voxel Repair, or the perimeter method");
}

// An interior face whose three corners carry one boundary value (two on C_in and one on a chain,
// next to an acute fold, all of whose edges lie on the surface) is part of the level set of that
// value: a fin in the frames at the ends. Both its tetrahedra are split at its centroid.
void split_flat_faces(PartMesh& m) {
  std::unordered_map<FaceKey, char, FaceKeyHash> boundary;
  for (const Tri& f : m.faces) boundary.emplace(sorted_key(f), 1);
  std::unordered_map<FaceKey, std::vector<std::pair<int, int>>, FaceKeyHash> flat;  // face → (tet, opposite corner)
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const Tri f = outward_face(m.tets[t], i);
      const double v = m.value[std::size_t(f[0])];
      if (std::isnan(v) || !(m.value[std::size_t(f[1])] == v) || !(m.value[std::size_t(f[2])] == v)) continue;
      const FaceKey key = sorted_key(f);
      if (!boundary.count(key)) flat[key].emplace_back(int(t), i);
    }
  std::vector<FaceKey> keys;
  for (const auto& [key, sides] : flat) keys.push_back(key);
  std::sort(keys.begin(), keys.end(), [](const FaceKey& x, const FaceKey& y) { return x.v < y.v; });
  std::vector<char> taken(m.tets.size(), 0);
  for (const FaceKey& key : keys) {
    const auto& sides = flat[key];
    if (std::any_of(sides.begin(), sides.end(), [&](const auto& s) { return taken[std::size_t(s.first)] != 0; })) continue;
    const int mid = int(m.points.size());
    Vec3 p{0, 0, 0};
    for (int k : key.v)
      for (std::size_t d = 0; d < 3; ++d) p[d] += m.points[std::size_t(k)][d] / 3;
    m.points.push_back(p);
    m.value.push_back(kNone);
    for (const auto& [t, opposite] : sides) {
      taken[std::size_t(t)] = 1;
      const std::array<int, 4> c = m.tets[std::size_t(t)];
      bool first = true;
      for (std::size_t k = 0; k < 4; ++k) {  // each corner of the face in turn → the centroid
        if (int(k) == opposite) continue;
        std::array<int, 4> sub = c;
        sub[k] = mid;
        if (first) m.tets[std::size_t(t)] = sub, first = false;
        else m.tets.push_back(sub), taken.push_back(1);
      }
    }
  }
}

// A tetrahedron whose four corners carry one boundary value (four on C_in, where it folds, all of
// whose edges lie on the surface) would join the solid all at once, and its faces on C_in would
// not show at the end where they should: it is split at its centroid, whose value the field sets.
void split_flat_tets(PartMesh& m) {
  const std::size_t n = m.tets.size();
  for (std::size_t t = 0; t < n; ++t) {
    const std::array<int, 4> c = m.tets[t];
    const double v = m.value[std::size_t(c[0])];
    if (std::isnan(v) || std::any_of(c.begin() + 1, c.end(), [&](int k) { return !(m.value[std::size_t(k)] == v); })) continue;
    const int mid = int(m.points.size());
    Vec3 p{0, 0, 0};
    for (int k : c)
      for (std::size_t d = 0; d < 3; ++d) p[d] += 0.25 * m.points[std::size_t(k)][d];
    m.points.push_back(p);
    m.value.push_back(kNone);
    for (std::size_t k = 0; k < 4; ++k) {  // corner k → centroid keeps the orientation
      std::array<int, 4> sub = c;
      sub[k] = mid;
      if (k == 0) m.tets[t] = sub;
      else m.tets.push_back(sub);
    }
  }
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
  // A near-flat tetrahedron (a sliver of TetGen's) whose inverse overflows: no weight, as a flat one.
  if (!std::all_of(w.begin(), w.end(), [](double x) { return std::isfinite(x); })) return {};
  return w;
}

// The harmonic u with u = value[i] where that is not NaN, as logits (logit_field.hpp): u and
// 1 − u each by conjugate gradients with an incomplete Cholesky preconditioner. Why not the
// direct solve that 2D uses: in 3D the factor fills in (a lattice part of 15k unknowns took a
// second), while the iterations cost a few dozen sparse products; the skin's values spread over
// (0, 1), so no interior value needs the digits that only a direct solve's 1 − u keeps.
std::vector<double> solve_logits(const std::vector<double>& value, const std::vector<WeightedEdge>& edges) {
  const HarmonicSystem system(value, edges);
  const int n = system.size();
  // Strictly inside the boundary's values, so that the levels of u = 0 and 1 are the
  // boundary's alone: the frames at the ends are then exactly A and B.
  const double bound = kLogitBound - 1;
  if (n == 0) return system.logits({}, {}, bound);
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
  cg.setTolerance(1e-12);
  cg.setMaxIterations(std::max(1000, 4 * int(std::cbrt(double(n)) * 10)));
  cg.compute(system.laplacian);
  Eigen::VectorXd u, w;
  if (cg.info() == Eigen::Success) u = cg.solve(system.rhs_u);
  const bool ok = cg.info() == Eigen::Success;
  if (ok) w = cg.solve(system.rhs_w);
  if (!ok || cg.info() != Eigen::Success) {  // the direct solve
    std::vector<double> direct = harmonic_logits(value, edges);
    for (std::size_t i = 0; i < value.size(); ++i)
      if (system.unknown[i] >= 0) direct[i] = std::clamp(direct[i], -bound, bound);
    return direct;
  }
  return system.logits(u, w, bound);
}

void solve_field(PartMesh& m) {
  bool has0 = false, has_skin = false;
  for (double v : m.value) has0 = has0 || v == 0, has_skin = has_skin || v > 0;
  const bool seeds = !has0 || !has_skin;
  // Only edges with an unknown end enter the system, and only tetrahedra with an unknown corner
  // have such edges (most of a part's are on its surface); a part to be seeded needs every edge.
  auto unknown = [&](int v) { return std::isnan(m.value[std::size_t(v)]); };
  std::unordered_map<std::uint64_t, double> weight;
  for (const auto& t : m.tets) {
    if (!seeds && !std::any_of(t.begin(), t.end(), unknown)) continue;
    const std::array<double, 6> w = stiffness(m.points, t);
    for (std::size_t e = 0; e < 6; ++e) weight[edge_key(t[std::size_t(kTetEdges[e][0])], t[std::size_t(kTetEdges[e][1])])] += w[e];
  }
  std::vector<WeightedEdge> edges, lengths;
  edges.reserve(weight.size());
  for (const auto& [key, w] : weight) edges.push_back({int(key >> 32), int(key & 0xffffffffu), w});
  // The edges in a fixed order (the map's is not), so that the solve's rounding is too.
  auto by_ends = [](const WeightedEdge& x, const WeightedEdge& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); };
  std::sort(edges.begin(), edges.end(), by_ends);
  std::vector<double> value = m.value;
  if (seeds) {
    for (const WeightedEdge& e : edges) {
      const Vec3 &x = m.points[std::size_t(e.a)], &y = m.points[std::size_t(e.b)];
      lengths.push_back({e.a, e.b, std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2])});
    }
    const int seed = farthest_unvalued(value, lengths);
    if (seed >= 0) value[std::size_t(seed)] = has0 ? 1.0 : 0.0, m.seeded = true;
  }
  m.logit = solve_logits(value, edges);
}

// How far inside the surface lattice points start, in lattice spacings: nearer ones only crowd
// the faces, where the surface's own points serve.
constexpr double kMargin = 0.3;

PartMesh mesh_part(const SolidParts& parts, const SolidPart& part, const Vec3& origin, double spacing, TetMeshOptions options,
                   TetGenChild& ending) {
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
  TetMesh tm;
  if (sliver(m.points, m.faces, part.volume)) {
    // A sliver where the surfaces nearly coincide (often a few ulps thick) is too thin for
    // TetGen, which may loop for minutes on it: a fan of tetrahedra from its centroid fills it,
    // all its own faces kept.
    m.fanned = true;
    tm = fan(m.points, m.faces);
    m.tets = tm.tets;
  } else {
    if (spacing > 0) options.interior = interior_lattice(m.points, m.faces, origin, spacing, kMargin);
    try {
      tm = tetrahedralise_surface(m.points, m.faces, options, &ending);
    } catch (const TetMeshFailed& e) {
      throw cannot_mesh(part, e.what());
    }
    m.tets = inside_tets(tm, m.faces, int(m.global.size()));
  }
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
  return m;
}

// The part's values once the skins are measured: its boundary's, none inside.
void take_values(PartMesh& m, const std::vector<double>& value) {
  m.value.assign(m.points.size(), kNone);
  for (std::size_t i = 0; i < m.global.size(); ++i) m.value[i] = value[std::size_t(m.global[i])];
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

SolidMesh mesh_parts(SolidParts& parts, double spacing, const TetMeshOptions& options) {
  Vec3 origin = parts.points.empty() ? Vec3{0, 0, 0} : parts.points[0];
  for (const Vec3& p : parts.points)
    for (std::size_t k = 0; k < 3; ++k) origin[k] = std::min(origin[k], p[k]);
  const std::size_t n = parts.parts.size();
  std::vector<PartMesh> meshes(n);
  std::vector<double> meshed(n, 0.0);
  // Waited for after the splits and the fields, which the children's ending does not hold up.
  std::vector<TetGenChild> endings(n);
  // The skins are measured last, on the first thread that is done meshing: a thread that waits
  // for its TetGen child leaves the cores to TetGen.
  parallel_for(n + 1, 1, [&](std::size_t p) {
    if (p == n) return measure_skins(parts);
    StageTimer timer;
    meshes[p] = mesh_part(parts, parts.parts[p], origin, spacing, options, endings[p]);
    meshed[p] = timer.lap();
  });
  parallel_for(n, 1, [&](std::size_t p) {
    StageTimer timer;
    take_values(meshes[p], parts.value);
    split_flat_edges(meshes[p]);
    split_flat_faces(meshes[p]);
    split_flat_tets(meshes[p]);
    // Splits keep every face of the surface on a tetrahedron, so they are looked for once, here.
    meshes[p].face_tet = locate_faces(meshes[p].tets, meshes[p].faces, int(meshes[p].global.size()));
    for (const auto& at : meshes[p].face_tet)
      if (at.first < 0) throw cannot_mesh(parts.parts[p], "TetGen's tetrahedra miss faces of the surface");
    const double split = timer.lap();
    solve_field(meshes[p]);
    timer.report("    part %zu: %zu faces, TetGen %.3f s (%zu points, %zu tetrahedra), split %.3f s, field %.3f s\n", p,
                 parts.parts[p].faces.size(), meshed[p], meshes[p].points.size(), meshes[p].tets.size(), split, timer.lap());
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
    const int first = int(out.tets.size());
    for (const auto& t : m.tets) {
      out.part_of.push_back(int(p));
      out.part_tets[p].push_back(int(out.tets.size()));
      out.tets.push_back({id[std::size_t(t[0])], id[std::size_t(t[1])], id[std::size_t(t[2])], id[std::size_t(t[3])]});
    }
    const SolidPart& part = parts.parts[p];
    for (std::size_t f = 0; f < part.faces.size(); ++f)
      if (part.kind[f] == PartFace::Skin) out.skin.push_back({first + m.face_tet[f].first, m.face_tet[f].second, part.source[f]});
    out.seeded.push_back(m.seeded);
    out.fanned += m.fanned;
  }
  return out;
}

}  // namespace coremorph::detail
