// Fast marching on a planar triangle mesh (Kimmel and Sethian's update): our own, as it is a few
// lines on meshes we already hold, where a library would want its own mesh type.
#include "detail/marching_distance.hpp"

#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace coremorph::detail {
namespace {

// The distance at v from a straight front that passed a at da and b at db, if that front
// reaches v through the segment ab (else infinity).
double through_edge(Vec2 v, Vec2 a, double da, Vec2 b, double db) {
  const Vec2 e = b - a;
  const double c = std::sqrt(dot(e, e));
  if (!(c > 0)) return INFINITY;
  const double alpha = (db - da) / c;
  if (!(std::abs(alpha) < 1)) return INFINITY;
  const Vec2 t{e.x / c, e.y / c}, side{-t.y, t.x};
  const double beta = std::sqrt(1 - alpha * alpha) * (dot(side, v - a) >= 0 ? 1.0 : -1.0);
  const Vec2 n{alpha * t.x + beta * side.x, alpha * t.y + beta * side.y};  // the front's direction
  // Back from v along −n to the line ab: the crossing must lie on the segment.
  const double denom = cross(n, e);
  if (denom == 0) return INFINITY;
  const double s = cross(n, v - a) / denom;
  if (!(s >= 0 && s <= 1)) return INFINITY;
  return da + dot(n, v - a);
}

}  // namespace

std::vector<double> marching_distances(const std::vector<Vec2>& points, const std::vector<std::array<int, 3>>& triangles,
                                       const std::vector<char>& source) {
  const std::size_t n = points.size();
  std::vector<int> first(n + 1, 0), around(3 * triangles.size());  // triangles at each vertex
  for (const auto& tri : triangles)
    for (int v : tri) ++first[std::size_t(v) + 1];
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (int v : triangles[t]) around[std::size_t(fill[std::size_t(v)]++)] = int(t);
  }
  std::vector<double> d(n, INFINITY);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (source[i]) d[i] = 0, queue.push({0.0, int(i)});
  auto offer = [&](int v, double value) {
    if (value < d[std::size_t(v)]) d[std::size_t(v)] = value, queue.push({value, v});
  };
  while (!queue.empty()) {
    const auto [dist, i] = queue.top();
    queue.pop();
    if (done[std::size_t(i)] || dist > d[std::size_t(i)]) continue;
    done[std::size_t(i)] = 1;
    // Update the other corners of i's triangles: along the edge from i, and through the edge
    // from i to a corner already done.
    for (int k = first[std::size_t(i)]; k < first[std::size_t(i) + 1]; ++k) {
      const auto& tri = triangles[std::size_t(around[std::size_t(k)])];
      for (int v : tri) {
        if (v == i || done[std::size_t(v)]) continue;
        const Vec2 p = points[std::size_t(v)];
        const Vec2 e = p - points[std::size_t(i)];
        offer(v, dist + std::sqrt(dot(e, e)));  // not hypot: this loop is hot, and no coordinate overflows
        for (int w : tri)
          if (w != i && w != v && done[std::size_t(w)])
            offer(v, through_edge(p, points[std::size_t(i)], dist, points[std::size_t(w)], d[std::size_t(w)]));
      }
    }
  }
  return d;
}

}  // namespace coremorph::detail
