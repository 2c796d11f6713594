#pragma once
// Holes in open scans: the boundary loops of a face, which of them are holes, and which
// points of the image plane fall into one.
#include <vector>

#include "coremorph/face_composite.hpp"

namespace coremorph::detail {

struct BoundaryLoop {
  std::vector<int> vertices;  ///< in the order the boundary half-edges run
  std::vector<Vec2> uvs;      ///< each vertex's UV in the triangle of its outgoing edge (empty without UVs)
  double length = 0;          ///< in 3D
};

/// The boundary loops of a triangle mesh, walked along the half-edges that no other triangle
/// shares. At a vertex where two loops touch, each walk takes the first free edge on.
std::vector<BoundaryLoop> boundary_loops(const FaceScan& scan);

/// The holes of an open scan: every boundary loop but the longest, which is the face border.
std::vector<BoundaryLoop> hole_loops(const FaceScan& scan);

/// For each point, whether it lies inside any of the polygons (each by the even-odd rule).
std::vector<char> inside_any(const std::vector<Vec2>& points, const std::vector<std::vector<Vec2>>& polygons);

}  // namespace coremorph::detail
