#pragma once
// Reading triangle meshes from files (our own readers: every error names the file and line).
#include <string>

#include "coremorph/types.hpp"

namespace coremorph {

/// Reads OFF, OBJ, PLY (ascii and binary) or STL (ascii and binary) as a triangle soup;
/// polygons are fan-triangulated. Throws InputError naming the file, what is wrong and where.
TriangleMesh read_mesh(const std::string& path);

}  // namespace coremorph
