#pragma once
// Uniform grid over the edges of a closed polygon: nearest-edge queries in expected O(1).
#include <cstdint>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

struct EdgeHit {
  int edge = -1;          ///< edge i joins vertex i and i+1 (cyclically); -1: nothing found
  double u = 0;           ///< parameter along the edge in [0,1]
  double dist = 0;        ///< distance from the query point
};

/// Nearest point of segment (a, b) to p, as a hit on edge `edge`.
EdgeHit point_segment(Vec2 p, Vec2 a, Vec2 b, int edge = -1);

class SegmentGrid {
 public:
  explicit SegmentGrid(const std::vector<Vec2>& closed_polygon);

  /// Nearest edge within radius r of p (edge = -1 when none).
  EdgeHit nearest_within(Vec2 p, double r) const;
  /// Nearest edge overall.
  EdgeHit nearest(Vec2 p) const;
  /// Whether an edge with neither end at p comes within r of p.
  bool other_edge_within(Vec2 p, double r) const;

 private:
  EdgeHit test_cells(Vec2 p, int x0, int y0, int x1, int y1, EdgeHit best) const;
  int cell_x(double x) const;
  int cell_y(double y) const;

  const std::vector<Vec2>& poly_;
  Vec2 lo_, hi_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::int32_t> start_;  ///< CSR: cell c holds items[start_[c] .. start_[c+1])
  std::vector<std::int32_t> items_;
};

/// Position along a closed polygon as edge index + parameter, in [0, n).
/// A point within tol of a vertex snaps to that vertex (an integer position).
double polygon_position(const SegmentGrid& grid, const std::vector<Vec2>& poly, Vec2 p,
                        double tol);

}  // namespace coremorph::detail
