// Mesh queries for measurement and tests, and the benchmark baseline: thin wrappers over the
// CGAL steps of detail/mesh_cgal, validating first where CGAL needs a closed mesh.
#include "coremorph/mesh_queries.hpp"

#include <string>
#include <vector>

#include "coremorph/testing.hpp"
#include "detail/mesh_cgal.hpp"
#include "detail/winding_number.hpp"

namespace coremorph {

std::vector<Vec3> closest_points(const TriangleMesh& mesh, const std::vector<Vec3>& queries) {
  return detail::closest_points(mesh, queries);
}

std::vector<MeshPoint> closest_on_surface(const TriangleMesh& mesh, const std::vector<Vec3>& queries) {
  return detail::closest_on_triangles(mesh, queries);
}

std::size_t self_intersecting_pairs(const TriangleMesh& mesh) { return detail::self_intersecting_pairs(mesh); }

std::size_t soup_crossing_faces(const TriangleMesh& soup) { return detail::soup_crossing_faces(soup); }

std::vector<double> winding_numbers(const TriangleMesh& soup, const std::vector<Vec3>& queries) {
  return detail::winding_numbers(soup, queries);
}

std::vector<char> points_inside(const TriangleMesh& mesh, const std::vector<Vec3>& queries) {
  std::vector<std::string> repairs;
  return detail::points_inside(detail::prepared_mesh(mesh, "mesh", 0.0, repairs), queries);
}

namespace testing {

double boolean_operations_seconds(const TriangleMesh& A, const TriangleMesh& B) {
  std::vector<std::string> repairs;
  return detail::boolean_operations_seconds(detail::prepared_mesh(A, "source", 0.0, repairs),
                                            detail::prepared_mesh(B, "target", 0.0, repairs));
}

}  // namespace testing
}  // namespace coremorph
