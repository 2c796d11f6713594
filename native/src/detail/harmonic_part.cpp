// Harmonic growing of one part: cotangent Laplacian and sparse Cholesky for u, the flux of u
// through the chains, the level curves of u at the clock's knots (level_curve.hpp), one track
// per chain vertex through them, and tracks added where the fronts' chords stray.
#include "detail/harmonic_part.hpp"

#include "detail/chain_thinning.hpp"
#include "detail/level_curve.hpp"
#include "detail/parallel.hpp"
#include "detail/segment_grid.hpp"
#include "detail/stage_timer.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <list>
#include <numeric>

namespace coremorph::detail {
namespace {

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

// Where one track starts: an inner vertex of O (its head is exact), of I (its tail is exact),
// or a value of ψ between two tracks (refinement: both ends free).
struct Seed {
  enum Kind : char { Outer, Inner, Between } kind;
  double pos = 0;        // along the full chain of its exact end
  Vec2 exact;            // that end
  double c = 0;          // its value of ψ
  bool fixed = false;    // on both chains (a pinch): it stays where it is, at O's value of ψ
  double fixed_outer = 0, fixed_inner = 0;  // a pinch's places on O and I
};

// ψ at each boundary vertex of one chain (parallel to `along`): the mean of its values at the
// vertex on the chain's edges before and after it (x and y have one).
std::vector<double> chain_values(const std::vector<std::pair<double, int>>& along, const MeshAdjacency& adjacency,
                                 const StreamFunction& psi) {
  std::vector<double> out(along.size());
  for (std::size_t k = 0; k < along.size(); ++k) {
    double sum = 0;
    int count = 0;
    const Vec2 p = psi.f->mesh.vertices[std::size_t(along[k].second)];
    for (std::size_t j : {k - 1, k + 1}) {
      if (j >= along.size()) continue;  // (k - 1 wraps for k = 0)
      int edge = 0;
      const int t = adjacency.boundary_triangle(along[k].second, along[j].second, &edge);
      if (t >= 0) sum += psi.on_edge(std::size_t(t), edge, p), ++count;
    }
    if (count == 0) throw PartNotMeshed(HarmonicFallback::BoundaryLost, "a chain edge is on no triangle");
    out[k] = sum / count;
  }
  return out;
}

// The chain's seeds: its inner vertices, each with its value of ψ: its mesh vertex's, or, when
// the thinned mesh left it out, interpolated along the boundary edge that holds it.
void add_seeds(std::vector<Seed>& seeds, const std::vector<Vec2>& chain, const ThinChain& thin,
               const ThinChain& other, bool outer, const HarmonicField& f,
               const std::vector<std::pair<double, int>>& along, const std::vector<double>& values) {
  const PartMesh& m = f.mesh;
  const std::vector<int>& mesh_vertex = outer ? m.outer_vertex : m.inner_vertex;
  std::vector<double> value_of(m.vertices.size(), 0.0);
  for (std::size_t k = 0; k < along.size(); ++k) value_of[std::size_t(along[k].second)] = values[k];
  for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
    Seed seed{outer ? Seed::Outer : Seed::Inner, thin.full_cum[k], chain[k]};
    const int j = thin.kept_index[k];
    if (j >= 0) {
      const int vertex = mesh_vertex[std::size_t(j)];
      seed.c = value_of[std::size_t(vertex)];
      if (m.role[std::size_t(vertex)] == BoundaryRole::Corner) {
        seed.fixed = true;
        if (!outer) seed.c = std::numeric_limits<double>::quiet_NaN();  // set from O's values below
        const double other_pos = other.full_position(outer ? m.inner_pos[std::size_t(vertex)] : m.outer_pos[std::size_t(vertex)]);
        seed.fixed_outer = outer ? seed.pos : other_pos;
        seed.fixed_inner = outer ? other_pos : seed.pos;
      }
    } else {
      const double s = thin.thin_position(int(k));
      auto it = std::upper_bound(along.begin(), along.end(), std::pair{s, std::numeric_limits<int>::max()});
      const std::size_t hi = std::clamp(std::size_t(it - along.begin()), std::size_t(1), along.size() - 1);
      const double s0 = along[hi - 1].first, s1 = along[hi].first;
      const double lambda = s1 > s0 ? std::clamp((s - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
      seed.c = (1 - lambda) * values[hi - 1] + lambda * values[hi];
    }
    seeds.push_back(seed);
  }
}

// Arc length along the meshed chain where its ψ equals c (values: chain_values).
double chain_position(const std::vector<std::pair<double, int>>& along, const std::vector<double>& values, double c) {
  auto it = std::lower_bound(values.begin(), values.end(), c);
  if (it == values.begin()) return along.front().first;
  if (it == values.end()) return along.back().first;
  const std::size_t k = std::size_t(it - values.begin());
  const double lambda = values[k] > values[k - 1] ? std::clamp((c - values[k - 1]) / (values[k] - values[k - 1]), 0.0, 1.0) : 0.0;
  return (1 - lambda) * along[k - 1].first + lambda * along[k].first;
}

// The levels every track passes through, from 1 (O) down to 0 (I), with the time τ at each:
// levels evenly spaced in u and levels that leave even shares of the part's area swept. The
// latter resolve the levels near 1 where a long protrusion's whole area lies within a hair of
// u = 1. Level timing: τ = 1 - u; Area timing: τ = the share of the area above u, exactly.
// Between two knots a track moves straight, so every knot is a front on its level curve.
struct Knots {
  std::vector<double> level, tau;
};

Knots clock_knots(const HarmonicField& f, const AreaShares& shares_below, HarmonicTiming timing) {
  constexpr int kEven = 16;
  const PartMesh& m = f.mesh;
  std::vector<double> levels;
  for (int j = 1; j < kEven; ++j) levels.push_back(1.0 - double(j) / kEven);
  // Area knots: on the vertices sorted by u, each carrying a third of its triangles' area.
  std::vector<double> mass(m.vertices.size(), 0.0);
  for (const auto& t : m.triangles) {
    const double a = std::abs(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]])) / 6;
    for (int k : t) mass[std::size_t(k)] += a;
  }
  std::vector<int> by_u(m.vertices.size());
  std::iota(by_u.begin(), by_u.end(), 0);
  std::sort(by_u.begin(), by_u.end(), [&](int a, int b) { return f.u[std::size_t(a)] > f.u[std::size_t(b)]; });
  const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
  // Even shares, and shares that halve towards both ends: the last hundredth of a part's area
  // can lie deep in a narrow gap, within 1e-9 of u = 0, and there too the fronts need levels.
  std::vector<double> shares;
  for (int j = 1; j < kEven; ++j) shares.push_back(double(j) / kEven);
  for (int k = 5; k <= 23; k += 2) shares.push_back(std::ldexp(1.0, -k)), shares.push_back(1 - std::ldexp(1.0, -k));
  std::sort(shares.begin(), shares.end());
  double swept = 0;
  std::size_t i = 0;
  for (double share : shares) {
    const double want = total * share;
    while (i < by_u.size() && swept + mass[std::size_t(by_u[i])] < want) swept += mass[std::size_t(by_u[i++])];
    if (i < by_u.size()) levels.push_back(f.u[std::size_t(by_u[i])]);
  }
  std::sort(levels.begin(), levels.end(), std::greater<double>());
  Knots k;
  k.level.push_back(1.0), k.tau.push_back(0.0);
  for (double l : levels) {
    if (!(l > 0 && l < k.level.back())) continue;
    const double tau = timing == HarmonicTiming::Level ? 1.0 - l : 1.0 - shares_below.below(l);
    if (tau <= k.tau.back() || tau >= 1) continue;
    k.level.push_back(l), k.tau.push_back(tau);
  }
  k.level.push_back(0.0), k.tau.push_back(1.0);
  return k;
}

