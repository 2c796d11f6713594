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

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "detail/cgal_surface.hpp"
#include "detail/stage_timer.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Surface = SurfaceMesh;
using Domain = CGAL::Labeled_mesh_domain_3<K>;

// The labelled domain starts Mesh_3 from surface points found along random segments from the
// box's centre, which miss a shell lying apart (a second ball, a dot): none of it would be
// meshed. So each shell of both inputs adds starting points of its own, found as the domain finds
// its own: by bisecting the label along a short segment through a face, so that they are never
// input vertices (an inside test there retries its rays without end).
class SeededDomain : public Domain {
 public:
  using Domain::Domain;
  std::vector<std::pair<Point, Index>> seeds;

  struct Construct_initial_points {
    const SeededDomain& domain;
    template <class OutputIterator>
    OutputIterator operator()(OutputIterator pts, const int n = 12) const {
      for (const auto& s : domain.seeds) *pts++ = s;
      return domain.Domain::construct_initial_points_object()(pts, n);
    }
  };
  Construct_initial_points construct_initial_points_object() const { return {*this}; }
};

using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// Up to `per_shell` starting points on each connected shell of m: the label's change along the
// normal segment of half-length `reach` through a face centroid, for faces spread over the shell.
template <class Label>
void seed_shells(const TriangleMesh& m, const Label& label, double reach, std::size_t per_shell, SeededDomain& domain) {
  UnionFind shells(m.vertices.size());
  for (const Tri& t : m.faces) shells.join(t[0], t[1]), shells.join(t[1], t[2]);
  std::unordered_map<int, std::vector<std::size_t>> faces_of;
  for (std::size_t f = 0; f < m.faces.size(); ++f) faces_of[shells.find(m.faces[f][0])].push_back(f);
  const auto intersect = domain.construct_intersection_object();
  for (const auto& [root, faces] : faces_of) {
    const std::size_t step = std::max<std::size_t>(1, faces.size() / per_shell);
    for (std::size_t i = 0, found = 0; i < faces.size() && found < per_shell; i += step) {
      const Tri& t = m.faces[faces[i]];
      const Point p0(m.vertices[std::size_t(t[0])][0], m.vertices[std::size_t(t[0])][1], m.vertices[std::size_t(t[0])][2]);
      const Point p1(m.vertices[std::size_t(t[1])][0], m.vertices[std::size_t(t[1])][1], m.vertices[std::size_t(t[1])][2]);
      const Point p2(m.vertices[std::size_t(t[2])][0], m.vertices[std::size_t(t[2])][1], m.vertices[std::size_t(t[2])][2]);
      const K::Vector_3 n = CGAL::cross_product(p1 - p0, p2 - p0);
      const double len = std::sqrt(n.squared_length());
      if (!(len > 0)) continue;
      const Point c = CGAL::centroid(p0, p1, p2);
      const Point out = c + n * (reach / len), in = c - n * (reach / len);
      if (label(out) == label(in)) continue;
      const auto hit = intersect(K::Segment_3(out, in));
      if (std::get<2>(hit) == 0) continue;
      domain.seeds.emplace_back(std::get<0>(hit), std::get<1>(hit));
      ++found;
    }
  }
}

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
  SeededDomain domain(params::function = label, params::bounding_object = box, params::relative_error_bound = 1e-5);
  seed_shells(cp.A, label, size / 8, 8, domain);
  seed_shells(cp.B, label, size / 8, 8, domain);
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
