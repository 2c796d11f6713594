#pragma once
// Which of TetGen's tetrahedra fill a solid, and where the solid's faces are among them. A face
// of the solid can only be a face whose three corners are surface points, which are numbered
// first (below `surface`): only those are looked up, in one hash of the solid's faces.
#include <array>
#include <utility>
#include <vector>

#include "coremorph/types.hpp"
#include "detail/tet_mesher.hpp"

namespace coremorph::detail {

/// The tetrahedra inside the solid: TetGen fills a solid's cavities too. A tetrahedron that has
/// a face of the solid facing its own way is inside; so is everything reached from one through
/// its neighbours without crossing a face of the solid.
std::vector<std::array<int, 4>> inside_tets(const TetMesh& mesh, const std::vector<Tri>& faces, int surface);

/// Per face of the solid, the first tetrahedron that has it and the corner across from it;
/// (−1, −1) for a face none has.
std::vector<std::pair<int, int>> locate_faces(const std::vector<std::array<int, 4>>& tets, const std::vector<Tri>& faces,
                                              int surface);

}  // namespace coremorph::detail
