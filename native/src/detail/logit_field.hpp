#pragma once
// Harmonic fields on a graph with Dirichlet values in [0, 1], kept as logits (see
// sublevel_area.hpp for why): the 2D region growth and the 3D harmonic growth solve them alike.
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

/// The harmonic u with u = value[i] where that is in [0, 1] (NaN elsewhere), as logit(u): two
/// solves, for u and for 1 − u, with one factorisation, so that u within 1e-12 of 0 or of 1
/// keeps its digits. Boundary vertices get their logit (∓kLogitBound at 0 and 1); an unknown
/// the solve cannot fix, 0.
std::vector<double> harmonic_logits(const std::vector<double>& value, const std::vector<WeightedEdge>& edges);

/// The vertex without a value that is farthest (along edges, by their weights as lengths) from
/// every vertex with one; -1 if every vertex has a value.
int farthest_unvalued(const std::vector<double>& value, const std::vector<WeightedEdge>& lengths);

}  // namespace coremorph::detail
