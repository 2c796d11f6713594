#pragma once
// CGAL's 2D Delaunay triangulation and 3D kd-tree behind point_queries.cpp, which validates, and
// the nearest sites of the 3D morph's projection partners.
#include <vector>

#include "coremorph/point_queries.hpp"

namespace coremorph::detail {

/// Finite Delaunay faces of finite, not all collinear points (indices, counter-clockwise).
std::vector<Tri> delaunay_faces(const std::vector<Vec2>& points);

/// k nearest sites (k ≤ #sites) of each finite query, nearest first.
Neighbours k_nearest(const std::vector<Vec3>& sites, const std::vector<Vec3>& queries, int k);

/// For each query point, the index of the nearest site (2D Delaunay nearest_vertex); sites
/// and queries finite. Queries near the one before them are found fastest.
std::vector<int> nearest_sites(const std::vector<Vec2>& sites, const std::vector<Vec2>& queries);

}  // namespace coremorph::detail
