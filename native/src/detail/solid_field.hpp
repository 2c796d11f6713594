#pragma once
// The tetrahedral meshes of the parts and their harmonic fields, for harmonic growth in 3D.
//
// Each part (solid_parts.hpp) is tetrahedralised on its own, its boundary faces kept as they are
// (tet_mesher.hpp). Its field u is harmonic inside (the linear finite elements' own stiffness:
// next to the constrained faces the mesh is not Delaunay, and holding the negative weights at a
// floor, for the discrete maximum principle, bent every level surface by a tenth of the part's
// thickness; the few interior values it lets stray past 0 or 1 make bubbles inside the solid,
// never shown) and takes the part's boundary values on its surface:
// 0 on C_in, the normalised skin distance on C_out. An island (no C_in) starts at its innermost
// vertex, a cavity (no C_out) ends there. An interior edge whose two ends carry one boundary
// value would keep that value all along (a sliver that never moves), so it is split first.
// Fields are kept as logits (sublevel_area.hpp).
#include <array>
#include <vector>

#include "detail/solid_parts.hpp"
#include "detail/tet_mesher.hpp"

namespace coremorph::detail {

struct SolidMesh {
  std::vector<Vec3> points;              ///< SolidParts::points, then each part's interior points
  std::vector<std::array<int, 4>> tets;  ///< positively oriented
  std::vector<int> part_of;              ///< per tetrahedron
  std::vector<std::vector<int>> part_tets;
  std::vector<double> logit;             ///< per point: its part's field (0 on shared points)
  struct SkinFace {
    int tet, corner;  ///< the skin face is the face of `tet` opposite `corner`
    int source;       ///< its face of the corefined input (SolidPart::source)
  };
  std::vector<SkinFace> skin;
  std::vector<char> seeded;  ///< per part: grows from or shrinks to a seed
  int fanned = 0;            ///< slivers TetGen could not mesh, filled by a fan from their centroid
};

/// ∇u in tetrahedron t (u, not its logit); zero for a flat tetrahedron.
Vec3 field_gradient(const SolidMesh& mesh, const std::array<int, 4>& t);

/// Meshes every part, with interior points on a lattice of the given spacing (none if 0), and
/// solves its field. The skins are measured (measure_skins) while TetGen meshes, which does not
/// need them. Parts are meshed and solved side by side; the result does not depend on the
/// thread count. Throws InputError if a part larger than a sliver cannot be meshed.
SolidMesh mesh_parts(SolidParts& parts, double spacing, const TetMeshOptions& options = {});

}  // namespace coremorph::detail
