// Harmonic growing of one part: cotangent Laplacian, sparse Cholesky, streamline tracing.
#include "detail/harmonic_part.hpp"

#include "detail/chain_thinning.hpp"
#include "detail/two_threads.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace coremorph::detail {
namespace {

double cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double dot2(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

// Triangle adjacency: nbr[3t+k] is the triangle across edge k = (v[k], v[k+1]), or -1.
struct Topology {
  std::vector<int> nbr;
  std::vector<int> start, incident;  // CSR: triangles around each vertex

  explicit Topology(const PartMesh& m) {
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
  Tracer(const HarmonicField& f, const Topology& topo) : f_(f), m_(f.mesh), topo_(topo) {}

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
    for (int i = topo_.start[a]; i < topo_.start[a + 1] && enter < 0; ++i)
      for (int w : m_.triangles[topo_.incident[i]])
        if (w == b) enter = topo_.incident[i];
    if (enter < 0) throw std::runtime_error("a thinned chain point is on no boundary edge");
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
      double den = cross2(d, e);
      if (den == 0) continue;
      double ray = cross2(a - q, e) / den, along = cross2(a - q, d) / den;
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
        for (int i = topo_.start[v]; i < topo_.start[v + 1]; ++i) {
          const int t = topo_.incident[i];
          const auto& tri = m_.triangles[t];
          int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
          Vec2 d = (-s) * f_.grad[t];
          if (d.x == 0 && d.y == 0) continue;
          Vec2 a = m_.vertices[tri[(k + 1) % 3]], b = m_.vertices[tri[(k + 2) % 3]];
          if (cross2(a - pv, d) >= 0 && cross2(d, b - pv) >= 0) {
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
        for (int i = topo_.start[v]; i < topo_.start[v + 1]; ++i)
          for (int w : m_.triangles[topo_.incident[i]]) {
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
          if (path.empty()) throw std::runtime_error("a streamline stopped at a vertex with no descent");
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
      double side_c = cross2(pb - pa, c - pa), side_d = cross2(pb - pa, d);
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
    throw std::runtime_error("a streamline did not reach the other chain");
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
      if ((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a)) return topo_.nbr[3 * t + k];
    return -1;
  }

  // Breadth-first from v to the nearest vertex below v (in s·u) or on the target chain; the
  // path excludes v. Empty when there is none.
  std::vector<int> escape(int v, double s) const {
    std::vector<int> parent(m_.vertices.size(), -2), queue{v};
    parent[v] = -1;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int a = queue[q];
      if (a != v && (done(a, s) || s * f_.u[a] < s * f_.u[v])) {
        std::vector<int> path;
        for (int w = a; w != v; w = parent[w]) path.push_back(w);
        std::reverse(path.begin(), path.end());
        return path;
      }
      for (int i = topo_.start[a]; i < topo_.start[a + 1]; ++i)
        for (int w : m_.triangles[topo_.incident[i]])
          if (parent[w] == -2) parent[w] = a, queue.push_back(w);
    }
    return {};
  }

  const HarmonicField& f_;
  const PartMesh& m_;
  const Topology& topo_;
};

// A streamline as a track: head on O (u = 1), tail on I (u = 0), timed by τ = 1 - u.
struct Streamline {
  std::vector<Vec2> pts;     // from O to I
  std::vector<double> tau;   // nondecreasing, 0 … 1
  double outer_pos = 0, inner_pos = 0;
};

Streamline to_streamline(Tracer::Path&& p, bool downward, const PartMesh& m) {
  Streamline s;
  s.pts = std::move(p.pts);
  s.tau.resize(p.u.size());
  for (std::size_t k = 0; k < p.u.size(); ++k) s.tau[k] = std::clamp(1.0 - p.u[k], 0.0, 1.0);
  if (!downward) {
    std::reverse(s.pts.begin(), s.pts.end());
    std::reverse(s.tau.begin(), s.tau.end());
  }
  // The ends are on the chains: τ is exactly 0 at the head and 1 at the tail.
  s.tau.front() = 0.0, s.tau.back() = 1.0;
  for (std::size_t k = 1; k < s.tau.size(); ++k) s.tau[k] = std::max(s.tau[k], s.tau[k - 1]);
  const std::vector<double>& pos = downward ? m.inner_pos : m.outer_pos;
  double end = p.end_vertex >= 0 ? pos[p.end_vertex] : (1 - p.end_lambda) * pos[p.end_a] + p.end_lambda * pos[p.end_b];
  (downward ? s.inner_pos : s.outer_pos) = end;
  return s;
}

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

// Where one chain vertex's streamline starts: every inner vertex of O traces down, every inner
// vertex of I traces up.
struct Seed {
  bool down;
  double pos;            // along the full chain it starts on (O down, I up)
  Vec2 exact;            // the chain vertex: its track's head (down) or tail (up)
  int vertex = -1;       // its mesh vertex; -1 when the thinned mesh left it out, and then
  int a = -1, b = -1;    //   it starts on boundary edge (a, b) at lambda
  double lambda = 0;
  bool fixed = false;    // on both chains (a pinch): it stays where it is
  double fixed_outer = 0, fixed_inner = 0;  // a pinch's places on O and I
};

// Streamlines of the exact field never cross. Traced ones can, by a hair, where they merge, and
// plateau crossings can reorder them; the superpolygon needs its heads in O's order and its
// tails in I's order. So the up-traced lines (tails fixed on I's vertices) keep I's order among
// themselves, and the free ends (a down-trace's tail, an up-trace's head) are clamped between
// their fixed neighbours. Every end is then put on the full chains: the seed's own vertex, and
// the free end at its place on the other chain (a thinned mesh traced it on a thin edge).
void untangle(std::vector<std::size_t>& order, const std::vector<Seed>& seeds, std::vector<Streamline>& lines,
              const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  const std::size_t n = order.size();
  auto is_up = [&](std::size_t i) { return !seeds[i].fixed && !seeds[i].down; };
  auto inner = [&](std::size_t i) { return seeds[i].fixed ? seeds[i].fixed_inner : lines[i].inner_pos; };
  auto outer = [&](std::size_t i) { return seeds[i].fixed ? seeds[i].fixed_outer : lines[i].outer_pos; };
  std::vector<std::size_t> slots, ups;
  for (std::size_t k = 0; k < n; ++k)
    if (is_up(order[k])) slots.push_back(k), ups.push_back(order[k]);
  std::stable_sort(ups.begin(), ups.end(), [&](std::size_t a, std::size_t b) { return inner(a) < inner(b); });
  for (std::size_t j = 0; j < slots.size(); ++j) order[slots[j]] = ups[j];

  std::vector<double> o(n), i(n);
  std::vector<char> o_fixed(n), i_fixed(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t s = order[k];
    o[k] = outer(s), i[k] = inner(s);
    o_fixed[k] = seeds[s].fixed || seeds[s].down;
    i_fixed[k] = seeds[s].fixed || !seeds[s].down;
  }
  make_monotone(o, o_fixed);
  make_monotone(i, i_fixed);
  const Polyline po(O), pi(I);
  for (std::size_t k = 0; k < n; ++k) {
    const Seed& seed = seeds[order[k]];
    if (seed.fixed) continue;
    Streamline& line = lines[order[k]];
    line.outer_pos = o[k], line.inner_pos = i[k];
    line.pts.front() = seed.down ? seed.exact : po.point_at(o[k]);
    line.pts.back() = seed.down ? pi.point_at(i[k]) : seed.exact;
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

// The seeds of one chain (O when down): on its mesh vertex when the mesh kept it, else on the
// boundary edge holding its place along the thin chain.
void add_seeds(std::vector<Seed>& seeds, const std::vector<Vec2>& chain, const ThinChain& thin,
               const ThinChain& other, bool down, const PartMesh& m) {
  const std::vector<std::pair<double, int>> along = chain_vertices(m, down);
  const std::vector<int>& mesh_vertex = down ? m.outer_vertex : m.inner_vertex;
  for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
    Seed seed{down, thin.full_cum[k], chain[k]};
    const int j = thin.kept_index[k];
    if (j >= 0) {
      seed.vertex = mesh_vertex[std::size_t(j)];
      if (m.role[std::size_t(seed.vertex)] == BoundaryRole::Corner) {
        seed.fixed = true;
        const double other_pos = other.full_position(down ? m.inner_pos[std::size_t(seed.vertex)] : m.outer_pos[std::size_t(seed.vertex)]);
        seed.fixed_outer = down ? seed.pos : other_pos;
        seed.fixed_inner = down ? other_pos : seed.pos;
      }
    } else {
      const double s = thin.thin_position(int(k));
      auto it = std::upper_bound(along.begin(), along.end(), std::pair{s, std::numeric_limits<int>::max()});
      const std::size_t hi = std::clamp(std::size_t(it - along.begin()), std::size_t(1), along.size() - 1);
      const auto [s0, a] = along[hi - 1];
      const auto [s1, b] = along[hi];
      seed.a = a, seed.b = b;
      seed.lambda = s1 > s0 ? std::clamp((s - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
    }
    seeds.push_back(seed);
  }
}

}  // namespace

HarmonicField solve_harmonic(const std::vector<Vec2>& O, const std::vector<Vec2>& I, bool reject_crossings) {
  HarmonicField f;
  const auto t0 = std::chrono::steady_clock::now();
  f.mesh = mesh_part(O, I, reject_crossings);
  if (std::getenv("COREMORPH_TIMING"))
    std::fprintf(stderr, "coremorph:   part mesh %.1f ms\n",
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  const PartMesh& m = f.mesh;
  const std::size_t V = m.vertices.size();
  f.u.assign(V, 0.0);
  std::vector<int> unknown(V, -1);
  int n = 0;
  for (std::size_t v = 0; v < V; ++v) {
    switch (m.role[v]) {
      case BoundaryRole::Outer: f.u[v] = 1.0; break;
      case BoundaryRole::Inner: f.u[v] = 0.0; break;
      case BoundaryRole::Corner: f.u[v] = 0.5; break;
      case BoundaryRole::Interior: unknown[v] = n++; break;
    }
  }
  if (n > 0) {
    // Cotangent weights: w_ij = (cot α + cot β) / 2 over the triangles at edge ij.
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(9 * m.triangles.size());
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        int o = t[k], i = t[(k + 1) % 3], j = t[(k + 2) % 3];
        Vec2 a = m.vertices[i] - m.vertices[o], b = m.vertices[j] - m.vertices[o];
        double area2 = std::abs(cross2(a, b));
        double w = area2 > 0 ? 0.5 * dot2(a, b) / area2 : 0.0;
        for (auto [p, q] : {std::pair{i, j}, std::pair{j, i}}) {
          if (unknown[p] < 0) continue;
          triplets.push_back({unknown[p], unknown[p], w});
          if (unknown[q] >= 0) triplets.push_back({unknown[p], unknown[q], -w});
          else rhs[unknown[p]] += w * f.u[q];
        }
      }
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::VectorXd x;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(L);
    if (ldlt.info() == Eigen::Success) x = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success || !x.allFinite()) {
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(L);
      if (lu.info() != Eigen::Success) throw std::runtime_error("the harmonic field's system is singular");
      x = lu.solve(rhs);
    }
    for (std::size_t v = 0; v < V; ++v)
      if (unknown[v] >= 0) f.u[v] = std::clamp(x[unknown[v]], 0.0, 1.0);
  }
  f.grad.resize(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    Vec2 p0 = m.vertices[tri[0]], p1 = m.vertices[tri[1]], p2 = m.vertices[tri[2]];
    double area2 = cross2(p1 - p0, p2 - p0);
    Vec2 g{0, 0};
    if (area2 != 0)
      for (int k = 0; k < 3; ++k) {
        Vec2 e = m.vertices[tri[(k + 2) % 3]] - m.vertices[tri[(k + 1) % 3]];  // opposite edge
        g = g + (f.u[tri[k]] / area2) * Vec2{-e.y, e.x};
      }
    f.grad[t] = g;
  }
  return f;
}

double field_value(const HarmonicField& f, Vec2 p) {
  const PartMesh& m = f.mesh;
  double best_out = std::numeric_limits<double>::infinity(), value = -1;
  for (const auto& t : m.triangles) {
    Vec2 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    double area = cross2(b - a, c - a);
    if (area == 0) continue;
    double l0 = cross2(b - p, c - p) / area, l1 = cross2(c - p, a - p) / area, l2 = 1 - l0 - l1;
    double out = std::max({-l0, -l1, -l2, 0.0});  // how far outside, in barycentric terms
    if (out < best_out) best_out = out, value = l0 * f.u[t[0]] + l1 * f.u[t[1]] + l2 * f.u[t[2]];
  }
  return best_out <= 1e-9 ? value : -1;
}

AreaBelowLevel::AreaBelowLevel(const HarmonicField& f, int levels) : table_(std::size_t(levels), 0.0) {
  // u is linear on each triangle: with sorted corner values u0 ≤ u1 ≤ u2, the share of its area
  // below ℓ is (ℓ-u0)² / ((u1-u0)(u2-u0)) up to u1 and 1 - (u2-ℓ)² / ((u2-u1)(u2-u0)) above.
  // Each triangle adds its area at the levels above u2 (as a step, via a difference table) and
  // its exact partial share at the levels in [u0, u2).
  const int n = levels;
  std::vector<double> step(std::size_t(n) + 1, 0.0);
  double total = 0;
  for (const auto& t : f.mesh.triangles) {
    Vec2 a = f.mesh.vertices[t[0]], b = f.mesh.vertices[t[1]], c = f.mesh.vertices[t[2]];
    const double area = 0.5 * std::abs(cross2(b - a, c - a));
    if (area == 0) continue;
    total += area;
    double u[3] = {f.u[t[0]], f.u[t[1]], f.u[t[2]]};
    std::sort(u, u + 3);
    auto level = [&](int k) { return double(k) / (n - 1); };
    int first = int(std::ceil(u[0] * (n - 1))), past = int(std::ceil(u[2] * (n - 1)));
    first = std::clamp(first, 0, n), past = std::clamp(past, 0, n);
    for (int k = first; k < past; ++k) {
      const double l = level(k);
      double share;
      if (l <= u[1]) share = u[1] > u[0] ? (l - u[0]) * (l - u[0]) / ((u[1] - u[0]) * (u[2] - u[0])) : 0.0;
      else share = 1 - (u[2] - l) * (u[2] - l) / ((u[2] - u[1]) * (u[2] - u[0]));
      table_[std::size_t(k)] += area * std::clamp(share, 0.0, 1.0);
    }
    step[std::size_t(past)] += area;  // fully below from level `past` on
  }
  double run = 0;
  for (int k = 0; k < n; ++k) {
    run += step[std::size_t(k)];
    table_[std::size_t(k)] = total > 0 ? std::clamp((table_[std::size_t(k)] + run) / total, 0.0, 1.0) : double(k) / (n - 1);
  }
  for (int k = 1; k < n; ++k) table_[std::size_t(k)] = std::max(table_[std::size_t(k)], table_[std::size_t(k) - 1]);
  table_.front() = 0.0, table_.back() = 1.0;
}

double AreaBelowLevel::operator()(double level) const {
  const double x = std::clamp(level, 0.0, 1.0) * double(table_.size() - 1);
  const std::size_t k = std::min(std::size_t(x), table_.size() - 2);
  return table_[k] + (x - double(k)) * (table_[k + 1] - table_[k]);
}

std::vector<Track> harmonic_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I, VertexTracks& out,
                                 HarmonicTiming timing) {
  const auto t0 = std::chrono::steady_clock::now();
  // Dense chains are meshed thinned; should the thin chains cross, the part is meshed whole.
  std::pair<ThinChain, ThinChain> thin = thin_for_meshing(O, I);
  ThinChain &thin_o = thin.first, &thin_i = thin.second;  // (lambdas cannot capture structured bindings before C++20)
  HarmonicField field;
  if (thin_o.thinned() || thin_i.thinned()) {
    try {
      field = solve_harmonic(thin_o.points, thin_i.points, true);
    } catch (const ChainsCross&) {
      thin_o = ThinChain::whole(O), thin_i = ThinChain::whole(I);
    }
  }
  if (field.mesh.vertices.empty()) field = solve_harmonic(O, I);
  const auto t1 = std::chrono::steady_clock::now();
  const PartMesh& m = field.mesh;
  Topology topo(m);
  Tracer tracer(field, topo);

  std::vector<Seed> seeds;
  add_seeds(seeds, O, thin_o, thin_i, true, m);
  add_seeds(seeds, I, thin_i, thin_o, false, m);
  std::vector<Streamline> lines(seeds.size());
  auto trace = [&](std::size_t begin, std::size_t step) {
    for (std::size_t i = begin; i < seeds.size(); i += step) {
      const Seed& s = seeds[i];
      if (s.fixed) continue;
      const double dir = s.down ? 1.0 : -1.0;
      lines[i] = to_streamline(s.vertex >= 0 ? tracer.from_vertex(s.vertex, dir)
                                             : tracer.from_boundary_point(s.a, s.b, s.lambda, dir),
                               s.down, m);
      // The free end's place, from the meshed chain's arc length to the full chain's.
      if (s.down) lines[i].outer_pos = s.pos, lines[i].inner_pos = thin_i.full_position(lines[i].inner_pos);
      else lines[i].inner_pos = s.pos, lines[i].outer_pos = thin_o.full_position(lines[i].outer_pos);
    }
  };
  on_two_threads([&](int k) { trace(std::size_t(k), 2); });

  if (std::getenv("COREMORPH_TIMING"))
    std::fprintf(stderr, "coremorph:   harmonic part |O|=%zu |I|=%zu (meshed %zu, %zu): %zu vertices, mesh+solve %.1f ms, trace %.1f ms\n",
                 O.size(), I.size(), thin_o.points.size(), thin_i.points.size(), m.vertices.size(),
                 std::chrono::duration<double, std::milli>(t1 - t0).count(),
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < seeds.size(); ++i) order.push_back(i);
  auto key = [&](std::size_t i) -> std::pair<double, double> {
    if (seeds[i].fixed) return {seeds[i].fixed_outer, seeds[i].fixed_inner};
    return {lines[i].outer_pos, lines[i].inner_pos};
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  untangle(order, seeds, lines, O, I);

  if (timing == HarmonicTiming::Area) {
    // The same level curves on another clock: level u is reached when the share 1 - G(u) of
    // the part has been swept, G(u) being the share of its area below u. G is used piecewise
    // linear between the levels k/16, and every path gets a point where it crosses one of
    // them: between two points u and τ are then both linear along the path, so every moving
    // track of the part stays on one level curve at every time, as with Level timing.
    const AreaBelowLevel G(field);
    constexpr int kKnots = 16;
    std::array<double, kKnots + 1> g{};
    for (int k = 0; k <= kKnots; ++k) g[std::size_t(k)] = G(double(k) / kKnots);
    auto clock = [&](double u) {
      const double x = std::clamp(u, 0.0, 1.0) * kKnots;
      const int k = std::min(int(x), kKnots - 1);
      return 1.0 - (g[std::size_t(k)] + (x - k) * (g[std::size_t(k) + 1] - g[std::size_t(k)]));
    };
    for (Streamline& line : lines) {
      if (line.pts.empty()) continue;
      std::vector<Vec2> pts{line.pts.front()};
      std::vector<double> tau{0.0};
      for (std::size_t k = 1; k < line.pts.size(); ++k) {
        const double ua = 1.0 - line.tau[k - 1], ub = 1.0 - line.tau[k];  // ua ≥ ub
        for (int j = int(std::ceil(ua * kKnots)) - 1; j > ub * kKnots && j >= 0; --j) {
          const double level = double(j) / kKnots;
          if (level >= ua) continue;
          pts.push_back(lerp(line.pts[k - 1], line.pts[k], (ua - level) / (ua - ub)));
          tau.push_back(std::max(tau.back(), clock(level)));
        }
        pts.push_back(line.pts[k]);
        tau.push_back(k + 1 == line.pts.size() ? 1.0 : std::max(tau.back(), clock(ub)));
      }
      line.pts = std::move(pts);
      line.tau = std::move(tau);
    }
  }
  std::vector<Track> tracks;
  tracks.reserve(order.size());
  for (std::size_t i : order) {
    if (seeds[i].fixed) {
      tracks.push_back(Track::fixed(seeds[i].exact));
      continue;
    }
    Streamline& s = lines[i];
    Polyline spine;
    spine.pts = std::move(s.pts);
    spine.cum = std::move(s.tau);
    Vec2 head = spine.pts.front(), tail = spine.pts.back();
    out.spines.push_back(std::move(spine));
    tracks.push_back(Track::make(head, tail, int(out.spines.size() - 1), 0.0, 1.0));
  }
  return tracks;
}

}  // namespace coremorph::detail
