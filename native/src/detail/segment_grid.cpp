#include "detail/segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coremorph::detail {

EdgeHit point_segment(Vec2 p, Vec2 a, Vec2 b, int edge) {
  Vec2 d = b - a;
  double len2 = dot(d, d);
  double u = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return {edge, u, distance(p, lerp(a, b, u))};
}

SegmentGrid::SegmentGrid(const std::vector<Vec2>& poly) : poly_(poly) {
  const std::size_t n = poly.size();
  lo_ = hi_ = poly.empty() ? Vec2{} : poly[0];
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    lo_ = {std::min(lo_.x, poly[i].x), std::min(lo_.y, poly[i].y)};
    hi_ = {std::max(hi_.x, poly[i].x), std::max(hi_.y, poly[i].y)};
    total += distance(poly[i], poly[(i + 1) % n]);
  }
  // About one edge per cell: the cell side is the mean edge length, bounded so that
  // the grid stays near n cells even for long thin shapes.
  double w = std::max(hi_.x - lo_.x, 1e-300), h = std::max(hi_.y - lo_.y, 1e-300);
  double mean = n ? total / double(n) : 1.0;
  cell_ = std::max({mean, std::sqrt(w * h / std::max<double>(n, 1)), std::max(w, h) / 4096.0});
  nx_ = std::max(1, int(std::ceil(w / cell_)));
  ny_ = std::max(1, int(std::ceil(h / cell_)));

  std::vector<std::int32_t> count(std::size_t(nx_) * ny_ + 1, 0);
  auto for_cells = [&](std::size_t i, auto&& fn) {
    Vec2 a = poly[i], b = poly[(i + 1) % n];
    int x0 = cell_x(std::min(a.x, b.x)), x1 = cell_x(std::max(a.x, b.x));
    int y0 = cell_y(std::min(a.y, b.y)), y1 = cell_y(std::max(a.y, b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) fn(std::size_t(y) * nx_ + x);
  };
  for (std::size_t i = 0; i < n; ++i) for_cells(i, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  start_ = count;
  items_.resize(count.back());
  for (std::size_t i = 0; i < n; ++i)
    for_cells(i, [&](std::size_t c) { items_[count[c]++] = std::int32_t(i); });
}

int SegmentGrid::cell_x(double x) const {
  return std::clamp(int(std::floor((x - lo_.x) / cell_)), 0, nx_ - 1);
}
int SegmentGrid::cell_y(double y) const {
  return std::clamp(int(std::floor((y - lo_.y) / cell_)), 0, ny_ - 1);
}

EdgeHit SegmentGrid::test_cells(Vec2 p, int x0, int y0, int x1, int y1, EdgeHit best) const {
  const std::size_t n = poly_.size();
  for (int y = std::max(y0, 0); y <= std::min(y1, ny_ - 1); ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, nx_ - 1); ++x) {
      std::size_t c = std::size_t(y) * nx_ + x;
      for (std::int32_t k = start_[c]; k < start_[c + 1]; ++k) {
        int e = items_[k];
        EdgeHit hit = point_segment(p, poly_[e], poly_[(e + 1) % n], e);
        if (best.edge < 0 || hit.dist < best.dist) best = hit;
      }
    }
  return best;
}

EdgeHit SegmentGrid::nearest_within(Vec2 p, double r) const {
  EdgeHit best = test_cells(p, cell_x(p.x - r), cell_y(p.y - r), cell_x(p.x + r), cell_y(p.y + r), {});
  if (best.edge >= 0 && best.dist > r) best.edge = -1;
  return best;
}

bool SegmentGrid::other_edge_within(Vec2 p, double r) const {
  const std::size_t n = poly_.size();
  auto at_p = [&](Vec2 q) { return q.x == p.x && q.y == p.y; };
  for (int y = cell_y(p.y - r); y <= cell_y(p.y + r); ++y)
    for (int x = cell_x(p.x - r); x <= cell_x(p.x + r); ++x) {
      const std::size_t c = std::size_t(y) * nx_ + x;
      for (std::int32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const int e = items_[k];
        const Vec2 a = poly_[e], b = poly_[(e + 1) % n];
        if (!at_p(a) && !at_p(b) && point_segment(p, a, b, e).dist <= r) return true;
      }
    }
  return false;
}

EdgeHit SegmentGrid::nearest(Vec2 p) const {
  if (poly_.empty()) return {};
  // Grow a square ring of cells until the best hit is closer than the ring's inner edge.
  int cx = cell_x(p.x), cy = cell_y(p.y);
  EdgeHit best;
  for (int ring = 0;; ++ring) {
    for (int y = cy - ring; y <= cy + ring; ++y) {
      bool edge_row = (y == cy - ring || y == cy + ring);
      for (int x = cx - ring; x <= cx + ring; x += edge_row ? 1 : 2 * std::max(ring, 1))
        best = test_cells(p, x, y, x, y, best);
    }
    double reach = ring * cell_;
    bool covered = cx - ring <= 0 && cy - ring <= 0 && cx + ring >= nx_ - 1 && cy + ring >= ny_ - 1;
    if ((best.edge >= 0 && best.dist <= reach) || covered) return best;
  }
}

double polygon_position(const SegmentGrid& grid, const std::vector<Vec2>& poly, Vec2 p, double tol) {
  EdgeHit hit = grid.nearest_within(p, tol);
  if (hit.edge < 0) hit = grid.nearest(p);
  const int n = int(poly.size());
  if (distance(p, poly[hit.edge]) <= tol) return hit.edge;
  if (distance(p, poly[(hit.edge + 1) % n]) <= tol) return (hit.edge + 1) % n;
  return hit.edge + std::clamp(hit.u, 0.0, std::nextafter(1.0, 0.0));
}

}  // namespace coremorph::detail
