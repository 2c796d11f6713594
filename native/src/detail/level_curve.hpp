#pragma once
// Level curves of the harmonic field u on a part's triangle mesh (harmonic growing), each
// parametrised by the stream function ψ.
//
// The cotangent Laplacian conserves flux on the dual mesh: at every interior vertex the edge
// fluxes w_ij (u_i - u_j) sum to zero. On a disk that makes them the jumps of a function ψ on
// the triangles (ψ of the triangle right of a→b minus ψ of the one left is the flux a → b),
// u's discrete harmonic conjugate, exactly, however small the flux (deep in a long protrusion
// it is 1e-9 of the total).
//
// The level set u = ℓ of one segment of the part (between two consecutive corners: x, the
// pinches, y) runs from the boundary edge next to the first corner to the one next to the
// second. A vertex counts as above ℓ when u ≥ ℓ, so in each triangle the curve enters through
// one edge and leaves through the one other edge whose ends lie on different sides; there are
// no closed components (u has no interior extrema), so the walk ends on the boundary. Every
// edge it crosses carries flux from its upper end to its lower one, so ψ along it is
// monotone: a value of ψ names one point of every level curve, the same streamline on all of
// them, and points in the order of ψ are in order along every front.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "detail/harmonic_field.hpp"

namespace coremorph::detail {

/// Raises each value to at least a hair above the one before, so that the sequence is strictly
/// increasing (rounding, or a vanishing flux, could tie two values of ψ or reverse them).
inline void make_increasing(std::vector<double>& values) {
  const double range = std::abs(values.back() - values.front()) + 1e-300;
  for (std::size_t k = 1; k < values.size(); ++k) values[k] = std::max(values[k], values[k - 1] + 1e-13 * range);
}

// Triangle adjacency: nbr[3t+k] is the triangle across edge k = (v[k], v[k+1]), or -1, and
// nbr_edge[3t+k] that edge's index in it; and the boundary edges, to find the triangle on each.
struct MeshAdjacency {
  std::vector<int> nbr, nbr_edge;

  explicit MeshAdjacency(const PartMesh& m) {
    const std::size_t F = m.triangles.size();
    std::vector<std::pair<std::uint64_t, int>> edges;
    edges.reserve(3 * F);
    for (std::size_t t = 0; t < F; ++t)
      for (int k = 0; k < 3; ++k) edges.push_back({key(m.triangles[t][k], m.triangles[t][(k + 1) % 3]), int(3 * t + std::size_t(k))});
    std::sort(edges.begin(), edges.end());
    nbr.assign(3 * F, -1), nbr_edge.assign(3 * F, -1);
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (i + 1 < edges.size() && edges[i].first == edges[i + 1].first) {
        const int h0 = edges[i].second, h1 = edges[i + 1].second;
        nbr[std::size_t(h0)] = h1 / 3, nbr_edge[std::size_t(h0)] = h1 % 3;
        nbr[std::size_t(h1)] = h0 / 3, nbr_edge[std::size_t(h1)] = h0 % 3;
        ++i;
      } else {
        boundary_.push_back(edges[i]);
      }
    }
  }

  /// The triangle on boundary edge (a, b), or -1; `edge` gets its index there.
  int boundary_triangle(int a, int b, int* edge = nullptr) const {
    auto it = std::lower_bound(boundary_.begin(), boundary_.end(), std::pair{key(a, b), -1});
    if (it == boundary_.end() || it->first != key(a, b)) return -1;
    if (edge) *edge = it->second % 3;
    return it->second / 3;
  }

 private:
  static std::uint64_t key(int a, int b) {
    return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
  }
  std::vector<std::pair<std::uint64_t, int>> boundary_;  // (edge key, 3·triangle + edge index), sorted
};

/// The stream function: ψ per triangle (its value at the triangle's circumcentre, the dual
/// vertex), and on each triangle the linear function of gradient ±J∇u through the values at
/// its edge midpoints (ψ plus the flux through the half dual edge inside it): the
/// Crouzeix–Raviart conjugate, which places a point within its triangle rather than at the
/// triangle's value, so that a level set of ψ runs straight across a triangle instead of
/// jumping by half of one at each edge.
struct StreamFunction {
  const HarmonicField* f = nullptr;
  std::vector<double> psi;   ///< per triangle
  std::vector<double> half;  ///< per triangle edge: half its cotangent weight, the cotangent opposite
  double sign = 1;           ///< -1 once ψ is flipped to increase from x to y

