#pragma once
// Streamlines of a harmonic field on a part's triangle mesh (harmonic growing): the
// walk down (or up) the piecewise-linear field u, from a chain vertex or a point on a chain's
// boundary edge to the other chain.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "detail/harmonic_part.hpp"

namespace coremorph::detail {

// Triangle adjacency: nbr[3t+k] is the triangle across edge k = (v[k], v[k+1]), or -1.
struct MeshAdjacency {
  std::vector<int> nbr;
  std::vector<int> start, incident;  // CSR: triangles around each vertex

  explicit MeshAdjacency(const PartMesh& m) {
    const std::size_t F = m.triangles.size(), V = m.vertices.size();
    std::vector<std::pair<std::uint64_t, int>> edges;
    edges.reserve(3 * F);
    for (std::size_t t = 0; t < F; ++t)
      for (int k = 0; k < 3; ++k) {
        std::uint64_t a = std::uint64_t(m.triangles[t][k]), b = std::uint64_t(m.triangles[t][(k + 1) % 3]);
        edges.push_back({std::min(a, b) * V + std::max(a, b), int(3 * t + k)});
      }
    std::sort(edges.begin(), edges.end());
    nbr.assign(3 * F, -1);
    for (std::size_t i = 0; i + 1 < edges.size(); ++i)
      if (edges[i].first == edges[i + 1].first) {
        nbr[edges[i].second] = edges[i + 1].second / 3;
        nbr[edges[i + 1].second] = edges[i].second / 3;
        ++i;
      }
    start.assign(V + 1, 0);
    for (const auto& t : m.triangles)
      for (int v : t) ++start[v + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    incident.resize(start.back());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < F; ++t)
      for (int v : m.triangles[t]) incident[fill[v]++] = int(t);
  }
};

// One streamline of -s·∇u (s = +1: down from O to I; s = -1: up from I to O), as points with
// their u values. The walk moves straight across a triangle along its constant gradient; where
// the flow of the next triangle points back, it slides along the shared edge to its lower end.
class Tracer {
 public:
  Tracer(const HarmonicField& f, const MeshAdjacency& adjacency) : f_(f), m_(f.mesh), adjacency_(adjacency) {}

  struct Path {
    std::vector<Vec2> pts;
    std::vector<double> u;
    // Where it ended: on vertex `end_vertex`, or on edge (end_a, end_b) at parameter end_lambda.
    int end_vertex = -1, end_a = -1, end_b = -1;
    double end_lambda = 0;
  };

  // From a mesh vertex.
  Path from_vertex(int v, double s) const {
    Path p;
    push(p, m_.vertices[v], f_.u[v]);
    walk(p, State{v, -1, -1, -1, 0.0}, s);
    return p;
  }

  // From the point at parameter lambda on boundary edge (a, b) of the chain it starts on (a
  // chain vertex the mesh left out, see chain_thinning).
  Path from_boundary_point(int a, int b, double lambda, double s) const {
    int enter = -1;
    for (int i = adjacency_.start[a]; i < adjacency_.start[a + 1] && enter < 0; ++i)
      for (int w : m_.triangles[adjacency_.incident[i]])
        if (w == b) enter = adjacency_.incident[i];
    if (enter < 0) throw PartNotMeshed(HarmonicFallback::BoundaryLost, "a thinned chain point is on no boundary edge");
    Path p;
    push(p, lerp(m_.vertices[a], m_.vertices[b], lambda), s > 0 ? 1.0 : 0.0);
    walk(p, State{-1, a, b, -1, lambda, enter}, s);
    return p;
  }

 private:
  struct State {
    int vertex;        // >= 0: at a vertex
    int a, b;          // else on edge (a, b) at lambda
    int came_from;     // triangle we arrived through (edge state), -1 at the start
    double lambda;
    int enter = -1;    // edge state on the boundary, at the start: the triangle to enter
  };

  void push(Path& p, Vec2 q, double u) const {
    if (!p.u.empty()) u = std::min(u, p.u.back());  // u never rises along a down path
    p.pts.push_back(q);
    p.u.push_back(u);
  }
  void push_up(Path& p, Vec2 q, double u) const {
    if (!p.u.empty()) u = std::max(u, p.u.back());
    p.pts.push_back(q);
    p.u.push_back(u);
  }

  // On the chain a streamline of direction s ends on (intersection vertices end both).
  bool on_target(int vertex, double s) const {
    BoundaryRole r = m_.role[vertex];
    return r == BoundaryRole::Corner || r == (s > 0 ? BoundaryRole::Inner : BoundaryRole::Outer);
  }
  // The other chain, or an intersection vertex (the end of both chains).
  bool done(int vertex, double s) const {
    BoundaryRole r = m_.role[vertex];
    return r == BoundaryRole::Corner || (s > 0 ? r == BoundaryRole::Inner : r == BoundaryRole::Outer);
  }

