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
  /// exact = false: the best rotation alone (for many approximate pairs).
  SphereWarp(const std::vector<Vec3>& from, const std::vector<Vec3>& to, bool exact = true);
  Vec3 operator()(const Vec3& x) const;

 private:
  std::array<double, 9> R_{};
  std::vector<Vec3> centres_, weights_;
  double width_ = 1;
};

/// B in A's connectivity, for a correspondence morph of two similar closed genus-0 meshes.
struct SimilarRemesh {
  std::vector<Vec3> vertices;  ///< one per vertex of A, on B's surface, in B's coordinates
  bool by_landmarks = false;   ///< false: the spheres were aligned by principal axes
  int flipped = 0;             ///< triangles folded by the two sphere maps together
  double distortion = 0;       ///< the worse of the two maps' worst |ln area ratio|
};

/// Maps A and B onto the sphere (sphere_map), aligns the spheres, and locates every vertex
/// of A on B there. With landmarks (the same number, ≥ 3, on each), they are matched exactly
/// (SphereWarp); without (both empty), B is first aligned to A in space by the principal axes
/// (the sign choice that puts A's vertices nearest B's surface), and the spheres by the best
/// rotation of points of A to their nearest points of B. Throws InputError as sphere_map
/// does (naming the mesh by name_a or name_b), and for unequal or too few landmarks.
SimilarRemesh remesh_similar(const TriangleMesh& A, const TriangleMesh& B, const std::vector<Vec3>& landmarks_a,
                             const std::vector<Vec3>& landmarks_b, const std::string& name_a = "A",
                             const std::string& name_b = "B");

}  // namespace coremorph