  /// ψ at point q of edge k of triangle t, as seen from t.
  double on_edge(std::size_t t, int k, Vec2 q) const {
    const PartMesh& m = f->mesh;
    const auto& tri = m.triangles[t];
    const int a = tri[k], b = tri[(k + 1) % 3];
    const Vec2 pa = m.vertices[std::size_t(a)], pb = m.vertices[std::size_t(b)];
    const double mid = psi[t] + sign * half[3 * t + std::size_t(k)] * (f->u[std::size_t(a)] - f->u[std::size_t(b)]);
    const Vec2 g = f->grad[t];
    return mid + sign * dot(Vec2{-g.y, g.x}, q - lerp(pa, pb, 0.5));
  }
  /// ψ at q on edge k of t: the mean of both sides for an interior edge.
  double at(const MeshAdjacency& adjacency, std::size_t t, int k, Vec2 q) const {
    const int n = adjacency.nbr[3 * t + std::size_t(k)];
    if (n < 0) return on_edge(t, k, q);
    return 0.5 * (on_edge(t, k, q) + on_edge(std::size_t(n), adjacency.nbr_edge[3 * t + std::size_t(k)], q));
  }
};

/// ψ, 0 at triangle `first`. A part pinched at a vertex is several disks that share no edge:
/// each link (a, b) gives triangle b of the next disk the value of triangle a of the one before
/// (the triangles on either side of the pinch along O), so that ψ runs on across the pinch.
inline StreamFunction stream_function(const HarmonicField& f, const MeshAdjacency& adjacency, int first,
                                      const std::vector<std::pair<int, int>>& links) {
  const PartMesh& m = f.mesh;
  const std::size_t F = m.triangles.size();
  StreamFunction out;
  out.f = &f;
  out.half.resize(3 * F);
  for (std::size_t t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto& tri = m.triangles[t];
      const Vec2 o = m.vertices[std::size_t(tri[(k + 2) % 3])];
      const Vec2 a = m.vertices[std::size_t(tri[k])] - o, b = m.vertices[std::size_t(tri[(k + 1) % 3])] - o;
      const double area2 = std::abs(cross(a, b));
      out.half[3 * t + std::size_t(k)] = area2 > 0 ? 0.5 * dot(a, b) / area2 : 0.0;
    }
  std::vector<double>& psi = out.psi;
  psi.assign(F, 0.0);
  std::vector<char> seen(F, 0);
  std::vector<std::size_t> queue, roots{std::size_t(first)};
  for (auto [a, b] : links) roots.push_back(std::size_t(b));
  for (std::size_t r = 0; r < roots.size() + F; ++r) {
    const std::size_t root = r < roots.size() ? roots[r] : r - roots.size();
    if (seen[root]) continue;
    if (r > 0 && r < roots.size()) psi[root] = psi[std::size_t(links[r - 1].first)];
    seen[root] = 1, queue.assign(1, root);
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const std::size_t t = queue[i];
      const auto& tri = m.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int n = adjacency.nbr[3 * t + std::size_t(k)];
        if (n < 0 || seen[std::size_t(n)]) continue;
        const int a = tri[k], b = tri[(k + 1) % 3], kn = adjacency.nbr_edge[3 * t + std::size_t(k)];
        const double w = out.half[3 * t + std::size_t(k)] + out.half[3 * std::size_t(n) + std::size_t(kn)];
        // t lies left of a → b (counter-clockwise), n right of it.
        psi[std::size_t(n)] = psi[t] + w * (f.u[std::size_t(a)] - f.u[std::size_t(b)]);
        seen[std::size_t(n)] = 1, queue.push_back(std::size_t(n));
      }
    }
  }
  return out;
}

struct LevelCurve {
  std::vector<Vec2> pts;   ///< from the segment's first corner to its second
  std::vector<double> w;   ///< ψ at each point, strictly increasing (empty curve: no such level here)

