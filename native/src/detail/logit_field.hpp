#pragma once
// Harmonic fields on a graph with Dirichlet values in [0, 1], kept as logits (see
// sublevel_area.hpp for why): the 2D region growth and the 3D harmonic growth solve them alike.
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <vector>

namespace coremorph::detail {

constexpr double kLogitBound = 36.0;  // the boundary values: logit of about 2e-16 and 1 − 2e-16
inline double logit(double u) { return std::clamp(std::log(u) - std::log1p(-u), -kLogitBound, kLogitBound); }

/// An edge of the graph with its weight (≥ 0; duplicates add up).
struct WeightedEdge {
  int a, b;
  double w;
};

/// The Dirichlet problem for u with u = value[i] where that is in [0, 1] (NaN elsewhere): the
/// unknowns numbered in vertex order, the weighted Laplacian over them, and right-hand sides for
/// u and for 1 − u. Solvers differ by dimension (a direct one in 2D, iterations in 3D).
struct HarmonicSystem {
  HarmonicSystem(const std::vector<double>& value, const std::vector<WeightedEdge>& edges);
  int size() const { return int(rhs_u.size()); }
  /// Per vertex: the boundary's logit (∓kLogitBound at 0 and 1), and for each unknown
  /// log u − log(1 − u) from the solutions u and w = 1 − u, clamped to ±bound (0 if not finite).
  std::vector<double> logits(const Eigen::VectorXd& u, const Eigen::VectorXd& w, double bound) const;

  std::vector<int> unknown;  ///< per vertex: its unknown's index, −1 on the boundary
  Eigen::SparseMatrix<double> laplacian;
  Eigen::VectorXd rhs_u, rhs_w;

 private:
  const std::vector<double>& value_;
};

/// The harmonic u with u = value[i] where that is in [0, 1] (NaN elsewhere), as logit(u): two
/// solves, for u and for 1 − u, with one factorisation, so that u within 1e-12 of 0 or of 1
/// keeps its digits. Boundary vertices get their logit (∓kLogitBound at 0 and 1); an unknown
/// the solve cannot fix, 0.
std::vector<double> harmonic_logits(const std::vector<double>& value, const std::vector<WeightedEdge>& edges);

/// The vertex without a value that is farthest (along edges, by their weights as lengths) from
/// every vertex with one; -1 if every vertex has a value.
int farthest_unvalued(const std::vector<double>& value, const std::vector<WeightedEdge>& lengths);

}  // namespace coremorph::detail
