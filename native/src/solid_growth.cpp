// Harmonic growth in 3D (the design is in detail/solid_growth.hpp).
#include "detail/solid_growth.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <unordered_map>

#include "coremorph/errors.hpp"
#include "detail/logit_field.hpp"
#include "detail/mesh_box.hpp"
#include "detail/parallel.hpp"
#include "detail/piece_tracks.hpp"
#include "detail/solid_mesh.hpp"
#include "detail/stage_timer.hpp"
#include "detail/sublevel_area.hpp"
#include "detail/union_find.hpp"

namespace coremorph {

// What the growth piece is evaluated from. Output vertices: the mesh's own that a fixed face or
// a face polygon uses, then one per path. A path is a chain of mesh vertices ascending in its
// part's field; its point at level s lies on the first edge of the chain whose upper end is
// above s (at the chain's ends below and above it).
class SolidTracks : public PieceMotion {
 public:
  struct Path {
    std::array<int, 4> v;
    int n, part;
    std::array<double, 3> floor{};  ///< per edge of the chain: the least fraction along it while shown
  };
  using Clock = detail::PartClock<detail::SublevelVolume>;

  std::vector<Vec3> points;
  std::vector<detail::Level> level;
  std::vector<int> emitted;
  std::vector<Path> paths;
  std::vector<Clock> clocks;
  double t0 = 0, t1 = 1;

  std::size_t vertex_count() const override { return emitted.size() + paths.size(); }

  void evaluate(double t, Interpolation, double* out) const override {
    t = std::clamp(t, t0, t1);
    std::vector<detail::Level> at(clocks.size());
    for (std::size_t p = 0; p < clocks.size(); ++p) at[p] = detail::level_of(clocks[p].level(t));
    auto put = [&](std::size_t i, const Vec3& v) { out[3 * i] = v[0], out[3 * i + 1] = v[1], out[3 * i + 2] = v[2]; };
    for (std::size_t i = 0; i < emitted.size(); ++i) put(i, points[std::size_t(emitted[i])]);
    for (std::size_t i = 0; i < paths.size(); ++i) put(emitted.size() + i, along(paths[i], at[std::size_t(paths[i].part)]));
  }

 private:
  // The point at level s on edge a → b (u(a) ≤ u(b)), at least `floor` of the way; equal
  // values: at a until s reaches them, then at b.
  Vec3 on_edge(int a, int b, const detail::Level& s, double floor) const {
    const detail::Level &la = level[std::size_t(a)], &lb = level[std::size_t(b)];
    if (s.l >= lb.l) return points[std::size_t(b)];
    detail::EdgeFraction f = s.l <= la.l || !(lb.l > la.l) ? detail::EdgeFraction{} : detail::level_fractions(la, lb, s);
    if (floor > f.from_a) f = {floor, 1 - floor};
    const Vec3 &p = points[std::size_t(a)], &q = points[std::size_t(b)];
    return {f.at(p[0], q[0]), f.at(p[1], q[1]), f.at(p[2], q[2])};
  }
  Vec3 along(const Path& path, const detail::Level& s) const {
    for (int i = 0; i + 1 < path.n; ++i)
      if (s.l < level[std::size_t(path.v[std::size_t(i + 1)])].l || i + 2 == path.n)
        return on_edge(path.v[std::size_t(i)], path.v[std::size_t(i + 1)], s, path.floor[std::size_t(i)]);
    return points[std::size_t(path.v[0])];
  }
};

namespace detail {
namespace {

struct FaceKey {
  std::array<int, 3> v;
  bool operator==(const FaceKey& o) const { return v == o.v; }
};
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    return (std::size_t(k.v[0]) * 73856093u) ^ (std::size_t(k.v[1]) * 19349663u) ^ (std::size_t(k.v[2]) * 83492791u);
  }
};

// The face of a positively oriented tetrahedron opposite corner i, ordered to face outward.
std::array<int, 3> outward_face(const std::array<int, 4>& t, int i) {
  std::array<int, 3> f{};
  for (int k = 0, j = 0; k < 4; ++k)
    if (k != i) f[std::size_t(j++)] = t[std::size_t(k)];
  // (a, b, c, i) with a < b < c in corner order has 3 − i inversions: even means (a, b, c)
  // faces corner i (inward).
  if ((3 - i) % 2 == 0) std::swap(f[1], f[2]);
  return f;
}

double volume(const SolidMesh& m, const std::array<int, 4>& t) {
  auto d = [&](int k) {
    const Vec3 &p = m.points[std::size_t(t[std::size_t(k)])], &o = m.points[std::size_t(t[0])];
    return Eigen::Vector3d(p[0] - o[0], p[1] - o[1], p[2] - o[2]);
  };
  return std::abs(d(1).dot(d(2).cross(d(3)))) / 6.0;
}

// The stiffness weights of one tetrahedron: −|T| ∇φ_i·∇φ_j for each of its six edges (the
// cotangent weights of the dihedral angles, l_kl cot θ_kl / 6).
std::array<double, 6> stiffness(const SolidMesh& m, const std::array<int, 4>& t) {
  const Vec3& o = m.points[std::size_t(t[0])];
  Eigen::Matrix3d E;
  for (int k = 1; k < 4; ++k)
    for (int c = 0; c < 3; ++c) E(k - 1, c) = m.points[std::size_t(t[std::size_t(k)])][std::size_t(c)] - o[std::size_t(c)];
  const double det = E.determinant();
  std::array<double, 6> w{};
  if (!(std::abs(det) > 0)) return w;
  const Eigen::Matrix3d G = E.inverse();  // column k: ∇φ_{k+1}
  std::array<Eigen::Vector3d, 4> g{-(G.col(0) + G.col(1) + G.col(2)), G.col(0), G.col(1), G.col(2)};
  const double vol = std::abs(det) / 6.0;
  int e = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) w[std::size_t(e++)] = -vol * g[std::size_t(i)].dot(g[std::size_t(j)]);
  return w;
}

