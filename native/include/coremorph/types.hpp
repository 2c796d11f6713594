#pragma once
// The types every public header shares (as manifold's common.h): 2D points (vec2.hpp), 3D
// points, triangles, triangle meshes and points on them.
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph {

using Vec3 = std::array<double, 3>;
using Tri = std::array<int, 3>;

/// vertices: #V×3 positions; faces: #F×3 vertex indices (counter-clockwise seen from outside).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
};

/// A point on a triangle mesh: its triangle and barycentric coordinates.
struct MeshPoint {
  int tri = -1;
  std::array<double, 3> bary{};
};

}  // namespace coremorph