// The fronts of one part at the knots: curves[j][s] is level j's curve in segment s (the
// first and last knots are O and I themselves, and have none).
struct Fronts {
  std::vector<std::vector<LevelCurve>> curves;
  std::vector<Vec2> corner;      // corner s (x, pinches, y)
  std::vector<double> pinch_c;   // ψ of each pinch along O: where one segment gives way to the next

  std::size_t segment_of(double c) const {
    return std::size_t(std::upper_bound(pinch_c.begin(), pinch_c.end(), c) - pinch_c.begin());
  }
  // Where the track of ψ = c stands at knot j (0 < j < last), or `previous` where the curve
  // is missing.
  Vec2 at(std::size_t j, double c, Vec2 previous) const {
    const LevelCurve& curve = curves[j][segment_of(c)];
    return curve.pts.empty() ? previous : curve.at(c);
  }
};

// Refinement of one gap between neighbouring tracks (values ca < cb of one segment, with their
// points at every knot): where some front's chord strays from its level curve by more than
// `tol`, the value of v at the farthest point of the curve gets a track, and both halves are
// refined again, within `budget` added tracks.
void refine_gap(const Fronts& fronts, std::size_t segment, double ca, double cb, const Vec2* pa, const Vec2* pb,
                std::size_t K, double tol, std::size_t& budget, std::vector<double>& added) {
  if (budget == 0 || !(cb - ca > 1e-12)) return;
  double worst = tol, worst_c = ca;
  for (std::size_t j = 1; j + 1 < K; ++j) {
    const LevelCurve& curve = fronts.curves[j][segment];
    if (curve.pts.empty()) continue;
    auto first = std::upper_bound(curve.w.begin(), curve.w.end(), ca);
    for (auto it = first; it != curve.w.end() && *it < cb; ++it) {
      const double d = point_segment(curve.pts[std::size_t(it - curve.w.begin())], pa[j], pb[j]).dist;
      if (d > worst) worst = d, worst_c = *it;
    }
  }
  if (worst_c <= ca || worst_c >= cb) return;
  --budget;
  std::vector<Vec2> pm(K);
  pm.front() = lerp(pa[0], pb[0], 0.5), pm.back() = lerp(pa[K - 1], pb[K - 1], 0.5);  // ends: unused
  for (std::size_t j = 1; j + 1 < K; ++j) pm[j] = fronts.at(j, worst_c, pm[j - 1]);
  refine_gap(fronts, segment, ca, worst_c, pa, pm.data(), K, tol, budget, added);
  added.push_back(worst_c);
  refine_gap(fronts, segment, worst_c, cb, pm.data(), pb, K, tol, budget, added);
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
  // Cotangent weights: w_ij = (cot α + cot β) / 2 over the triangles at edge ij. Two right-hand
  // sides: u, and its complement 1 - u (1 on I, 0 on O).
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(9 * m.triangles.size());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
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
        else rhs(unknown[p], 0) += w * f.u[q], rhs(unknown[p], 1) += w * (1.0 - f.u[q]);
      }
    }
  if (n > 0) {
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::MatrixXd x;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(L);
    if (ldlt.info() == Eigen::Success) x = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success || !x.allFinite()) {
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(L);
      if (lu.info() != Eigen::Success) throw PartNotMeshed(HarmonicFallback::Solver, "the harmonic field's system is singular");
      x = lu.solve(rhs);
    }
    // Each solve is accurate where its own values are small (the Laplacian is an M-matrix, so
    // the substitutions add terms of one sign). Near O, where a long protrusion's far end lies
    // exponentially close to 1, u itself is rounding noise that fronts would follow; 1 - (1 - u)
    // is exact to an ulp there and 1 beyond, a flat end that the first fronts sweep.
    for (std::size_t v = 0; v < V; ++v)
      if (unknown[v] >= 0) {
        const double u = x(unknown[v], 0), complement = x(unknown[v], 1);
        f.u[v] = std::clamp(complement < u ? 1.0 - complement : u, 0.0, 1.0);
      }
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