  /// The point where w = s (clamped to the curve).
  Vec2 at(double s) const {
    std::size_t hint = 0;
    return at(s, hint);
  }
  /// The same, searched forward from segment `hint` (updated): a sweep of rising s is linear.
  Vec2 at(double s, std::size_t& hint) const {
    if (pts.size() == 1) return pts[0];
    std::size_t i = std::min(hint, pts.size() - 2);
    if (i > 0 && w[i] > s) i = 0;
    if (i == 0) {
      auto it = std::upper_bound(w.begin(), w.end(), s);
      i = it == w.begin() ? 0 : std::size_t(it - w.begin()) - 1;
    } else {
      while (i + 1 < w.size() && w[i + 1] <= s) ++i;
    }
    i = std::min(i, pts.size() - 2);
    hint = i;
    const double len = w[i + 1] - w[i];
    return lerp(pts[i], pts[i + 1], len > 0 ? std::clamp((s - w[i]) / len, 0.0, 1.0) : 0.0);
  }
};

class LevelCurveWalker {
 public:
  /// corners: the part's corners in order (x, pinches, y), each with the boundary vertices
  /// that follow it along O and along I (the first vertex of the next segment on each chain).
  struct Corner {
    int vertex, next_outer, next_inner;
  };

  LevelCurveWalker(const HarmonicField& f, const MeshAdjacency& adjacency, const StreamFunction& psi,
                   std::vector<Corner> corners)
      : f_(f), m_(f.mesh), adjacency_(adjacency), psi_(psi), corners_(std::move(corners)) {}

  std::size_t segments() const { return corners_.size() - 1; }

  /// The level curve u = level, 0 < level < 1, of segment s. Empty when the segment has no
  /// such level (a segment whose chain there is a single edge between corners).
  LevelCurve walk(double level, std::size_t s) const {
    LevelCurve curve;
    const Corner& c = corners_[s];
    auto above = [&](int vertex) { return f_.u[std::size_t(vertex)] >= level; };
    int a = c.vertex, b = -1;
    for (int n : {c.next_outer, c.next_inner})
      if (n >= 0 && above(a) != above(n)) b = n;
    if (b < 0) return curve;
    int entry = 0;
    int t = adjacency_.boundary_triangle(a, b, &entry);
    if (t < 0) return curve;
    push(curve, std::size_t(t), entry, level);
    for (std::size_t step = 0; step <= m_.triangles.size(); ++step) {
      const auto& tri = m_.triangles[std::size_t(t)];
      int exit = -1;
      for (int k : {(entry + 1) % 3, (entry + 2) % 3})
        if (above(tri[k]) != above(tri[(k + 1) % 3])) {
          exit = k;
          break;
        }
      if (exit < 0) break;
      push(curve, std::size_t(t), exit, level);
      const int next = adjacency_.nbr[3 * std::size_t(t) + std::size_t(exit)];
      if (next < 0) {
        make_increasing(curve.w);
        return curve;
      }
      entry = adjacency_.nbr_edge[3 * std::size_t(t) + std::size_t(exit)];
      t = next;
    }
    throw PartNotMeshed(HarmonicFallback::Streamline, "a level curve of the harmonic field did not reach the boundary");
  }

 private:
  // The point where u = level on edge k of triangle t, whose ends lie on different sides, and ψ there.
  void push(LevelCurve& curve, std::size_t t, int k, double level) const {
    const int p = m_.triangles[t][k], q = m_.triangles[t][(k + 1) % 3];
    const double up = f_.u[std::size_t(p)], uq = f_.u[std::size_t(q)];
    const double lambda = uq != up ? std::clamp((level - up) / (uq - up), 0.0, 1.0) : 0.5;
    const Vec2 point = lerp(m_.vertices[std::size_t(p)], m_.vertices[std::size_t(q)], lambda);
    curve.pts.push_back(point);
    curve.w.push_back(psi_.at(adjacency_, t, k, point));
  }

  const HarmonicField& f_;
  const PartMesh& m_;
  const MeshAdjacency& adjacency_;
  const StreamFunction& psi_;
  std::vector<Corner> corners_;
};

}  // namespace coremorph::detail
