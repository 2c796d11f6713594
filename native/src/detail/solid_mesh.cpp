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
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "detail/stage_timer.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Surface = CGAL::Surface_mesh<Point>;
using Domain = CGAL::Labeled_mesh_domain_3<K>;

// The labelled domain starts Mesh_3 from surface points found along random segments from the
// box's centre, which miss a shell that lies apart (a second ball, a dot): nothing of it would be
// meshed. So every shell of both inputs gives a few of its own vertices as starting points too.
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

Surface to_surface(const TriangleMesh& m) {
  std::vector<Point> pts;
  for (const Vec3& v : m.vertices) pts.emplace_back(v[0], v[1], v[2]);
  std::vector<std::vector<std::size_t>> polys;
  for (const Tri& f : m.faces) polys.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  Surface out;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, polys, out);
  return out;
}

// Up to eight vertices of each shell (off the chains), each with the patch its faces lie on: the
// labels on its two sides, outside the other mesh (outside | own only), inside it (other only |
// both) or shared (outside | both), lower first as the domain orders them.
void seed_shells(const TriangleMesh& m, const std::vector<FaceSide>& side, const std::vector<char>& chain, int own,
                 int other, SeededDomain& domain) {
  UnionFind shells(m.vertices.size());
  std::vector<int> patch(m.vertices.size(), -1);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Tri& t = m.faces[f];
    shells.join(t[0], t[1]), shells.join(t[1], t[2]);
    for (int v : t) patch[std::size_t(v)] = side[f] == kOutside ? 0 : side[f] == kInside ? 1 : 2;
  }
  std::unordered_map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (patch[v] >= 0 && !chain[v]) members[shells.find(int(v))].push_back(int(v));
  for (const auto& [root, vs] : members)
    for (std::size_t k = 0; k < std::min<std::size_t>(8, vs.size()); ++k) {
      const int v = vs[k * vs.size() / std::min<std::size_t>(8, vs.size())];
      const int which = patch[std::size_t(v)];
      const Domain::Surface_patch_index pair = which == 0 ? Domain::Surface_patch_index(0, own)
                                               : which == 1 ? Domain::Surface_patch_index(other, 3)
                                                            : Domain::Surface_patch_index(0, 3);
      const Vec3& p = m.vertices[std::size_t(v)];
      domain.seeds.emplace_back(Point(p[0], p[1], p[2]), domain.index_from_surface_patch_index(pair));
    }
}

}  // namespace

SolidMesh tetrahedralise_union(const CorefinedPair& cp, double size) {
  StageTimer timer;
  const Surface a = to_surface(cp.A), b = to_surface(cp.B);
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
  seed_shells(cp.A, cp.side_a, cp.chain_a, 1, 2, domain);
  seed_shells(cp.B, cp.side_b, cp.chain_b, 2, 1, domain);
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
