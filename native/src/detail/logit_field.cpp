#include "detail/logit_field.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <functional>
#include <queue>
#include <utility>

namespace coremorph::detail {

std::vector<double> harmonic_logits(const std::vector<double>& value, const std::vector<WeightedEdge>& edges) {
  const std::size_t count = value.size();
  std::vector<int> unknown(count, -1);
  int n = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (std::isnan(value[i])) unknown[i] = n++;
  std::vector<double> out(count, 0.0);
  for (std::size_t i = 0; i < count; ++i)
    if (unknown[i] < 0) out[i] = value[i] == 0.0 ? -kLogitBound : value[i] == 1.0 ? kLogitBound : logit(value[i]);
  if (n == 0) return out;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * edges.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n), rhs_w = Eigen::VectorXd::Zero(n);
  for (const WeightedEdge& e : edges)
    for (auto [x, y] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
      const int i = unknown[std::size_t(x)];
      if (i < 0) continue;
      entries.emplace_back(i, i, e.w);
      const int j = unknown[std::size_t(y)];
      if (j >= 0) entries.emplace_back(i, j, -e.w);
      else rhs[i] += e.w * value[std::size_t(y)], rhs_w[i] += e.w * (1 - value[std::size_t(y)]);
    }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(L);
  const bool ok = ldlt.info() == Eigen::Success;
  const Eigen::VectorXd x = ok ? Eigen::VectorXd(ldlt.solve(rhs)) : Eigen::VectorXd::Constant(n, 0.5);
  const Eigen::VectorXd y = ok ? Eigen::VectorXd(ldlt.solve(rhs_w)) : Eigen::VectorXd::Constant(n, 0.5);
  for (std::size_t i = 0; i < count; ++i)
    if (unknown[i] >= 0) {
      const double u = x[unknown[i]], w = y[unknown[i]];
      out[i] = std::isfinite(u) && std::isfinite(w)
                   ? std::clamp(std::log(std::max(u, 1e-300)) - std::log(std::max(w, 1e-300)), -kLogitBound, kLogitBound)
                   : 0.0;
    }
  return out;
}

int farthest_unvalued(const std::vector<double>& value, const std::vector<WeightedEdge>& lengths) {
  const std::size_t count = value.size();
  std::vector<std::vector<std::pair<int, double>>> adj(count);
  for (const WeightedEdge& e : lengths)
    adj[std::size_t(e.a)].push_back({e.b, e.w}), adj[std::size_t(e.b)].push_back({e.a, e.w});
  std::vector<double> dist(count, INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isnan(value[i])) dist[i] = 0, queue.push({0.0, int(i)});
  while (!queue.empty()) {
    auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[std::size_t(i)]) continue;
    for (auto [j, w] : adj[std::size_t(i)])
      if (d + w < dist[std::size_t(j)]) dist[std::size_t(j)] = d + w, queue.push({d + w, j});
  }
  int best = -1;
  for (std::size_t i = 0; i < count; ++i)
    if (std::isnan(value[i]) && (best < 0 || dist[i] > dist[std::size_t(best)])) best = int(i);
  return best;
}

}  // namespace coremorph::detail
