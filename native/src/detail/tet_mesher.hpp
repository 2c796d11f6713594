#pragma once
// Tetrahedral meshes of solids bounded by closed triangle surfaces, whose boundary faces are the
// surface's own triangles, unchanged (TetGen's constrained Delaunay with no boundary Steiner
// points). Only plain arrays cross this header; TetGen stays in tet_mesher.cpp.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

struct TetMesh {
  std::vector<Vec3> points;              ///< the surface's points first, in order, then interior ones
  std::vector<std::array<int, 4>> tets;  ///< positively oriented
  /// Per tetrahedron, the tetrahedron across the face opposite each corner; −1 on the hull.
  std::vector<std::array<int, 4>> neighbours;
};

struct TetMeshOptions {
  /// Radius-edge ratio bound of the interior refinement (TetGen -q); 0: no refinement.
  double radius_edge = 0;
  /// Points to add inside the solid (those outside it are dropped). TetGen's refinement adds
  /// none where they would crowd a face it may not split, so a solid bounded by large faces
  /// would have no interior points at all without them.
  std::vector<Vec3> interior;
};

/// A TetGen child that has sent its result but may still be ending (freeing a copy of the
/// host's address space takes a while): it is waited for when this is reset or destroyed, so
/// that the caller can work meanwhile.
class TetGenChild {
 public:
  TetGenChild() = default;
  TetGenChild(const TetGenChild&) = delete;
  TetGenChild& operator=(const TetGenChild&) = delete;
  ~TetGenChild() { reset(); }
  void reset(int pid = -1);

 private:
  int pid_ = -1;
};

/// Thrown when TetGen cannot mesh a surface; what() names TetGen's reason.
struct TetMeshFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Tetrahedralises the solid bounded by the closed, oriented, non-self-intersecting surface
/// (points: #P×3, faces: #F×3). Every face is a face of exactly one tetrahedron; points may be
/// unused by the surface but are kept. Interior points keep a distance from the surface (they
/// are not checked). Throws TetMeshFailed when TetGen gives up (for example on a surface that
/// intersects itself after rounding), also after a second try without refinement. With
/// `ending`, a child that succeeded is left to it to wait for.
TetMesh tetrahedralise_surface(const std::vector<Vec3>& points, const std::vector<Tri>& faces,
                               const TetMeshOptions& options = {}, TetGenChild* ending = nullptr);

}  // namespace coremorph::detail