  // Exit of the ray q + λd from triangle t through an edge other than `skip_edge`: the edge
  // index, its parameter and the ray parameter.
  bool exit(int t, Vec2 q, Vec2 d, int skip_edge, int& edge, double& lambda) const {
    double best = std::numeric_limits<double>::infinity();
    const double len = norm(d);
    if (len == 0) return false;
    d = (1.0 / len) * d;  // the ray parameter is then a length
    for (int k = 0; k < 3; ++k) {
      if (k == skip_edge) continue;
      Vec2 a = m_.vertices[m_.triangles[t][k]], b = m_.vertices[m_.triangles[t][(k + 1) % 3]];
      Vec2 e = b - a;
      double den = cross(d, e);
      if (den == 0) continue;
      double ray = cross(a - q, e) / den, along = cross(a - q, d) / den;
      if (ray > 1e-12 * norm(e) && along >= -1e-9 && along <= 1 + 1e-9 && ray < best) {
        best = ray, edge = k, lambda = std::clamp(along, 0.0, 1.0);
      }
    }
    return std::isfinite(best);
  }

  void walk(Path& p, State st, double s) const {
    const std::size_t max_steps = 8 * m_.triangles.size() + 64;
    auto record = [&](Vec2 q, double u) { s > 0 ? push(p, q, u) : push_up(p, q, u); };
    for (std::size_t step = 0; step < max_steps; ++step) {
      if (st.vertex >= 0) {
        const int v = st.vertex;
        if (done(v, s)) {
          p.end_vertex = v;
          return;
        }
        const Vec2 pv = m_.vertices[v];
        // A triangle whose wedge at v holds its own descent direction.
        int chosen = -1, chosen_k = 0;
        for (int i = adjacency_.start[v]; i < adjacency_.start[v + 1]; ++i) {
          const int t = adjacency_.incident[i];
          const auto& tri = m_.triangles[t];
          int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
          Vec2 d = (-s) * f_.grad[t];
          if (d.x == 0 && d.y == 0) continue;
          Vec2 a = m_.vertices[tri[(k + 1) % 3]], b = m_.vertices[tri[(k + 2) % 3]];
          if (cross(a - pv, d) >= 0 && cross(d, b - pv) >= 0) {
            chosen = t, chosen_k = k;
            break;
          }
        }
        if (chosen >= 0) {
          int edge = (chosen_k + 1) % 3;  // the edge opposite v
          int e = 0;
          double lambda = 0;
          if (exit(chosen, pv, (-s) * f_.grad[chosen], -1, e, lambda) && e == edge) {
            if (advance_to_edge(p, st, chosen, e, lambda, s, record)) continue;
          }
        }
        // No wedge holds its flow: slide along the steepest descending edge.
        int next = -1;
        double best = 0;
        for (int i = adjacency_.start[v]; i < adjacency_.start[v + 1]; ++i)
          for (int w : m_.triangles[adjacency_.incident[i]]) {
            if (w == v) continue;
            double drop = s * (f_.u[v] - f_.u[w]) / std::max(distance(pv, m_.vertices[w]), 1e-300);
            if (drop > best) best = drop, next = w;
          }
        // A plateau: where the mesh has triangles with all three vertices on one chain, u is
        // exactly constant. The true field is within a hair of that constant there, so the
        // streamline crosses the plateau at constant u toward the nearest descent.
        if (next < 0) {
          // A plateau or a discrete local minimum: walk the shortest edge path to a vertex
          // that is strictly lower (or on the target chain). Each escape ends lower, so the
          // walk cannot cycle.
          std::vector<int> path = escape(v, s);
          if (path.empty()) throw PartNotMeshed(HarmonicFallback::Streamline, "a streamline stopped at a vertex with no descent");
          for (int w : path) record(m_.vertices[w], f_.u[w]);
          next = path.back();
        } else {
          record(m_.vertices[next], f_.u[next]);
        }
        st = State{next, -1, -1, -1, 0.0};
        continue;
      }
      // On edge (a, b): enter the triangle across it, or slide along the edge.
      const int t = st.enter >= 0 ? st.enter : across(st.came_from, st.a, st.b);
      if (t < 0) {
        if (on_target(st.a, s) && on_target(st.b, s)) {  // the other chain: the streamline ends
          p.end_a = st.a, p.end_b = st.b, p.end_lambda = st.lambda;
          return;
        }
        // Rounding on a near-flat triangle aimed it at its own chain: go on from the lower end.
        int lower = s * f_.u[st.a] <= s * f_.u[st.b] ? st.a : st.b;
        record(m_.vertices[lower], f_.u[lower]);
        st = State{lower, -1, -1, -1, 0.0};
        continue;
      }
      const auto& tri = m_.triangles[t];
      int k = 0;
      while (!((tri[k] == st.a && tri[(k + 1) % 3] == st.b) || (tri[k] == st.b && tri[(k + 1) % 3] == st.a))) ++k;
      const Vec2 pa = m_.vertices[st.a], pb = m_.vertices[st.b];
      const Vec2 q = lerp(pa, pb, st.lambda);
      const Vec2 c = m_.vertices[tri[(k + 2) % 3]];
      const Vec2 d = (-s) * f_.grad[t];
      double side_c = cross(pb - pa, c - pa), side_d = cross(pb - pa, d);
      if ((side_c > 0 && side_d > 0) || (side_c < 0 && side_d < 0)) {
        int e = 0;
        double lambda = 0;
        if (exit(t, q, d, k, e, lambda) && advance_to_edge(p, st, t, e, lambda, s, record)) continue;
      }
      // The flows meet on this edge: slide to its lower end.
      int lower = s * f_.u[st.a] <= s * f_.u[st.b] ? st.a : st.b;
      record(m_.vertices[lower], f_.u[lower]);
      st = State{lower, -1, -1, -1, 0.0};
    }
    throw PartNotMeshed(HarmonicFallback::Streamline, "a streamline did not reach the other chain");
  }

