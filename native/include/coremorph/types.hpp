#pragma once
// The types every public header shares (as manifold's common.h): 2D points (vec2.hpp), 3D
// points, triangles and triangle meshes.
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

}  // namespace coremorph
