#pragma once
// Reading triangle meshes from files (our own readers: every error names the file and line).
#include <array>
#include <string>
#include <vector>

#include "coremorph/types.hpp"
#include "coremorph/vec2.hpp"

namespace coremorph {

/// Reads OFF, OBJ, PLY (ascii and binary) or STL (ascii and binary) as a triangle soup;
/// polygons are fan-triangulated. Throws InputError naming the file, what is wrong and where.
TriangleMesh read_mesh(const std::string& path);

/// A textured OBJ: triangles (polygons fan-triangulated), a UV per triangle corner (empty when
/// any corner has none), and the names after `mtllib`.
struct TexturedMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
  std::vector<std::array<Vec2, 3>> corner_uvs;
  std::vector<std::string> material_libraries;
};

/// Reads an OBJ with its texture coordinates. Throws InputError naming the file, what is
/// wrong and the line.
TexturedMesh read_textured_obj(const std::string& path);

}  // namespace coremorph
