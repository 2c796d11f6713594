// The growth surface of harmonic growth in 3D (design in solid_tracks.hpp).
#include "detail/solid_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <unordered_map>

#include "detail/parallel.hpp"
#include "detail/tet_faces.hpp"

namespace coremorph::detail {
namespace {

// x in [0, 1] where the monotone cubic h with h(0) = 0, h(1) = 1, h'(0) = m0, h'(1) = m1 takes
// the value r: Newton steps held in a shrinking bracket, a fixed number, so that the result is
// the same wherever it is computed.
double inverse_hermite(double m0, double m1, double r) {
  const double c2 = 3 - 2 * m0 - m1, c3 = m0 + m1 - 2;
  double lo = 0, hi = 1, x = r;
  for (int i = 0; i < 12; ++i) {
    const double h = ((c3 * x + c2) * x + m0) * x - r, dh = (3 * c3 * x + 2 * c2) * x + m0;
    (h < 0 ? lo : hi) = x;
    const double next = dh > 0 ? x - h / dh : 0.5 * (lo + hi);
    x = next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  return std::clamp(x, 0.0, 1.0);
}

// What the growth surface is evaluated from. Output vertices: the mesh points that a face
// polygon uses as its fixed corner, then one per path. A path is a chain of mesh points
// ascending in its part's field; its point at level s lies on the first edge of the chain whose
// upper end is above s (at the chain's ends below and above it).
class SolidTracks : public PieceMotion {
 public:
  struct Path {
    std::array<int, 4> v;
    int n, part;
  };

  std::vector<Vec3> points;
  std::vector<Level> level;
  std::vector<int> emitted;
  std::vector<Path> paths;
  std::vector<SolidClock> clocks;
  std::vector<Vec3> gradient;  // per point: its part's recovered ∇u (zero on points of several parts); none: linear crossings

  std::size_t vertex_count() const override { return emitted.size() + paths.size(); }

  void evaluate(double t, Interpolation, double* out) const override {
    t = std::clamp(t, 0.0, 1.0);
    std::vector<Level> at(clocks.size());
    for (std::size_t p = 0; p < clocks.size(); ++p) at[p] = level_of(clocks[p].level(t));
    auto put = [&](std::size_t i, const Vec3& v) { out[3 * i] = v[0], out[3 * i + 1] = v[1], out[3 * i + 2] = v[2]; };
    for (std::size_t i = 0; i < emitted.size(); ++i) put(i, points[std::size_t(emitted[i])]);
    for (std::size_t i = 0; i < paths.size(); ++i) put(emitted.size() + i, along(paths[i], at[std::size_t(paths[i].part)]));
  }

  Vec3 along(const Path& path, const Level& s) const {
    for (int i = 0; i + 1 < path.n; ++i)
      if (s.l < level[std::size_t(path.v[std::size_t(i + 1)])].l || i + 2 == path.n)
        return on_edge(path.v[std::size_t(i)], path.v[std::size_t(i + 1)], s);
    return points[std::size_t(path.v[0])];
  }

 private:
  // Rises in u below this keep the linear crossing: the gradients have no digits left there.
  static constexpr double kLeastRise = 1e-9;

  EdgeFraction smooth_crossing(int a, int b, EdgeFraction f) const;

  // The point at level s on edge a → b (u(a) ≤ u(b)); equal values: at a until s reaches
  // them, then at b.
  Vec3 on_edge(int a, int b, const Level& s) const {
    const Level &la = level[std::size_t(a)], &lb = level[std::size_t(b)];
    if (s.l >= lb.l) return points[std::size_t(b)];
    const Vec3 &p = points[std::size_t(a)], &q = points[std::size_t(b)];
    const EdgeFraction f = s.l <= la.l || !(lb.l > la.l) ? EdgeFraction{} : smooth_crossing(a, b, level_fractions(la, lb, s));
    return {f.at(p[0], q[0]), f.at(p[1], q[1]), f.at(p[2], q[2])};
  }
};

// Where a level crosses edge a → b, from the linear fraction f of the level between the ends'
// values: on the cubic (Hermite) in u along the edge with the ends' recovered gradients as its
// slopes, held monotone (Fritsch–Carlson), instead of on the line. The linear field's level
// surface bends at every tetrahedron face; the cubic follows the smooth field that the
// gradients describe, so caps are smooth at the mesh's own resolution. Monotone in f, and
// computed alike for every face and tetrahedron round the edge: the surface stays watertight
// and nested, and its ends are the edge's ends.
EdgeFraction SolidTracks::smooth_crossing(int a, int b, EdgeFraction f) const {
  const double rise = level[std::size_t(b)].u - level[std::size_t(a)].u;  // level_of's u: from_logit of the logit
  if (gradient.empty() || !(f.from_a > 0 && f.from_b > 0) || !(rise > kLeastRise)) return f;
  const Vec3 &p = points[std::size_t(a)], &q = points[std::size_t(b)];
  const Vec3 e{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  // From u = 0 (C_in, chains, contacts: where every front starts at once) the crossing leaves no
  // faster than on the line; elsewhere the slopes are the gradients'.
  auto slope = [&](int v) {
    const Vec3& g = gradient[std::size_t(v)];
    return std::max(level[std::size_t(v)].l <= -kLogitBound ? 1.0 : 0.0, (g[0] * e[0] + g[1] * e[1] + g[2] * e[2]) / rise);
  };
  double ma = slope(a), mb = slope(b);
  if (!std::isfinite(ma + mb)) return f;
  if (const double r = std::hypot(ma, mb); r > 3) ma *= 3 / r, mb *= 3 / r;
  // Solved from the nearer end, so that the fraction keeps its digits there.
  const bool near_a = f.from_a <= 0.5;
  const double x = inverse_hermite(near_a ? ma : mb, near_a ? mb : ma, near_a ? f.from_a : f.from_b);
  return near_a ? EdgeFraction{x, 1 - x} : EdgeFraction{1 - x, x};
}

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

// Builds the faces; paths are numbered −(k + 1) until the end, then after the fixed vertices.
class SurfaceBuilder {
  static constexpr std::size_t kPathsPerTask = 16384;  // rest positions computed per task

 public:
  SurfaceBuilder(const SolidMesh& mesh, std::size_t surface_points, SolidTracks& tracks, GrowthSurface& out)
      : mesh_(mesh), tracks_(tracks), out_(out), index_(mesh.points.size(), -1), surface_points_(surface_points) {
    // One edge path per tetrahedron (its lowest to highest corner) and two per skin face, at most.
    edge_path_.reserve(mesh.tets.size() + 2 * mesh.skin.size());
    tracks.paths.reserve(4 * mesh.tets.size() + 3 * mesh.skin.size());
    out.faces.reserve(2 * (mesh.tets.size() + mesh.skin.size()));
  }

  int vertex(int v) {
    if (index_[std::size_t(v)] < 0) index_[std::size_t(v)] = int(tracks_.emitted.size()), tracks_.emitted.push_back(v);
    return index_[std::size_t(v)];
  }

  int path(std::initializer_list<int> chain, int part) {
    const int* c = chain.begin();
    const std::size_t n = chain.size();
    if (n == 2) {  // edge paths are shared by every face and tetrahedron round the edge
      const std::uint64_t key = (std::uint64_t(std::uint32_t(c[0])) << 32) | std::uint32_t(c[1]);
      auto [it, fresh] = edge_path_.emplace(key, int(tracks_.paths.size()));
      if (!fresh && tracks_.paths[std::size_t(it->second)].part == part) return -(it->second + 1);
      it->second = int(tracks_.paths.size());
    }
    tracks_.paths.push_back({{c[0], c[1], n > 2 ? c[2] : c[1], n > 3 ? c[3] : c[2 % n]}, int(n), part});
    return -int(tracks_.paths.size());
  }

  void add(int a, int b, int c, bool flip, signed char input, int source) {
    out_.faces.push_back(flip ? Tri{a, c, b} : Tri{a, b, c});
    out_.source_input.push_back(input);
    out_.source_face.push_back(source);
  }

  // The level surface of a part tetrahedron: corners A (edges 02, 23), B (03), C (01, 13),
  // D (01, 12, 23) of the corners sorted by level; it faces up the field. The quad is split
  // along AC, or along BD where `bd` (see quad_diagonals).
  void level_quad(int t, bool bd) {
    std::array<int, 4> w = mesh_.tets[std::size_t(t)];
    const int p = mesh_.part_of[std::size_t(t)];
    const bool odd = sort_by_level(w, mesh_.logit);
    const int A = path({w[0], w[2], w[3]}, p), B = path({w[0], w[3]}, p), C = path({w[0], w[1], w[3]}, p),
              D = path({w[0], w[1], w[2], w[3]}, p);
    if (bd) {
      add(A, B, D, odd, 1, -1);
      add(B, C, D, odd, 1, -1);
    } else {
      add(A, B, C, odd, 1, -1);
      add(A, C, D, odd, 1, -1);
    }
  }

  // A skin face's sublevel polygon w0, P1, P2, P3.
  void skin_polygon(const SolidMesh::SkinFace& s, signed char input) {
    Tri f = outward_face(mesh_.tets[std::size_t(s.tet)], s.corner);
    const int p = mesh_.part_of[std::size_t(s.tet)];
    const bool odd = sort_by_level(f, mesh_.logit);
    const int v0 = vertex(f[0]), P1 = path({f[0], f[1]}, p), P2 = path({f[0], f[1], f[2]}, p), P3 = path({f[0], f[2]}, p);
    add(v0, P1, P2, odd, input, s.source);
    add(v0, P2, P3, odd, input, s.source);
  }

  void finish() {
    const int base = int(tracks_.emitted.size());
    for (Tri& f : out_.faces)
      for (int& v : f)
        if (v < 0) v = base - v - 1;
    const std::size_t fixed = tracks_.emitted.size();
    out_.rest.resize(fixed + tracks_.paths.size());
    for (std::size_t i = 0; i < fixed; ++i) out_.rest[i] = mesh_.points[std::size_t(tracks_.emitted[i])];
    parallel_for(tracks_.paths.size(), kPathsPerTask, [&](std::size_t i) {
      // A path's rest: its last point if that lies on the surface (where a skin face's corner
      // is once the face is whole, and where a cap meeting it ends: the two take the same
      // looks there), else half-way up the chain (caps take the nearest surface's looks).
      const auto& q = tracks_.paths[i];
      const int last = q.v[std::size_t(q.n - 1)];
      const Level lo = tracks_.level[std::size_t(q.v[0])], hi = tracks_.level[std::size_t(last)];
      out_.rest[fixed + i] = std::size_t(last) < surface_points_ ? mesh_.points[std::size_t(last)]
                                                                 : tracks_.along(q, level_of(level_between(lo.l, hi.l)));
    });
  }

 private:
  const SolidMesh& mesh_;
  SolidTracks& tracks_;
  GrowthSurface& out_;
  std::vector<int> index_;
  std::unordered_map<std::uint64_t, int> edge_path_;  // (a, b) ascending → its latest path
  std::size_t surface_points_;                        // mesh points before this lie on the parts' surfaces
};

// Per point: the volume-weighted mean of ∇u over its tetrahedra; zero where tetrahedra of more
// than one part meet (their fields differ; such points carry u = 0, a flat start).
std::vector<Vec3> recovered_gradients(const SolidMesh& mesh) {
  std::vector<Vec3> sum(mesh.points.size(), Vec3{0, 0, 0});
  std::vector<double> weight(mesh.points.size(), 0.0);
  std::vector<int> part(mesh.points.size(), -1);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& tet = mesh.tets[t];
    const Vec3 g = field_gradient(mesh, tet);
    const double w = std::abs(tet_volume(mesh.points, tet));
    for (int v : tet) {
      int& owner = part[std::size_t(v)];
      owner = owner == -1 || owner == mesh.part_of[t] ? mesh.part_of[t] : -2;
      for (std::size_t k = 0; k < 3; ++k) sum[std::size_t(v)][k] += w * g[k];
      weight[std::size_t(v)] += w;
    }
  }
  for (std::size_t v = 0; v < sum.size(); ++v)
    for (std::size_t k = 0; k < 3; ++k) sum[v][k] = part[v] >= 0 && weight[v] > 0 ? sum[v][k] / weight[v] : 0.0;
  return sum;
}

// Per tetrahedron: whether its level quad is split along BD rather than AC (level_quad's
// corners), the shorter diagonal half-way through the quad's life (while the level lies between
// the middle two corners). Either split meets the neighbours' quads on the same edges, and both
// stay inside the tetrahedron; the longer diagonal folds a bent quad across its long way.
std::vector<char> quad_diagonals(const SolidMesh& mesh, const SolidTracks& tracks) {
  constexpr std::size_t kTetsPerTask = 16384;
  std::vector<char> bd(mesh.tets.size(), 0);
  parallel_for(mesh.tets.size(), kTetsPerTask, [&](std::size_t t) {
    std::array<int, 4> w = mesh.tets[t];
    sort_by_level(w, mesh.logit);
    const Level &l1 = tracks.level[std::size_t(w[1])], &l2 = tracks.level[std::size_t(w[2])];
    if (!(l2.l > l1.l)) return;
    const Level mid = level_of(level_between(l1.l, l2.l));
    // On the straight edges: the cubic moves the corners by less than the choice needs.
    auto at = [&](int i, int j) {
      const Vec3 &p = mesh.points[std::size_t(w[std::size_t(i)])], &q = mesh.points[std::size_t(w[std::size_t(j)])];
      const double f = level_fraction(tracks.level[std::size_t(w[std::size_t(i)])], tracks.level[std::size_t(w[std::size_t(j)])], mid);
      return Vec3{p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1]), p[2] + f * (q[2] - p[2])};
    };
    const Vec3 a = at(0, 2), b = at(0, 3), c = at(1, 3), d = at(1, 2);
    auto dist2 = [](const Vec3& x, const Vec3& y) {
      return (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]);
    };
    bd[t] = dist2(b, d) < dist2(a, c);
  });
  return bd;
}

}  // namespace

