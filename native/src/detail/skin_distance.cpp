// Fast marching on triangle soups (Kimmel & Sethian's scheme, with the unfolded virtual source).
// Our own rather than CGAL's heat method: that one badly underestimates distances where tiny
// faces (corefinement's, along the chains) meet large ones, since its time step is one mean
// edge length squared; fast marching is exact on planar patches whatever the face sizes.
#include "detail/skin_distance.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace coremorph::detail {
namespace {

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

// The distance at C from a planar front that has distance dx at X and dy at Y, if the front
// reaches C across the edge XY; +∞ otherwise.
double across(const Vec3& X, const Vec3& Y, const Vec3& C, double dx, double dy) {
  const double e = dist(X, Y);
  if (!(e > 0) || std::abs(dx - dy) > e) return INFINITY;
  // C in the plane of the triangle: X at the origin, Y on the positive first axis.
  const double ux[3] = {(Y[0] - X[0]) / e, (Y[1] - X[1]) / e, (Y[2] - X[2]) / e};
  const double w[3] = {C[0] - X[0], C[1] - X[1], C[2] - X[2]};
  const double cx = w[0] * ux[0] + w[1] * ux[1] + w[2] * ux[2];
  const double cy = std::sqrt(std::max(0.0, w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - cx * cx));
  if (!(cy > 0)) return INFINITY;
  // The virtual source, on the far side of XY from C.
  const double sx = (dx * dx - dy * dy + e * e) / (2 * e);
  const double sy = -std::sqrt(std::max(0.0, dx * dx - sx * sx));
  const double lambda = -sy / (cy - sy);  // where S→C crosses the line of XY
  const double x = sx + lambda * (cx - sx);
  if (!(x >= 0 && x <= e)) return INFINITY;
  const double d = std::hypot(cx - sx, cy - sy);
  return d >= std::max(dx, dy) ? d : INFINITY;
}

}  // namespace

std::vector<double> geodesic_distances(const std::vector<Vec3>& p, const std::vector<Tri>& faces, const std::vector<char>& source) {
  const std::size_t n = p.size();
  std::vector<std::vector<int>> around(n);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int v : faces[f]) around[std::size_t(v)].push_back(int(f));
  std::vector<double> d(n, INFINITY);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (source[i]) d[i] = 0, queue.push({0.0, int(i)});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (done[std::size_t(v)] || dv > d[std::size_t(v)]) continue;
    done[std::size_t(v)] = 1;
    for (int f : around[std::size_t(v)]) {
      const Tri& t = faces[std::size_t(f)];
      for (int c : t) {
        if (c == v || done[std::size_t(c)]) continue;
        int w = t[0] + t[1] + t[2] - v - c;  // the face's third corner
        double best = dv + dist(p[std::size_t(v)], p[std::size_t(c)]);
        if (done[std::size_t(w)]) best = std::min(best, across(p[std::size_t(v)], p[std::size_t(w)], p[std::size_t(c)], dv, d[std::size_t(w)]));
        if (best < d[std::size_t(c)]) d[std::size_t(c)] = best, queue.push({best, c});
      }
    }
  }
  return d;
}

}  // namespace coremorph::detail