// Knots of a part's volume table: enough for timing within a fraction of a percent.
constexpr std::size_t kVolumeKnots = 256;

constexpr std::array<std::array<int, 2>, 6> kTetEdges{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

// Sorts corners by level (ties by index); returns whether the permutation is odd.
template <std::size_t N>
bool sort_by_level(std::array<int, N>& v, const std::vector<double>& u) {
  bool odd = false;
  for (std::size_t i = 0; i + 1 < N; ++i)
    for (std::size_t j = 0; j + 1 < N - i; ++j) {
      const int a = v[j], b = v[j + 1];
      if (u[std::size_t(b)] < u[std::size_t(a)] || (u[std::size_t(b)] == u[std::size_t(a)] && b < a))
        std::swap(v[j], v[j + 1]), odd = !odd;
    }
  return odd;
}

// Face neighbours, parts and the core contact of a tetrahedral mesh.
struct Topology {
  std::vector<std::array<int, 4>> across;  // per tetrahedron and corner: the one across the opposite face, or -1
  std::vector<int> part_of;                // per tetrahedron, -1 for core
  std::vector<std::vector<int>> part_tets;
  // Per vertex: the part fields are 0 there. On the core, and where the two kinds of part meet:
  // there A's and B's surfaces meet (or the mesh's labels and the surfaces disagree), and the
  // two parts shrink to and grow from that contact as from the core.
  std::vector<char> touches_core;
  // Whether face i of tetrahedron t bounds A∪B (its part's C_out).
  bool outer_face(int t, int i) const { return across[std::size_t(t)][std::size_t(i)] < 0; }
};

Topology topology(const SolidMesh& m) {
  const std::size_t nt = m.tets.size();
  Topology top;
  std::unordered_map<FaceKey, std::pair<int, int>, FaceKeyHash> first_side;  // face → (tet, corner)
  top.across.assign(nt, {-1, -1, -1, -1});
  first_side.reserve(2 * nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 4; ++i) {
      std::array<int, 3> f = outward_face(m.tets[t], i);
      std::sort(f.begin(), f.end());
      auto [it, fresh] = first_side.emplace(FaceKey{f}, std::pair{int(t), i});
      if (!fresh) {
        top.across[t][std::size_t(i)] = it->second.first;
        top.across[std::size_t(it->second.first)][std::size_t(it->second.second)] = int(t);
      }
    }
  UnionFind uf(nt);
  std::vector<char> kinds(m.points.size(), 0);  // bit 0: in an A-only tetrahedron, bit 1: B-only
  top.touches_core.assign(m.points.size(), 0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (m.label[t] == kCore) {
      for (int v : m.tets[t]) top.touches_core[std::size_t(v)] = 1;
      continue;
    }
    for (int v : m.tets[t]) kinds[std::size_t(v)] |= char(m.label[t] == kSourceOnly ? 1 : 2);
    for (int i = 0; i < 4; ++i) {
      const int o = top.across[t][std::size_t(i)];
      if (o >= 0 && m.label[std::size_t(o)] == m.label[t]) uf.join(int(t), o);
    }
  }
  for (std::size_t v = 0; v < kinds.size(); ++v)
    if (kinds[v] == 3) top.touches_core[v] = 1;
  top.part_of.assign(nt, -1);
  std::vector<int> root_part(nt, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    if (m.label[t] == kCore) continue;
    int& p = root_part[std::size_t(uf.find(int(t)))];
    if (p < 0) p = int(top.part_tets.size()), top.part_tets.emplace_back();
    top.part_of[t] = p;
    top.part_tets[std::size_t(p)].push_back(int(t));
  }
  return top;
}

// A part edge whose two ends both touch the core (or both lie on the part's outer boundary) but
// which runs through the part has one value all along: the sublevel sets keep a sliver round it
// to the very end (or miss one from the very start), and a tetrahedron whose edges are all such
// joins the shown solid all at once. Each such edge is split at its midpoint, whose value the
// field then sets between 0 and 1; rounds repeat while some are left. Returns the number of
// tetrahedra.
std::size_t split_flat_edges(SolidMesh& m, Topology& top) {
  for (int round = 0; round < 4; ++round) {
    std::vector<char> outer(m.points.size(), 0);
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      if (top.part_of[t] >= 0)
        for (int i = 0; i < 4; ++i)
          if (top.outer_face(int(t), i))
            for (int v : outward_face(m.tets[t], i)) outer[std::size_t(v)] = 1;
    // 1: both ends on the core, 2: both on ∂(A∪B) (and not on the core), 0: neither.
    auto flat = [&](int a, int b) {
      const bool za = top.touches_core[std::size_t(a)], zb = top.touches_core[std::size_t(b)];
      return za && zb ? 1 : !za && !zb && outer[std::size_t(a)] && outer[std::size_t(b)] ? 2 : 0;
    };
    std::unordered_map<std::uint64_t, std::vector<int>> ring;  // candidate edge → its tetrahedra
    auto key = [](int a, int b) { return a < b ? (std::uint64_t(a) << 32) | std::uint32_t(b) : (std::uint64_t(b) << 32) | std::uint32_t(a); };
    struct Candidate {
      int a, b, part;
      bool inner;
      double length2;
    };
    std::vector<Candidate> todo;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      if (top.part_of[t] < 0) continue;
      for (const auto& e : kTetEdges) {
        const int a = std::min(m.tets[t][std::size_t(e[0])], m.tets[t][std::size_t(e[1])]);
        const int b = std::max(m.tets[t][std::size_t(e[0])], m.tets[t][std::size_t(e[1])]);
        if (flat(a, b) != 0) todo.push_back({a, b, top.part_of[t], flat(a, b) == 2, 0.0});
      }
    }
    if (todo.empty()) break;
    ring.reserve(todo.size());
    for (const Candidate& c : todo) ring.try_emplace(key(c.a, c.b));
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (const auto& e : kTetEdges) {
        auto it = ring.find(key(m.tets[t][std::size_t(e[0])], m.tets[t][std::size_t(e[1])]));
        if (it != ring.end()) it->second.push_back(int(t));
      }
    // The midpoint of edge ab gets a value between 0 and 1 when every tetrahedron round the edge
    // is the part's (so it touches no core), and, for an edge whose ends are on ∂(A∪B), when the
    // edge is not on ∂(A∪B) itself.
    auto splittable = [&](int a, int b, int p, bool inner) {
      for (int t : ring[key(a, b)]) {
        if (top.part_of[std::size_t(t)] != p) return false;
        if (!inner) continue;
        for (int i = 0; i < 4; ++i) {
          const int v = m.tets[std::size_t(t)][std::size_t(i)];
          if (v != a && v != b && top.outer_face(t, i)) return false;
        }
      }
      return true;
    };
    auto length2 = [&](int a, int b) {
      const Vec3 &x = m.points[std::size_t(a)], &y = m.points[std::size_t(b)];
      return (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]);
    };
    // Longest first; one split per edge ring and round.
    for (Candidate& c : todo) c.length2 = length2(c.a, c.b);
    std::sort(todo.begin(), todo.end(), [](const Candidate& x, const Candidate& y) {
      return x.length2 > y.length2 || (x.length2 == y.length2 && std::pair(x.a, x.b) < std::pair(y.a, y.b));
    });
    todo.erase(std::unique(todo.begin(), todo.end(), [](const Candidate& x, const Candidate& y) { return x.a == y.a && x.b == y.b; }),
               todo.end());
    std::vector<char> taken(m.tets.size(), 0);
    std::vector<std::array<int, 2>> splits;
    for (const Candidate& c : todo) {
      const auto& r = ring[key(c.a, c.b)];
      if (std::any_of(r.begin(), r.end(), [&](int o) { return taken[std::size_t(o)] != 0; })) continue;
      if (!splittable(c.a, c.b, c.part, c.inner)) continue;
      for (int o : r) taken[std::size_t(o)] = 1;
      splits.push_back({c.a, c.b});
    }
    if (splits.empty()) break;
    for (auto [a, b] : splits) {
      const int mid = int(m.points.size());
      const Vec3 &x = m.points[std::size_t(a)], &y = m.points[std::size_t(b)];
      m.points.push_back({0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1]), 0.5 * (x[2] + y[2])});
      for (int t : ring[key(a, b)]) {
        std::array<int, 4> first = m.tets[std::size_t(t)], second = first;  // a → mid, b → mid: both keep their orientation
        for (int k = 0; k < 4; ++k) {
          if (first[std::size_t(k)] == a) first[std::size_t(k)] = mid;
          if (second[std::size_t(k)] == b) second[std::size_t(k)] = mid;
        }
        m.tets[std::size_t(t)] = first;
        m.tets.push_back(second);
        m.label.push_back(m.label[std::size_t(t)]);
      }
    }
    top = topology(m);
  }
  return m.tets.size();
}