namespace {
// Share of one triangle's area where u ≤ level, u linear with sorted corner values u0 ≤ u1 ≤ u2:
// (ℓ-u0)² / ((u1-u0)(u2-u0)) up to u1, and 1 - (u2-ℓ)² / ((u2-u1)(u2-u0)) above.
double triangle_share_below(const double (&u)[3], double l) {
  if (l >= u[2]) return 1.0;
  if (l <= u[0]) return 0.0;
  double share;
  if (l <= u[1]) share = u[1] > u[0] ? (l - u[0]) * (l - u[0]) / ((u[1] - u[0]) * (u[2] - u[0])) : 0.0;
  else share = 1 - (u[2] - l) * (u[2] - l) / ((u[2] - u[1]) * (u[2] - u[0]));
  return std::clamp(share, 0.0, 1.0);
}
}  // namespace

AreaShares::AreaShares(const HarmonicField& f) {
  tri_.reserve(f.mesh.triangles.size());
  for (const auto& t : f.mesh.triangles) {
    const Vec2 a = f.mesh.vertices[std::size_t(t[0])], b = f.mesh.vertices[std::size_t(t[1])], c = f.mesh.vertices[std::size_t(t[2])];
    double u[3] = {f.u[std::size_t(t[0])], f.u[std::size_t(t[1])], f.u[std::size_t(t[2])]};
    std::sort(u, u + 3);
    tri_.push_back({u[0], u[1], u[2], 0.5 * std::abs(cross(b - a, c - a))});
  }
  std::sort(tri_.begin(), tri_.end(), [](const auto& x, const auto& y) { return x[2] < y[2]; });
  whole_.assign(tri_.size() + 1, 0.0);
  for (std::size_t k = 0; k < tri_.size(); ++k) whole_[k + 1] = whole_[k] + tri_[k][3];
}

