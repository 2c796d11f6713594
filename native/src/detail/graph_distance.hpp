#pragma once
// Distances on a weighted graph from a set of source vertices, by Dijkstra's algorithm: the sum
// of edge lengths along the best path, or any other key that never falls along a path.
#include <cmath>
#include <functional>
#include <queue>
#include <type_traits>
#include <utility>
#include <vector>

#include "detail/logit_field.hpp"

namespace coremorph::detail {

/// Per vertex the least key of a path from a source (0 at the sources, infinity where no path
/// reaches): `step(key, edge_weight, to)` is the key of a path extended over an edge to `to`,
/// never below `key`. The default step sums the weights (shortest paths).
template <class Step = std::nullptr_t>
std::vector<double> graph_distances(std::size_t count, const std::vector<WeightedEdge>& edges,
                                    const std::vector<char>& source, Step step = nullptr) {
  std::vector<int> first(count + 1, 0);  // the edges at each vertex, in one array
  for (const WeightedEdge& e : edges) ++first[std::size_t(e.a) + 1], ++first[std::size_t(e.b) + 1];
  for (std::size_t i = 0; i < count; ++i) first[i + 1] += first[i];
  const std::size_t slots = std::size_t(first[count]);  // adj(std::size_t(first[count])) would declare a function
  std::vector<std::pair<int, double>> adj(slots);
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (const WeightedEdge& e : edges)
      adj[std::size_t(fill[std::size_t(e.a)]++)] = {e.b, e.w}, adj[std::size_t(fill[std::size_t(e.b)]++)] = {e.a, e.w};
  }
  std::vector<double> key(count, INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < count; ++i)
    if (source[i]) key[i] = 0, queue.push({0.0, int(i)});
  while (!queue.empty()) {
    auto [d, i] = queue.top();
    queue.pop();
    if (d > key[std::size_t(i)]) continue;
    for (int k = first[std::size_t(i)]; k < first[std::size_t(i) + 1]; ++k) {
      const auto [j, w] = adj[std::size_t(k)];
      double next;
      if constexpr (std::is_same_v<Step, std::nullptr_t>) next = d + w;
      else next = step(d, w, j);
      if (next < key[std::size_t(j)]) key[std::size_t(j)] = next, queue.push({next, j});
    }
  }
  return key;
}

}  // namespace coremorph::detail