// The mesh's facets between a part and the core are chords of the other input's surface (∂A
// for B's parts, ∂B for A's). Where that surface bulges into the part, the core reaches past
// the facets by up to the facet distance, and the part's first (grown) or last (absorbed) frame
// would leave that sliver of core uncovered. Per core vertex and kind of part: how far, and the
// direction into the part (faces averaged).
struct CoreSag {
  std::vector<double> depth[2];  // [0]: into A's parts, [1]: into B's
  std::vector<Eigen::Vector3d> normal[2];
};

CoreSag core_sag(const SolidMesh& m, const Topology& top) {
  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d inward;
  };
  CoreSag out;
  std::vector<Face> faces[2];
  for (int k = 0; k < 2; ++k) out.depth[k].assign(m.points.size(), 0.0), out.normal[k].assign(m.points.size(), Eigen::Vector3d::Zero());
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    if (top.part_of[t] < 0) continue;
    for (int i = 0; i < 4; ++i) {
      const int o = top.across[t][std::size_t(i)];
      if (o < 0 || top.part_of[std::size_t(o)] >= 0) continue;
      const std::array<int, 3> f = outward_face(m.tets[t], i);
      const Eigen::Vector3d a(m.points[std::size_t(f[0])].data()), b(m.points[std::size_t(f[1])].data()),
          c(m.points[std::size_t(f[2])].data());
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() > 0) faces[m.label[t] == kSourceOnly ? 0 : 1].push_back({f, -n.normalized()});
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (faces[k].empty()) continue;
    std::vector<Vec3> centres;
    for (const Face& f : faces[k]) {
      Vec3 c{0, 0, 0};
      for (int v : f.v)
        for (int j = 0; j < 3; ++j) c[std::size_t(j)] += m.points[std::size_t(v)][std::size_t(j)] / 3;
      centres.push_back(c);
    }
    const std::vector<Vec3> near = m.surfaces->closest(k == 0 ? 1 : 0, centres);
    for (std::size_t j = 0; j < faces[k].size(); ++j) {
      const Face& f = faces[k][j];
      const double sag = (Eigen::Vector3d(near[j].data()) - Eigen::Vector3d(centres[j].data())).dot(f.inward);
      for (int v : f.v) {
        out.normal[k][std::size_t(v)] += f.inward;
        out.depth[k][std::size_t(v)] = std::max(out.depth[k][std::size_t(v)], sag);
      }
    }
    for (auto& n : out.normal[k])
      if (n.norm() > 0) n.normalize();
  }
  return out;
}

}  // namespace

