#pragma once
// Queries on point sets and pixel masks that the Python layer needs inside Blender, where
// scipy is not available: Delaunay triangles, k nearest neighbours, nearest set pixels.
#include <cstdint>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph {

/// The Delaunay triangles of 2D points: #T×3 indices into `points`, counter-clockwise, each
/// starting at its smallest index, sorted. Points are inserted in their order, so cocircular
/// points give the same triangles in every run. A repeated point is used once (its first
/// index). Throws InputError for fewer than 3 points, a non-finite point, or points on a line.
std::vector<Tri> delaunay_triangles(const std::vector<Vec2>& points);

/// The k nearest sites of each query: #Q×k indices and Euclidean distances, row-major,
/// nearest first (equal distances in index order). Throws InputError for no sites, k < 1,
/// k > #sites or a non-finite point.
struct Neighbours {
  int k = 0;
  std::vector<int> index;
  std::vector<double> distance;
};
Neighbours nearest_neighbours(const std::vector<Vec3>& sites, const std::vector<Vec3>& queries, int k);

/// For each pixel of a height×width mask (row-major, non-zero = set), the flat index of the
/// nearest set pixel by exact Euclidean distance (equal distances resolved the same way in
/// every run); set pixels map to themselves. Throws InputError when no pixel is set or the sizes disagree.
std::vector<std::int64_t> nearest_set_pixels(const std::vector<std::uint8_t>& mask, int width, int height);

}  // namespace coremorph
