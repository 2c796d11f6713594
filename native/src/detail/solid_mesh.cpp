// CGAL Mesh_3 on A∪B as a labelled domain: a point's label is 1 in A only, 2 in B only, 3 in
// both, 0 outside, from inside tests on the corefined surfaces. Not a polyhedral complex of
// the corefined patches: its feature protection asserts (or crashes) on the needle faces that
// corefinement makes where the surfaces meet symmetrically, and a labelled domain has no
// preconditions on the surfaces. The price is that creases (the chains, sharp input edges) are
// not protected: the mesh follows them within its facet distance.
#include "detail/solid_mesh.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "detail/cgal_surface.hpp"
#include "detail/stage_timer.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Surface = SurfaceMesh;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;


}  // namespace

SolidMesh tetrahedralise_union(const CorefinedPair& cp, double size) {
  StageTimer timer;
  const Surface a = surface_mesh_of(cp.A), b = surface_mesh_of(cp.B);
  const CGAL::Side_of_triangle_mesh<Surface, K> in_a(a), in_b(b);
  std::size_t calls = 0;
  CGAL::Bbox_3 box;
  for (const TriangleMesh* m : {&cp.A, &cp.B})
    for (const Vec3& p : m->vertices) box += CGAL::Bbox_3(p[0], p[1], p[2], p[0], p[1], p[2]);
  // A margin, so that the box's own faces never touch the solids.
  const double margin = 0.05 * std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                         CGAL::square(box.zmax() - box.zmin()));
  box = CGAL::Bbox_3(box.xmin() - margin, box.ymin() - margin, box.zmin() - margin, box.xmax() + margin,
                     box.ymax() + margin, box.zmax() + margin);
  auto label = [&](const Point& p) {
    ++calls;
    return int(in_a(p) == CGAL::ON_BOUNDED_SIDE) + 2 * int(in_b(p) == CGAL::ON_BOUNDED_SIDE);
  };
  namespace params = CGAL::parameters;
  Domain domain(params::function = label, params::bounding_object = box, params::relative_error_bound = 1e-5);
  Criteria criteria(params::facet_angle = 25, params::facet_size = size, params::facet_distance = size / 25,
                    params::cell_radius_edge_ratio = 3, params::cell_size = size);
  const double t_setup = timer.lap();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  timer.report("  Mesh_3 set-up %.3f s, meshing %.3f s, %zu inside tests\n", t_setup, timer.lap(), calls);

  SolidMesh out;
  std::unordered_map<Tr::Vertex_handle, int> index;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    const int label = c3t3.subdomain_index(c);
    if (label < 1 || label > 3) continue;
    std::array<int, 4> tet{};
    for (int k = 0; k < 4; ++k) {
      auto v = c->vertex(k);
      auto [it, fresh] = index.emplace(v, int(out.points.size()));
      if (fresh) {
        const auto& p = v->point().point();
        out.points.push_back({p.x(), p.y(), p.z()});
      }
      tet[std::size_t(k)] = it->second;
    }
    out.tets.push_back(tet);
    out.label.push_back(SolidLabel(label));
  }
  if (out.tets.empty()) throw std::runtime_error("harmonic growing: CGAL Mesh_3 gave no tetrahedra for A∪B");
  return out;
}

}  // namespace coremorph::detail
