#pragma once
// A quality triangulation of one part of the 2D morph (harmonic growing, issue 7): the disk
// bounded by its outer chain O and inner chain I, which meet at the intersection vertices.
#include <array>
#include <stdexcept>
#include <vector>

#include "coremorph/vec2.hpp"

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
/// O, I: chains from x to y (both ends shared). Throws std::runtime_error if the chains do not
/// bound a disk CGAL can mesh (the caller then falls back to another method).
/// Throws ChainsCross when the chains cross or touch beyond their shared vertices (thinned
/// chains can; so can chains that rounding made cross): such a part is not meshed.
PartMesh mesh_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I);

struct ChainsCross : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace coremorph::detail
