#pragma once
// A triangle soup as a CGAL Surface_mesh, for the CGAL translation units (mesh_cgal.cpp,
// solid_parts.cpp). The soup must be a valid polygon mesh (validated, or built by CGAL).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include "detail/cgal_box_ids.hpp"  // corefinement's boxes numbered in a fixed order

#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

using SurfaceMesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

inline SurfaceMesh surface_mesh_of(const TriangleMesh& m) {
  using Point = SurfaceMesh::Point;
  std::vector<Point> pts;
  pts.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) pts.emplace_back(v[0], v[1], v[2]);
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(m.faces.size());
  for (const Tri& f : m.faces) polys.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  SurfaceMesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, polys, mesh);
  return mesh;
}

}  // namespace coremorph::detail
