// The harmonic field of one part (harmonic_field.hpp): cotangent Laplacian and sparse
// Cholesky for u, with the complement solved alongside so that u keeps its digits near 1; the
// area below a level measured as the region growth measures it (sublevel_area.hpp).
#include "detail/harmonic_field.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "detail/stage_timer.hpp"

namespace coremorph::detail {

namespace {

// The unknowns and u's boundary values: 1 on O, 0 on I, ½ at the corners; -1 for a boundary
// vertex in `unknown`, else its unknown's index. Returns how many there are.
int boundary_values(const PartMesh& m, std::vector<double>& u, std::vector<int>& unknown) {
  const std::size_t V = m.vertices.size();
  u.assign(V, 0.0);
  unknown.assign(V, -1);
  int n = 0;
  for (std::size_t v = 0; v < V; ++v) {
    switch (m.role[v]) {
      case BoundaryRole::Outer: u[v] = 1.0; break;
      case BoundaryRole::Inner: u[v] = 0.0; break;
      case BoundaryRole::Corner: u[v] = 0.5; break;
      case BoundaryRole::Interior: unknown[v] = n++; break;
    }
  }
  return n;
}

// Cotangent weights: w_ij = (cot α + cot β) / 2 over the triangles at edge ij. Two right-hand
// sides: u, and its complement 1 - u (1 on I, 0 on O). Then u at the unknowns.
void solve_interior(const PartMesh& m, const std::vector<int>& unknown, int n, std::vector<double>& u) {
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
        else rhs(unknown[p], 0) += w * u[q], rhs(unknown[p], 1) += w * (1.0 - u[q]);
      }
    }
  if (n == 0) return;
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
  for (std::size_t v = 0; v < u.size(); ++v)
    if (unknown[v] >= 0) {
      const double value = x(unknown[v], 0), complement = x(unknown[v], 1);
      u[v] = std::clamp(complement < value ? 1.0 - complement : value, 0.0, 1.0);
    }
}

// ∇u on each triangle (u is linear there).
std::vector<Vec2> gradients(const PartMesh& m, const std::vector<double>& u) {
  std::vector<Vec2> grad(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    Vec2 p0 = m.vertices[tri[0]], p1 = m.vertices[tri[1]], p2 = m.vertices[tri[2]];
    double area2 = cross(p1 - p0, p2 - p0);
    Vec2 g{0, 0};
    if (area2 != 0)
      for (int k = 0; k < 3; ++k) {
        Vec2 e = m.vertices[tri[(k + 2) % 3]] - m.vertices[tri[(k + 1) % 3]];  // opposite edge
        g = g + (u[tri[k]] / area2) * Vec2{-e.y, e.x};
      }
    grad[t] = g;
  }
  return grad;
}

}  // namespace

HarmonicField solve_harmonic(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  HarmonicField f;
  StageTimer timer;
  f.mesh = mesh_part(O, I);
  timer.report("  part mesh %.1f ms\n", 1e3 * timer.lap());
  std::vector<int> unknown;
  const int n = boundary_values(f.mesh, f.u, unknown);
  solve_interior(f.mesh, unknown, n, f.u);
  f.grad = gradients(f.mesh, f.u);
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
// A level of u three ways, without a round trip through the logit for u and 1 − u.
Level level_of_u(double u) { return {logit(u), u, 1.0 - u}; }
}  // namespace

AreaShares::AreaShares(const HarmonicField& f) {
  std::vector<Level> levels(f.u.size());
  for (std::size_t v = 0; v < f.u.size(); ++v) levels[v] = level_of_u(f.u[v]);
  tri_.reserve(f.mesh.triangles.size());
  for (const auto& t : f.mesh.triangles) {
    const Vec2 a = f.mesh.vertices[std::size_t(t[0])], b = f.mesh.vertices[std::size_t(t[1])], c = f.mesh.vertices[std::size_t(t[2])];
    std::array<Level, 3> l{levels[std::size_t(t[0])], levels[std::size_t(t[1])], levels[std::size_t(t[2])]};
    std::sort(l.begin(), l.end(), [](const Level& x, const Level& y) { return x.u < y.u; });
    tri_.push_back({TriangleLevels(l), 0.5 * std::abs(cross(b - a, c - a))});
  }
  std::sort(tri_.begin(), tri_.end(), [](const Corners& x, const Corners& y) { return x.at.at[2].u < y.at.at[2].u; });
  whole_.assign(tri_.size() + 1, 0.0);
  for (std::size_t k = 0; k < tri_.size(); ++k) whole_[k + 1] = whole_[k] + tri_[k].area;
}

double AreaShares::below(double level) const {
  const double total = whole_.back();
  if (!(total > 0)) return std::clamp(level, 0.0, 1.0);
  // Wholly below: u2 ≤ level. Partly: the others with u0 < level.
  const std::size_t k = std::size_t(std::upper_bound(tri_.begin(), tri_.end(), level,
                                                     [](double l, const Corners& t) { return l < t.at.at[2].u; }) - tri_.begin());
  const Level s = level_of_u(level);
  double below = whole_[k];
  for (std::size_t i = k; i < tri_.size(); ++i)
    if (tri_[i].at.at[0].u < level) below += tri_[i].area * SublevelArea::simplex_share_below(tri_[i].at, s);
  return std::clamp(below / total, 0.0, 1.0);
}

double area_share_below(const HarmonicField& f, double level) { return AreaShares(f).below(level); }

}  // namespace coremorph::detail
