#pragma once
// A tetrahedral mesh of A∪B whose faces follow both surfaces (CGAL Mesh_3), for harmonic
// growth in 3D. Only plain arrays cross this header.
#include <array>
#include <memory>
#include <vector>

#include "detail/mesh_cgal.hpp"

namespace coremorph::detail {

/// Tetrahedron labels: which of the two solids it lies in.
enum SolidLabel : signed char { kSourceOnly = 1, kTargetOnly = 2, kCore = 3 };

/// The two input surfaces as the mesher saw them, with their search trees, for later queries.
class SolidSurfaces {
 public:
  virtual ~SolidSurfaces() = default;
  /// The closest points on A's surface (which = 0) or B's (1). Safe from several threads.
  virtual std::vector<Vec3> closest(int which, const std::vector<Vec3>& queries) const = 0;
};

struct SolidMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;  ///< positively oriented
  std::vector<SolidLabel> label;         ///< per tetrahedron
  std::shared_ptr<const SolidSurfaces> surfaces;
};

/// Tetrahedralises A∪B of a pair, labelled by solid: facets and tetrahedra no larger
/// than `size`, facets within size/25 of the surfaces. Throws std::runtime_error if CGAL gives
/// no tetrahedra.
SolidMesh tetrahedralise_union(const PreparedPair& cp, double size);

}  // namespace coremorph::detail
