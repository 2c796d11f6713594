#pragma once
// The PLY reader (ascii, binary little and big endian): the header names elements and their
// properties; only vertex x, y, z and the face index list are kept, every other element and
// property is skipped.
#include <string>

#include "coremorph/types.hpp"
#include "detail/mesh_text.hpp"

namespace coremorph::detail {

/// The PLY file's text as a triangle soup (faces fan-triangulated); throws through `fail`.
TriangleMesh read_ply(const std::string& text, const Failure& fail);

}  // namespace coremorph::detail