double AreaShares::below(double level) const {
  const double total = whole_.back();
  if (!(total > 0)) return std::clamp(level, 0.0, 1.0);
  // Wholly below: u2 ≤ level. Partly: the others with u0 < level.
  const std::size_t k = std::size_t(std::upper_bound(tri_.begin(), tri_.end(), level,
                                                     [](double l, const auto& t) { return l < t[2]; }) - tri_.begin());
  double below = whole_[k];
  for (std::size_t i = k; i < tri_.size(); ++i)
    if (tri_[i][0] < level) {
      const double u[3] = {tri_[i][0], tri_[i][1], tri_[i][2]};
      below += tri_[i][3] * triangle_share_below(u, level);
    }
  return std::clamp(below / total, 0.0, 1.0);
}

double area_share_below(const HarmonicField& f, double level) { return AreaShares(f).below(level); }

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
  const std::vector<std::pair<double, int>> along_o = chain_vertices(m, true), along_i = chain_vertices(m, false);

  // The corners in order, with the vertex after each along O and along I.
  std::vector<LevelCurveWalker::Corner> corners;
  {
    std::vector<std::size_t> co, ci;
    for (std::size_t k = 0; k < along_o.size(); ++k)
      if (m.role[std::size_t(along_o[k].second)] == BoundaryRole::Corner) co.push_back(k);
    for (std::size_t k = 0; k < along_i.size(); ++k)
      if (m.role[std::size_t(along_i[k].second)] == BoundaryRole::Corner) ci.push_back(k);
    if (co.size() != ci.size() || co.size() < 2)
      throw PartNotMeshed(HarmonicFallback::BoundaryLost, "the part's chains do not share their corners");
    for (std::size_t j = 0; j < co.size(); ++j)
      corners.push_back({along_o[co[j]].second, co[j] + 1 < along_o.size() ? along_o[co[j] + 1].second : -1,
                         ci[j] + 1 < along_i.size() ? along_i[ci[j] + 1].second : -1});
  }
  const MeshAdjacency adjacency(m);
  StreamFunction psi;
  {
    std::vector<std::pair<int, int>> links;
    for (std::size_t k = 1; k + 1 < along_o.size(); ++k)
      if (m.role[std::size_t(along_o[k].second)] == BoundaryRole::Corner)
        links.push_back({adjacency.boundary_triangle(along_o[k - 1].second, along_o[k].second),
                         adjacency.boundary_triangle(along_o[k].second, along_o[k + 1].second)});
    const int first = adjacency.boundary_triangle(along_o[0].second, along_o[1].second);
    if (first < 0 || std::any_of(links.begin(), links.end(), [](auto l) { return l.first < 0 || l.second < 0; }))
      throw PartNotMeshed(HarmonicFallback::BoundaryLost, "a chain edge is on no triangle");
    psi = stream_function(field, adjacency, first, links);
  }
  std::vector<double> values_o = chain_values(along_o, adjacency, psi), values_i = chain_values(along_i, adjacency, psi);
  if (values_o.back() < values_o.front()) {  // ψ is to increase from x to y
    for (double& p : psi.psi) p = -p;
    psi.sign = -1;
    values_o = chain_values(along_o, adjacency, psi), values_i = chain_values(along_i, adjacency, psi);
  }
  const LevelCurveWalker walker(field, adjacency, psi, corners);
  make_increasing(values_o), make_increasing(values_i);
  Fronts fronts;
  for (const auto& c : corners) fronts.corner.push_back(m.vertices[std::size_t(c.vertex)]);
  for (std::size_t k = 1; k + 1 < along_o.size(); ++k)
    if (m.role[std::size_t(along_o[k].second)] == BoundaryRole::Corner) fronts.pinch_c.push_back(values_o[k]);
  const std::size_t segments = walker.segments();

  std::vector<Seed> seeds;
  add_seeds(seeds, O, thin_o, thin_i, true, field, along_o, values_o);
  add_seeds(seeds, I, thin_i, thin_o, false, field, along_i, values_i);
  for (Seed& s : seeds) {  // a pinch seen from I: O's value, so that both copies sort together
    if (!std::isnan(s.c)) continue;
    std::size_t nearest = 0;
    for (std::size_t p = 1; p < fronts.pinch_c.size(); ++p)
      if (distance(s.exact, fronts.corner[p + 1]) < distance(s.exact, fronts.corner[nearest + 1])) nearest = p;
    s.c = fronts.pinch_c.empty() ? 0.0 : fronts.pinch_c[nearest];
  }
  // In the order of ψ, which is that of both chains.
  std::stable_sort(seeds.begin(), seeds.end(), [](const Seed& a, const Seed& b) { return a.c < b.c; });

  // The track of ψ = c at the chains: its head on O and its tail on I (where ψ is c there).
  const Polyline po(O), pi(I);
  auto head_of = [&](double c, Seed::Kind kind, Vec2 exact) {
    return kind == Seed::Outer ? exact : po.point_at(thin_o.full_position(chain_position(along_o, values_o, c)));
  };
  auto tail_of = [&](double c, Seed::Kind kind, Vec2 exact) {
    return kind == Seed::Inner ? exact : pi.point_at(thin_i.full_position(chain_position(along_i, values_i, c)));
  };

  // The knots: the clock's, and more wherever the tracks' straight moves between two knots
  // stray from the level curve halfway (in u) between them by more than `knot_tol`, as where a
  // track turns a corner between two levels. Finer wobbles are the mesh's: a level set of ψ
  // crosses each triangle straight, so tracks wander by a fraction of a triangle between
  // levels, and halving would not settle them. Both tolerances are shares of the part's size:
  // `tol` is how far a front's chord may stray from its level curve (the frames' bar is 0.5 %).
  double lo_x = O[0].x, hi_x = lo_x, lo_y = O[0].y, hi_y = lo_y;
  for (const auto* chain : {&O, &I})
    for (Vec2 p : *chain) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  const double size = std::hypot(hi_x - lo_x, hi_y - lo_y), tol = 1e-3 * size, knot_tol = 5e-3 * size;
  struct Knot {
    double level, tau;
    std::vector<LevelCurve> curves;  // per segment; none at O and I
    std::vector<Vec2> at;            // every seed's point
  };
  // Every seed's point at knot k, or every stride-th (a trial knot).
  // The seeds are in the order of ψ, as are each curve's points: one sweep places them all.
  auto place = [&](Knot& k, const std::vector<Vec2>* previous, std::size_t stride) {
    std::size_t segment = std::size_t(-1), hint = 0;
    for (std::size_t i = 0; i < seeds.size(); i += stride) {
      const std::size_t s = fronts.segment_of(seeds[i].c);
      if (s != segment) segment = s, hint = 0;
      const LevelCurve& curve = k.curves[s];
      k.at[i] = seeds[i].fixed ? seeds[i].exact : curve.pts.empty() ? (*previous)[i] : curve.at(seeds[i].c, hint);
    }
  };
  auto knot_at = [&](double level, double tau, const std::vector<Vec2>* previous, std::size_t stride = 1) {
    Knot k{level, tau, {}, std::vector<Vec2>(seeds.size())};
    if (level >= 1 || level <= 0) {
      for (std::size_t i = 0; i < seeds.size(); ++i)
        k.at[i] = seeds[i].fixed ? seeds[i].exact : level >= 1 ? head_of(seeds[i].c, seeds[i].kind, seeds[i].exact)
                                                               : tail_of(seeds[i].c, seeds[i].kind, seeds[i].exact);
      return k;
    }
    k.curves.resize(segments);
    for (std::size_t s = 0; s < segments; ++s) k.curves[s] = walker.walk(level, s);
    place(k, previous, stride);
    return k;
  };
  const AreaShares shares_below(field);
  auto tau_at = [&](double level) { return timing == HarmonicTiming::Level ? 1.0 - level : 1.0 - shares_below.below(level); };
  const Knots clock = clock_knots(field, shares_below, timing);
  std::vector<Knot> base(clock.level.size());  // the clock's knots
  base[0] = knot_at(1.0, 0.0, nullptr);
  base.back() = knot_at(0.0, 1.0, nullptr);
  parallel_for(base.size() - 2, 2, [&](std::size_t i) { base[i + 1] = knot_at(clock.level[i + 1], clock.tau[i + 1], &base[0].at); });
  for (std::size_t j = 1; j + 1 < base.size(); ++j)  // a missing curve keeps the knot before
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (base[j].curves[fronts.segment_of(seeds[i].c)].pts.empty()) base[j].at[i] = base[j - 1].at[i];
  // Rounds of halving: every open interval is tried at its middle level (side by side, on a
  // sample of the seeds); the strayest are kept, within the knot budget, and their halves open
  // in the next round.
  const std::size_t stride = std::max<std::size_t>(1, seeds.size() / 2048);
  constexpr std::size_t kMaxKnots = 144;
  std::list<Knot> knots(std::make_move_iterator(base.begin()), std::make_move_iterator(base.end()));
  std::vector<std::list<Knot>::iterator> open;
  for (auto it = knots.begin(); std::next(it) != knots.end(); ++it) open.push_back(it);
  for (int round = 0; round < 30 && !open.empty() && knots.size() < kMaxKnots; ++round) {
    std::vector<Knot> mids(open.size());
    std::vector<double> stray(open.size(), 0.0);
    parallel_for(open.size(), 1, [&](std::size_t q) {
      const Knot &a = *open[q], &b = *std::next(open[q]);
      if (!(a.level - b.level > 1e-15)) return;
      mids[q] = knot_at(0.5 * (a.level + b.level), tau_at(0.5 * (a.level + b.level)), &a.at, stride);
      if (!(mids[q].tau > a.tau && mids[q].tau < b.tau)) return;
      const double w = (mids[q].tau - a.tau) / (b.tau - a.tau);
      for (std::size_t i = 0; i < seeds.size(); i += stride) stray[q] = std::max(stray[q], distance(mids[q].at[i], lerp(a.at[i], b.at[i], w)));
    });
    std::vector<std::size_t> order(open.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return stray[x] > stray[y]; });
    std::vector<std::list<Knot>::iterator> next;
    for (std::size_t q : order) {
      if (stray[q] <= knot_tol || knots.size() >= kMaxKnots) break;
      if (stride > 1) place(mids[q], &open[q]->at, 1);
      auto mid = knots.insert(std::next(open[q]), std::move(mids[q]));
      next.push_back(open[q]), next.push_back(mid);
    }
    open = std::move(next);
  }
  const std::size_t K = knots.size();
  fronts.curves.reserve(K);
  std::vector<double> taus;
  std::vector<Vec2> points(seeds.size() * K);  // seed i's point at knot j: points[i * K + j]
  {
    std::size_t j = 0;
    for (Knot& k : knots) {
      fronts.curves.push_back(std::move(k.curves));
      taus.push_back(k.tau);
      for (std::size_t i = 0; i < seeds.size(); ++i) points[i * K + j] = k.at[i];
      ++j;
    }
    knots.clear();
  }
  const double curve_seconds = timer.lap();

  // Every track's point at every knot: its head and tail, and the point of each level curve
  // where ψ equals its value.
  auto ends = [&](double c, Seed::Kind kind, Vec2 exact, Vec2* pts) {
    pts[0] = head_of(c, kind, exact);
    pts[K - 1] = tail_of(c, kind, exact);
    for (std::size_t j = 1; j + 1 < K; ++j) pts[j] = fronts.at(j, c, pts[j - 1]);
  };

  // Refinement, gap by gap. The gaps at the corners are bounded by the corner itself, a fixed
  // point of the superpolygon.
  std::vector<std::vector<double>> added(seeds.size() + 1);
  parallel_for(seeds.size() + 1, 16, [&](std::size_t k) {
    // Gap k: between seed k - 1 (or the corner before) and seed k (or the corner after).
    const bool left_corner = k == 0 || seeds[k - 1].fixed, right_corner = k == seeds.size() || seeds[k].fixed;
    // A corner gap spans ψ from the corner's own value (the chains' first and last values of ψ
    // for x and y; a pinch's ψ) to its neighbour's.
    const double ca = k == 0 ? values_o.front() : seeds[k - 1].c;
    const double cb = k == seeds.size() ? values_o.back() : seeds[k].c;
    const std::size_t segment = k == 0 ? 0 : fronts.segment_of(seeds[k - 1].c);
    if (!right_corner && fronts.segment_of(cb) != segment) return;  // a gap across a pinch
    const std::vector<Vec2> corner_a(left_corner ? K : 0, fronts.corner[segment]);
    const std::vector<Vec2> corner_b(right_corner ? K : 0, fronts.corner[std::min(segment + 1, segments)]);
    const Vec2* pa = left_corner ? corner_a.data() : &points[(k - 1) * K];
    const Vec2* pb = right_corner ? corner_b.data() : &points[k * K];
    double longest = 0;
    for (std::size_t j = 1; j + 1 < K; ++j) longest = std::max(longest, distance(pa[j], pb[j]));
    if (longest <= 2 * tol) return;  // a chord this short cannot stray from its curve by more
    std::size_t budget = 64;
    refine_gap(fronts, segment, ca, cb, pa, pb, K, tol, budget, added[k]);
  });

  std::vector<Seed> all;
  std::vector<std::vector<Vec2>> all_points;
  for (std::size_t k = 0; k <= seeds.size(); ++k) {
    for (double c : added[k]) {
      Seed s{Seed::Between, 0.0, {}};
      s.c = c;
      all.push_back(s);
      all_points.emplace_back(K);
      ends(c, Seed::Between, {}, all_points.back().data());
    }
    if (k < seeds.size()) {
      all.push_back(seeds[k]);
      all_points.emplace_back(points.begin() + std::ptrdiff_t(k * K), points.begin() + std::ptrdiff_t((k + 1) * K));
    }
  }
  points = std::vector<Vec2>();
  // The ends in the chains' order, exactly: rounding in the inverse maps must not swap two.
  {
    const std::size_t n = all.size();
    std::vector<double> o(n), i(n);
    std::vector<char> o_fixed(n), i_fixed(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Seed& s = all[k];
      o[k] = s.fixed ? s.fixed_outer : s.kind == Seed::Outer ? s.pos : thin_o.full_position(chain_position(along_o, values_o, s.c));
      i[k] = s.fixed ? s.fixed_inner : s.kind == Seed::Inner ? s.pos : thin_i.full_position(chain_position(along_i, values_i, s.c));
      o_fixed[k] = s.fixed || s.kind == Seed::Outer;
      i_fixed[k] = s.fixed || s.kind == Seed::Inner;
    }
    make_monotone(o, o_fixed);
    make_monotone(i, i_fixed);
    for (std::size_t k = 0; k < n; ++k) {
      if (all[k].fixed) continue;
      if (!o_fixed[k]) all_points[k].front() = po.point_at(o[k]);
      if (!i_fixed[k]) all_points[k].back() = pi.point_at(i[k]);
    }
  }
  timer.report("  harmonic part |O|=%zu |I|=%zu (meshed %zu, %zu): %zu vertices, %zu knots; mesh+solve %.1f ms, "
               "level curves %.1f ms, tracks (%zu added) %.1f ms\n",
               O.size(), I.size(), thin_o.points.size(), thin_i.points.size(), m.vertices.size(), K,
               1e3 * solve_seconds, 1e3 * curve_seconds, all.size() - seeds.size(), 1e3 * timer.lap());

  std::vector<Track> tracks;
  tracks.reserve(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (all[k].fixed) {
      tracks.push_back(Track::fixed(all[k].exact));
      continue;
    }
    Polyline spine;
    spine.pts = std::move(all_points[k]);
    spine.cum = taus;
    const Vec2 head = spine.pts.front(), tail = spine.pts.back();
    out.spines.push_back(std::move(spine));
    tracks.push_back(Track::make(head, tail, int(out.spines.size() - 1), 0.0, 1.0));
  }
  return tracks;
}

}  // namespace coremorph::detail
