#pragma once
// Queries on triangle meshes, for measuring morphs (coremorph.measure) and for tests.
#include <cstddef>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph {

/// Closest point on a triangle soup's surface for each query: #Q×3 in, #Q×3 out. Degenerate
/// faces are skipped.
std::vector<Vec3> closest_points(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// Closest point on a triangle soup's surface for each query, as its face and barycentric
/// coordinates (#Q each). Degenerate faces are skipped; throws InputError if every face is.
std::vector<MeshPoint> closest_on_surface(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// For each query point: strictly inside the closed mesh (Side_of_triangle_mesh). The mesh
/// must be closed; throws InputError otherwise.
std::vector<char> points_inside(const TriangleMesh& mesh, const std::vector<Vec3>& queries);

/// Pairs of faces that intersect, counting neither faces that share a vertex nor collapsed
/// (zero-area) faces. The faces must form a combinatorial 2-manifold; positions may fold.
std::size_t self_intersecting_pairs(const TriangleMesh& mesh);

/// The same for a triangle soup (a morph's frame, whose neighbouring faces may share positions
/// but not indices): vertices at identical positions are welded first, then faces that share a
/// welded vertex or collapse are left out. Returns the number of faces in some crossing pair.
std::size_t soup_crossing_faces(const TriangleMesh& soup);

/// The generalised winding number of the soup's surface at each query (solid angles over 4π):
/// about 1 inside a closed outward surface, 0 outside, whatever the triangles' shapes.
std::vector<double> winding_numbers(const TriangleMesh& soup, const std::vector<Vec3>& queries);

}  // namespace coremorph
