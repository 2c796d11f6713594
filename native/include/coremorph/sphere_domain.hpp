#pragma once
// The sphere domain of closed genus-0 meshes (report app. D): a conformal map onto the unit
// sphere, centred so that no region shrinks to a point, and landmark-aligned correspondences
// between meshes through it.
#include <array>
#include <string>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph {

/// The genus of a closed, connected, edge-manifold triangle mesh (from V − E + F = 2 − 2g).
/// Throws InputError naming `which` and the problem: an open mesh (its border edges), an edge
/// with more than two triangles, or several pieces.
int closed_genus(const TriangleMesh& mesh, const std::string& which);

struct SphereMap {
  std::vector<Vec3> points;   ///< per vertex, on the unit sphere
  int flipped = 0;            ///< triangles whose orientation the map reverses
  double worst_area_distortion = 0;  ///< max over triangles of |ln(area share on the sphere / on the mesh)|
  int iterations = 0;         ///< flow steps taken
};

/// Conformalized mean curvature flow (Kazhdan, Solomon and Ben-Chen 2012) onto the unit
/// sphere, then a Möbius normalisation that puts the area-weighted centre of the mapped mesh
/// at the sphere's centre (so thin parts are not squeezed to a point). Throws InputError
/// unless the mesh is closed and of genus 0 (naming its genus), or for non-finite points.
SphereMap sphere_map(const TriangleMesh& mesh, const std::string& which);

/// For each query point on the unit sphere, the point of the mapped mesh (a SphereMap's
/// points on the mesh's faces) there: triangle and barycentric coordinates.
std::vector<MeshPoint> locate_on_sphere(const std::vector<Vec3>& mapped, const std::vector<Tri>& faces,
                                        const std::vector<Vec3>& queries);

/// A smooth map of the sphere that takes each of `from` (unit vectors) exactly onto `to`: the
/// best rotation, then a Gaussian radial-basis displacement, renormalised. from and to: the
/// same number (≥ 3) of points, not all on one great circle.
class SphereWarp {
 public:
  SphereWarp(const std::vector<Vec3>& from, const std::vector<Vec3>& to);
  Vec3 operator()(const Vec3& x) const;

 private:
  std::array<double, 9> R_{};
  std::vector<Vec3> centres_, weights_;
  double width_ = 1;
};

}  // namespace coremorph
