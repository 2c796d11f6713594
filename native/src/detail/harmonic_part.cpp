// Harmonic growing of one part: cotangent Laplacian and sparse Cholesky, seeds on both chains,
// their streamlines (streamline_tracer.hpp) put in order and timed.
#include "detail/harmonic_part.hpp"

#include "detail/chain_thinning.hpp"
#include "detail/streamline_tracer.hpp"
#include "detail/parallel.hpp"
#include "detail/stage_timer.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace coremorph::detail {
namespace {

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

HarmonicField solve_harmonic(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  HarmonicField f;
  StageTimer timer;
  f.mesh = mesh_part(O, I);
  timer.report("  part mesh %.1f ms\n", 1e3 * timer.lap());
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
        double area2 = std::abs(cross(a, b));
        double w = area2 > 0 ? 0.5 * dot(a, b) / area2 : 0.0;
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
      if (lu.info() != Eigen::Success) throw PartNotMeshed(HarmonicFallback::Solver, "the harmonic field's system is singular");
      x = lu.solve(rhs);
    }
    for (std::size_t v = 0; v < V; ++v)
      if (unknown[v] >= 0) f.u[v] = std::clamp(x[unknown[v]], 0.0, 1.0);
  }
  f.grad.resize(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    Vec2 p0 = m.vertices[tri[0]], p1 = m.vertices[tri[1]], p2 = m.vertices[tri[2]];
    double area2 = cross(p1 - p0, p2 - p0);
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
    double area = cross(b - a, c - a);
    if (area == 0) continue;
    double l0 = cross(b - p, c - p) / area, l1 = cross(c - p, a - p) / area, l2 = 1 - l0 - l1;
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
    const double area = 0.5 * std::abs(cross(b - a, c - a));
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
  StageTimer timer;
  // Dense chains are meshed thinned; should the thin chains cross, the part is meshed whole.
  std::pair<ThinChain, ThinChain> thin = thin_for_meshing(O, I);
  ThinChain &thin_o = thin.first, &thin_i = thin.second;  // (lambdas cannot capture structured bindings before C++20)
  HarmonicField field;
  if (thin_o.thinned() || thin_i.thinned()) {
    try {
      field = solve_harmonic(thin_o.points, thin_i.points);
    } catch (const PartNotMeshed& e) {
      if (e.reason != HarmonicFallback::ChainsCross) throw;
      thin_o = ThinChain::whole(O), thin_i = ThinChain::whole(I);
    }
  }
  if (field.mesh.vertices.empty()) field = solve_harmonic(O, I);
  const double solve_seconds = timer.lap();
  const PartMesh& m = field.mesh;
  const MeshAdjacency adjacency(m);
  const Tracer tracer(field, adjacency);

  std::vector<Seed> seeds;
  add_seeds(seeds, O, thin_o, thin_i, true, m);
  add_seeds(seeds, I, thin_i, thin_o, false, m);
  std::vector<Streamline> lines(seeds.size());
  parallel_for(seeds.size(), 16, [&](std::size_t i) {
      const Seed& s = seeds[i];
      if (s.fixed) return;
      const double dir = s.down ? 1.0 : -1.0;
      lines[i] = to_streamline(s.vertex >= 0 ? tracer.from_vertex(s.vertex, dir)
                                             : tracer.from_boundary_point(s.a, s.b, s.lambda, dir),
                               s.down, m);
      // The free end's place, from the meshed chain's arc length to the full chain's.
      if (s.down) lines[i].outer_pos = s.pos, lines[i].inner_pos = thin_i.full_position(lines[i].inner_pos);
      else lines[i].inner_pos = s.pos, lines[i].outer_pos = thin_o.full_position(lines[i].outer_pos);
  });

  timer.report("  harmonic part |O|=%zu |I|=%zu (meshed %zu, %zu): %zu vertices, mesh+solve %.1f ms, trace %.1f ms\n",
               O.size(), I.size(), thin_o.points.size(), thin_i.points.size(), m.vertices.size(), 1e3 * solve_seconds,
               1e3 * timer.lap());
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
