#pragma once
// Vertex adjacency of a triangle list: each vertex's neighbours, sorted and without repeats.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// neighbours[v]: the vertices that share an edge with v in a face f for which keep(f) holds.
template <class Keep>
std::vector<std::vector<int>> vertex_neighbours(std::size_t vertex_count, const std::vector<Tri>& faces, Keep keep) {
  std::vector<std::vector<int>> adj(vertex_count);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!keep(f)) continue;
    for (int e = 0; e < 3; ++e) {
      const int a = faces[f][e], b = faces[f][(e + 1) % 3];
      adj[std::size_t(a)].push_back(b), adj[std::size_t(b)].push_back(a);
    }
  }
  for (auto& n : adj) std::sort(n.begin(), n.end()), n.erase(std::unique(n.begin(), n.end()), n.end());
  return adj;
}

inline std::vector<std::vector<int>> vertex_neighbours(std::size_t vertex_count, const std::vector<Tri>& faces) {
  return vertex_neighbours(vertex_count, faces, [](std::size_t) { return true; });
}

}  // namespace coremorph::detail