GrowthSurface growth_surface(const SolidMesh& mesh, const SolidParts& parts, std::vector<SolidClock> clocks) {
  auto tracks = std::make_shared<SolidTracks>();
  tracks->points = mesh.points;
  for (double l : mesh.logit) tracks->level.push_back(level_of(l));
  tracks->clocks = std::move(clocks);
  // Even Area follows the linear field's exact volume table, which the cubic would leave.
  const bool by_volume = std::any_of(tracks->clocks.begin(), tracks->clocks.end(), [](const SolidClock& c) { return c.timing == HarmonicTiming::Area; });
  if (!by_volume) tracks->gradient = recovered_gradients(mesh);
  GrowthSurface out;
  SurfaceBuilder build(mesh, parts.points.size(), *tracks, out);
  for (std::size_t i = 0; i < parts.fixed_faces.size(); ++i) {
    const Tri& f = parts.fixed_faces[i];
    build.add(build.vertex(f[0]), build.vertex(f[1]), build.vertex(f[2]), false, 0, parts.fixed_source[i]);
  }
  const std::vector<char> bd = quad_diagonals(mesh, *tracks);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) build.level_quad(int(t), bd[t]);
  for (const auto& s : mesh.skin) build.skin_polygon(s, parts.parts[std::size_t(mesh.part_of[std::size_t(s.tet)])].absorbed ? 0 : 1);
  build.finish();
  out.motion = std::move(tracks);
  return out;
}

}  // namespace coremorph::detail
