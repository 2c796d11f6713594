#include "detail/logit_field.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <utility>

#include "detail/graph_distance.hpp"

namespace coremorph::detail {

HarmonicSystem::HarmonicSystem(const std::vector<double>& value, const std::vector<WeightedEdge>& edges)
    : unknown(value.size(), -1), value_(value) {
  int n = 0;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (std::isnan(value[i])) unknown[i] = n++;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * edges.size());
  rhs_u = Eigen::VectorXd::Zero(n), rhs_w = Eigen::VectorXd::Zero(n);
  for (const WeightedEdge& e : edges)
    for (auto [x, y] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
      const int i = unknown[std::size_t(x)];
      if (i < 0) continue;
      entries.emplace_back(i, i, e.w);
      const int j = unknown[std::size_t(y)];
      if (j >= 0) entries.emplace_back(i, j, -e.w);
      else rhs_u[i] += e.w * value[std::size_t(y)], rhs_w[i] += e.w * (1 - value[std::size_t(y)]);
    }
  laplacian.resize(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
}

std::vector<double> HarmonicSystem::logits(const Eigen::VectorXd& u, const Eigen::VectorXd& w, double bound) const {
  std::vector<double> out(value_.size(), 0.0);
  for (std::size_t i = 0; i < value_.size(); ++i) {
    const double v = value_[i];
    if (unknown[i] < 0) {
      out[i] = v <= 0.0 ? -kLogitBound : v >= 1.0 ? kLogitBound : logit(v);
    } else {
      const double a = u[unknown[i]], b = w[unknown[i]];
      out[i] = std::isfinite(a) && std::isfinite(b) ? std::clamp(std::log(std::max(a, 1e-300)) - std::log(std::max(b, 1e-300)), -bound, bound)
                                                    : 0.0;
    }
  }
  return out;
}

std::vector<double> harmonic_logits(const std::vector<double>& value, const std::vector<WeightedEdge>& edges) {
  const HarmonicSystem system(value, edges);
  const int n = system.size();
  if (n == 0) return system.logits({}, {}, kLogitBound);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(system.laplacian);
  const bool ok = ldlt.info() == Eigen::Success;
  const Eigen::VectorXd u = ok ? Eigen::VectorXd(ldlt.solve(system.rhs_u)) : Eigen::VectorXd::Constant(n, 0.5);
  const Eigen::VectorXd w = ok ? Eigen::VectorXd(ldlt.solve(system.rhs_w)) : Eigen::VectorXd::Constant(n, 0.5);
  return system.logits(u, w, kLogitBound);
}

int farthest_unvalued(const std::vector<double>& value, const std::vector<WeightedEdge>& lengths) {
  const std::size_t count = value.size();
  std::vector<char> valued(count);
  for (std::size_t i = 0; i < count; ++i) valued[i] = !std::isnan(value[i]);
  const std::vector<double> dist = graph_distances(count, lengths, valued);
  int best = -1;
  for (std::size_t i = 0; i < count; ++i)
    if (std::isnan(value[i]) && (best < 0 || dist[i] > dist[std::size_t(best)])) best = int(i);
  return best;
}

}  // namespace coremorph::detail