  // Moves to edge e of triangle t at parameter lambda (snapping to its ends).
  template <class Record>
  bool advance_to_edge(Path& p, State& st, int t, int e, double lambda, double s, Record& record) const {
    const auto& tri = m_.triangles[t];
    int a = tri[e], b = tri[(e + 1) % 3];
    // Only a strict descent counts: on near-flat triangles rounding picks the direction.
    const double here = p.u.back(), there = (1 - lambda) * f_.u[a] + lambda * f_.u[b];
    if (!(s * there < s * here - 1e-13)) return false;
    if (lambda <= 1e-9 || lambda >= 1 - 1e-9) {
      int v = lambda <= 1e-9 ? a : b;
      if (st.vertex == v) return false;
      record(m_.vertices[v], f_.u[v]);
      st = State{v, -1, -1, -1, 0.0};
      return true;
    }
    record(lerp(m_.vertices[a], m_.vertices[b], lambda), (1 - lambda) * f_.u[a] + lambda * f_.u[b]);
    st = State{-1, a, b, t, lambda};
    return true;
  }

  int across(int t, int a, int b) const {
    const auto& tri = m_.triangles[t];
    for (int k = 0; k < 3; ++k)
      if ((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a)) return adjacency_.nbr[3 * t + k];
    return -1;
  }

  // Breadth-first from v to the nearest vertex below v (in s·u) or on the target chain; the
  // path excludes v. Empty when there is none.
  // The search is local: its marks are stamped in per-thread arrays that outlive the call. A
  // vector over all vertices filled at every escape made a fuzzed sliver (82k vertices, large
  // plateaus) trace for 60 s under ASan.
  std::vector<int> escape(int v, double s) const {
    struct Scratch {
      std::vector<unsigned> seen;  // == stamp: visited in this search
      std::vector<int> parent, queue;
      unsigned stamp = 0;
    };
    thread_local Scratch w;
    const std::size_t V = m_.vertices.size();
    if (w.seen.size() < V) w.seen.assign(V, 0), w.parent.resize(V);
    if (++w.stamp == 0) std::fill(w.seen.begin(), w.seen.end(), 0u), w.stamp = 1;
    w.queue.assign(1, v);
    w.seen[std::size_t(v)] = w.stamp;
    for (std::size_t q = 0; q < w.queue.size(); ++q) {
      const int a = w.queue[q];
      if (a != v && (done(a, s) || s * f_.u[a] < s * f_.u[v])) {
        std::vector<int> path;
        for (int x = a; x != v; x = w.parent[std::size_t(x)]) path.push_back(x);
        std::reverse(path.begin(), path.end());
        return path;
      }
      for (int i = adjacency_.start[a]; i < adjacency_.start[a + 1]; ++i)
        for (int x : m_.triangles[adjacency_.incident[i]])
          if (w.seen[std::size_t(x)] != w.stamp) w.seen[std::size_t(x)] = w.stamp, w.parent[std::size_t(x)] = a, w.queue.push_back(x);
    }
    return {};
  }

  const HarmonicField& f_;
  const PartMesh& m_;
  const MeshAdjacency& adjacency_;
};

}  // namespace coremorph::detail
