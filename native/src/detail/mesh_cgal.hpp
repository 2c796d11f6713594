#pragma once
// The CGAL-backed steps of the 3D morph. Only plain arrays cross this header.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coremorph/mesh_morph.hpp"

namespace coremorph::detail {

/// Validates a mesh before any CGAL algorithm sees it, applies the safe repairs (consistent,
/// outward orientation) and optionally remeshes. Throws InputError naming `which`.
/// Guards: finite coordinates, index range and non-degenerate faces guard the soup-to-mesh
/// conversion; closed + manifold + oriented guard Polygon_mesh_processing's preconditions
/// (does_self_intersect, is_outward_oriented, corefine); no self-intersection guards corefine.
TriangleMesh prepared_mesh(const TriangleMesh& in, const std::string& which, double edge_length,
                           std::vector<std::string>& repairs);

/// Side of a corefined face relative to the other mesh.
enum FaceSide : signed char { kInside = -1, kShared = 0, kOutside = 1 };

/// Two validated (and repaired, or remeshed) meshes.
struct PreparedPair {
  TriangleMesh A, B;
  std::vector<int> origin_a, origin_b;  ///< per face: the input face it lies in (-1 if remeshed)
};

/// Validates and repairs A and B as prepared_mesh does, on two threads; a source error first.
PreparedPair prepare_pair(const TriangleMesh& A, const TriangleMesh& B, double edge_length,
                          std::vector<std::string>& repairs);

struct CorefinedPair : PreparedPair {  // A and B corefined: chains are edges of both
  std::vector<char> chain_a, chain_b;  ///< per vertex: lies on an intersection edge
  std::vector<FaceSide> side_a, side_b;  ///< per face: inside / outside the other mesh
  std::vector<int> patch_a, patch_b;     ///< per face: surface patch between chains
};

/// Validates and repairs A and B (as prepare_pair does), corefines them and classifies every
/// face. progress gets [0,1].
CorefinedPair prepare_and_corefine(const TriangleMesh& A, const TriangleMesh& B, double edge_length,
                                   std::vector<std::string>& repairs, const std::function<void(double)>& progress);

/// Closest points on a triangle soup for each query (AABB tree; degenerate faces skipped).
std::vector<Vec3> closest_points(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// Closest points on a triangle soup, as triangle and barycentric coordinates: an AABB tree
/// built once (degenerate faces skipped), then const queries from any thread. Throws
/// InputError for a soup without a usable face.
class SurfaceLocator {
 public:
  explicit SurfaceLocator(const TriangleMesh& mesh);
  ~SurfaceLocator();
  MeshPoint closest(const Vec3& query) const;
  Vec3 closest_point(const Vec3& query) const;  ///< the point itself, as CGAL's tree gives it

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// SurfaceLocator::closest for each query.
std::vector<MeshPoint> closest_on_triangles(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// See coremorph::points_inside (the mesh must be closed and prepared).
std::vector<char> points_inside(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// See coremorph::soup_crossing_faces.
std::size_t soup_crossing_faces(const TriangleMesh& soup);

/// See coremorph::self_intersecting_pairs.
std::size_t self_intersecting_pairs(const TriangleMesh& mesh);

/// Seconds CGAL's corefine_and_compute_boolean_operations takes on A and B (union,
/// intersection, A−B, B−A), excluding the conversion to CGAL meshes: the benchmark baseline.
double boolean_operations_seconds(const TriangleMesh& A, const TriangleMesh& B);

}  // namespace coremorph::detail
