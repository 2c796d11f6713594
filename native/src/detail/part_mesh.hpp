#pragma once
// A quality triangulation of one part of the 2D morph (harmonic growing): the disk
// bounded by its outer chain O and inner chain I, which meet at the intersection vertices.
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"
#include "detail/part_not_meshed.hpp"

namespace coremorph::detail {

enum class BoundaryRole : signed char { Interior = 0, Outer = 1, Inner = 2, Corner = 3 };

struct PartMesh {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise, inside the part only
  std::vector<BoundaryRole> role;
  /// Boundary vertices: arc length along O (Outer, Corner) and along I (Inner, Corner) from x.
  std::vector<double> outer_pos, inner_pos;
  /// Mesh vertex of O[k] and of I[k] (the chains' own vertices are all in the mesh).
  std::vector<int> outer_vertex, inner_vertex;
};

/// Constrained Delaunay triangulation of the part O ∪ reverse(I), refined by CGAL's
/// Delaunay_mesher_2 to a minimum angle near 20.7°; triangles with all three vertices on one
/// chain (ears, where u would be constant) get a centroid.
/// O, I: chains from x to y (both ends shared). Throws PartNotMeshed, with its reason, if the
/// chains do not bound a disk that CGAL can mesh in double precision within its point budget
/// (the caller then falls back to another method): zero area, a sliver, a feature below 1e-10
/// of the part's size, or chains that cross or touch beyond their shared vertices (thinned
/// chains can; so can chains that rounding made cross).
PartMesh mesh_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I);

}  // namespace coremorph::detail