double default_cell_size(const PreparedPair& cp) { return bounding_box({&cp.A, &cp.B}).diagonal() / 40.0; }

std::vector<MeshPiece> harmonic_growth(const PreparedPair& cp, HarmonicTiming timing, double cell_size,
                                       MeshMorphInfo& info, const std::function<void(double)>& progress) {
  StageTimer timer;
  auto done = [&](double f) {
    if (progress) progress(f);
  };
  SolidMesh m = tetrahedralise_union(cp, cell_size);
  done(0.6);
  timer.report("  Mesh_3 %.3f s: %zu vertices, %zu tetrahedra\n", timer.lap(), m.points.size(), m.tets.size());

  Topology top = topology(m);
  info.tetrahedra = int(split_flat_edges(m, top));
  const std::size_t nt = m.tets.size(), nv = m.points.size();
  const auto& part_of = top.part_of;
  const auto& part_tets = top.part_tets;
  const auto& touches_core = top.touches_core;
  const std::size_t parts = part_tets.size();
  timer.report("  split flat edges %.3f s: %zu vertices, %zu tetrahedra\n", timer.lap(), nv, nt);
  done(0.7);
  std::vector<double> tet_volume(nt);
  for (std::size_t t = 0; t < nt; ++t) tet_volume[t] = volume(m, m.tets[t]);
  {
    double core = 0, total = 0;
    std::vector<double> part_volume(parts, 0.0);
    for (std::size_t t = 0; t < nt; ++t) {
      total += tet_volume[t];
      (part_of[t] < 0 ? core : part_volume[std::size_t(part_of[t])]) += tet_volume[t];
    }
    if (!(core > 1e-9 * total)) throw InputError("source and target do not overlap: they have no common volume");
    // Slivers where the surfaces nearly coincide are parts too, but not counted as such.
    info.absorbed_parts = info.grown_parts = 0;
    for (std::size_t p = 0; p < parts; ++p)
      if (part_volume[p] > 1e-6 * total)
        (m.label[std::size_t(part_tets[p][0])] == kSourceOnly ? info.absorbed_parts : info.grown_parts) += 1;
    // Nearly the same shapes are morphed (their ends are exact, the growth between is the core);
    // the very same mesh twice is refused, as the other methods refuse it.
    if (parts == 0 && cp.A.vertices == cp.B.vertices && cp.A.faces == cp.B.faces)
      throw InputError("source and target are the same shape: nothing to morph");
    info.contained = info.absorbed_parts == 0 || info.grown_parts == 0;
    info.chain_vertices = 0;
  }

  // Each part's field, solved side by side. Vertices are numbered locally per part.
  std::vector<double> logit_of(nv, 0.0);
  std::vector<std::vector<int>> part_vertices(parts);
  std::vector<std::vector<double>> part_logits(parts);
  std::vector<char> seeded(parts, 0);
  const double floor = 1e-6 * cell_size;
  parallel_for(parts, 1, [&](std::size_t p) {
    std::unordered_map<int, int> local;
    auto& vs = part_vertices[p];
    for (int t : part_tets[p])
      for (int v : m.tets[std::size_t(t)])
        if (local.emplace(v, int(vs.size())).second) vs.push_back(v);
    std::vector<double> value(vs.size(), std::numeric_limits<double>::quiet_NaN());
    for (int t : part_tets[p])
      for (int i = 0; i < 4; ++i) {
        if (!top.outer_face(t, i)) continue;
        for (int v : outward_face(m.tets[std::size_t(t)], i)) value[std::size_t(local[v])] = 1.0;
      }
    bool has0 = false, has1 = false;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      if (touches_core[std::size_t(vs[i])]) value[i] = 0.0;
      has0 = has0 || value[i] == 0.0, has1 = has1 || value[i] == 1.0;
    }
    std::unordered_map<std::uint64_t, double> weight;
    for (int t : part_tets[p]) {
      const auto& tet = m.tets[std::size_t(t)];
      const std::array<double, 6> w = stiffness(m, tet);
      for (std::size_t e = 0; e < 6; ++e) {
        int a = local[tet[std::size_t(kTetEdges[e][0])]], b = local[tet[std::size_t(kTetEdges[e][1])]];
        if (a > b) std::swap(a, b);
        weight[(std::uint64_t(a) << 32) | std::uint32_t(b)] += w[e];
      }
    }
    std::vector<WeightedEdge> edges, lengths;
    edges.reserve(weight.size());
    for (auto [key, w] : weight) {
      const int a = int(key >> 32), b = int(key & 0xffffffffu);
      edges.push_back({a, b, std::max(w, floor)});  // a negative weight breaks the maximum principle
      if (!has0 || !has1) {
        const Vec3 &x = m.points[std::size_t(vs[std::size_t(a)])], &y = m.points[std::size_t(vs[std::size_t(b)])];
        lengths.push_back({a, b, std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]))});
      }
    }
    if (!has0 || !has1) {
      // An island (no core to grow from) starts at its innermost vertex; a cavity (bounded only
      // by core) ends there. A part with no vertex of its own (a sliver whose every corner is on
      // the core, or a sheet whose every corner is on ∂(A∪B)) keeps its one value: its corners
      // are other parts' too, and their values must agree.
      const int seed = farthest_unvalued(value, lengths);
      if (seed >= 0) value[std::size_t(seed)] = has0 ? 1.0 : 0.0, seeded[p] = 1;
    }
    part_logits[p] = harmonic_logits(value, edges);
  });
  for (std::size_t p = 0; p < parts; ++p)
    for (std::size_t i = 0; i < part_vertices[p].size(); ++i) logit_of[std::size_t(part_vertices[p][i])] = part_logits[p][i];
  timer.report("  fields %.3f s: %zu parts\n", timer.lap(), parts);
  done(0.75);

  const CoreSag sag = core_sag(m, top);
  timer.report("  core sag %.3f s\n", timer.lap());

  auto tracks = std::make_shared<SolidTracks>();
  tracks->points = m.points;
  tracks->t0 = kEndSpan, tracks->t1 = 1 - kEndSpan;
  for (double l : logit_of) tracks->level.push_back(level_of(l));
  for (std::size_t p = 0; p < parts; ++p) {
    std::vector<std::array<double, 4>> corners;
    std::vector<double> volumes;
    for (int t : part_tets[p]) {
      std::array<double, 4> c{};
      for (int k = 0; k < 4; ++k) c[std::size_t(k)] = logit_of[std::size_t(m.tets[std::size_t(t)][std::size_t(k)])];
      std::sort(c.begin(), c.end());
      corners.push_back(c);
      volumes.push_back(tet_volume[std::size_t(t)]);
    }
    const bool absorbed = m.label[std::size_t(part_tets[p][0])] == kSourceOnly;
    tracks->clocks.push_back({absorbed, timing, SublevelVolume(corners, volumes, kVolumeKnots)});
  }
  timer.report("  volume tables %.3f s\n", timer.lap());
  done(0.9);

  // Faces: mesh vertices are output on first use; paths are numbered after them at the end.
  std::vector<int> out_index(nv, -1);
  std::vector<std::array<int, 3>> faces;  // path k as −(k + 1) until renumbered
  auto vertex = [&](int v) {
    if (out_index[std::size_t(v)] < 0) out_index[std::size_t(v)] = int(tracks->emitted.size()), tracks->emitted.push_back(v);
    return out_index[std::size_t(v)];
  };
  std::unordered_map<std::uint64_t, int> edge_path;  // (a, b) ascending → its path, per part
  // An edge from the core into a part is shown at least far enough along to cover the core's
  // sag, but no more than twice the sag along it where it runs nearly along the core (or below
  // its mean plane: with no floor there, the level surface of a tetrahedron at the very end
  // would lie flat in a face, across its neighbour's). A function of the edge alone, so that
  // every path on it agrees.
  auto floor_of = [&](int a, int b, int part) {
    const int kind = m.label[std::size_t(part_tets[std::size_t(part)][0])] == kSourceOnly ? 0 : 1;
    const double depth = sag.depth[kind][std::size_t(a)];
    if (!(depth > 0) || touches_core[std::size_t(b)]) return 0.0;
    const Eigen::Vector3d e = Eigen::Vector3d(m.points[std::size_t(b)].data()) - Eigen::Vector3d(m.points[std::size_t(a)].data());
    const double rise = e.dot(sag.normal[kind][std::size_t(a)]);
    return std::min(1.0, depth / std::max(rise, 0.5 * e.norm()));
  };
  auto path = [&](std::initializer_list<int> chain, int part) {
    const std::vector<int> c(chain);
    if (c.size() == 2) {
      const std::uint64_t key = (std::uint64_t(std::uint32_t(c[0])) << 32) | std::uint32_t(c[1]);
      auto it = edge_path.find(key);
      if (it != edge_path.end() && tracks->paths[std::size_t(it->second)].part == part) return -(it->second + 1);
      edge_path[key] = int(tracks->paths.size());
    }
    SolidTracks::Path q{{c[0], c[1], c.size() > 2 ? c[2] : c[1], c.size() > 3 ? c[3] : c[2 % c.size()]}, int(c.size()), part};
    for (std::size_t i = 0; i + 1 < c.size(); ++i) q.floor[i] = floor_of(c[i], c[i + 1], part);
    tracks->paths.push_back(q);
    return -int(tracks->paths.size());
  };
  auto add = [&](int a, int b, int c, bool flip) { faces.push_back(flip ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c}); };
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tet = m.tets[t];
    const int p = part_of[t];
    if (p < 0) {  // core: its faces on the outside of A∪B
      for (int i = 0; i < 4; ++i)
        if (top.outer_face(int(t), i)) {
          const auto f = outward_face(tet, i);
          add(vertex(f[0]), vertex(f[1]), vertex(f[2]), false);
        }
      continue;
    }
    // The level surface: corners A (edges 02, 23), B (03), C (01, 13), D (01, 12, 23) of the
    // corners sorted by level; it faces up the field.
    std::array<int, 4> w = tet;
    const bool odd = sort_by_level(w, logit_of);
    const int A = path({w[0], w[2], w[3]}, p), B = path({w[0], w[3]}, p), C = path({w[0], w[1], w[3]}, p),
              D = path({w[0], w[1], w[2], w[3]}, p);
    add(A, B, C, odd);
    add(A, C, D, odd);
    // Faces on ∂(A∪B): the face's sublevel polygon w0, P1, P2, P3.
    for (int i = 0; i < 4; ++i) {
      if (!top.outer_face(int(t), i)) continue;
      std::array<int, 3> f = outward_face(tet, i);
      const bool odd_face = sort_by_level(f, logit_of);
      const int v0 = vertex(f[0]), P1 = path({f[0], f[1]}, p), P2 = path({f[0], f[1], f[2]}, p), P3 = path({f[0], f[2]}, p);
      // Where a floor shows P2's last edge whole, P2 sits on f2 and the diagonal v0–P2 runs
      // along the edge that holds P3, which would be left a vertex on another face's side
      // (a T-junction): the other diagonal then.
      auto floor_on = [&](int id, int edge) { return tracks->paths[std::size_t(-id - 1)].floor[std::size_t(edge)]; };
      if (floor_on(P2, 1) >= 1 && floor_on(P3, 0) < 1) {
        add(v0, P1, P3, odd_face);
        add(P1, P2, P3, odd_face);
      } else {
        add(v0, P1, P2, odd_face);
        add(v0, P2, P3, odd_face);
      }
    }
  }
  const int base = int(tracks->emitted.size());
  std::vector<Tri> out_faces;
  out_faces.reserve(faces.size());
  for (const auto& f : faces) {
    Tri g{};
    for (int k = 0; k < 3; ++k) g[std::size_t(k)] = f[std::size_t(k)] >= 0 ? f[std::size_t(k)] : base - f[std::size_t(k)] - 1;
    out_faces.push_back(g);
  }
  timer.report("  growth surface %.3f s: %zu vertices, %zu faces\n", timer.lap(), tracks->vertex_count(), out_faces.size());

  auto fixed = [](const TriangleMesh& mesh, double t0, double t1) {
    auto still = std::make_shared<PieceTracks>();
    still->pos = mesh.vertices;
    still->mode.assign(mesh.vertices.size(), PieceTracks::kFixed);
    still->parent.assign(mesh.vertices.size(), -1);
    still->grows.assign(mesh.vertices.size(), 0);
    still->t0 = t0, still->t1 = t1;
    still->finalize();
    return still;
  };
  std::vector<MeshPiece> pieces;
  pieces.emplace_back(cp.A.faces, 0.0, kEndSpan, fixed(cp.A, 0.0, kEndSpan), cp.origin_a);
  pieces.emplace_back(cp.B.faces, 1.0 - kEndSpan, 1.0, fixed(cp.B, 1.0 - kEndSpan, 1.0), cp.origin_b);
  pieces.emplace_back(std::move(out_faces), kEndSpan, 1.0 - kEndSpan, tracks);
  int seeds = 0;
  for (char s : seeded) seeds += s;
  info.seeded_parts = seeds;
  return pieces;
}

}  // namespace detail
}  // namespace coremorph
