// CGAL steps of the 3D morph: repair (orientation, shells, remeshing) after the soup checks
// of mesh_validation, corefinement with chain tracking, side classification (by winding
// numbers, winding_number.cpp), closest points and the mesh checks of mesh_queries. This is
// the one CGAL-heavy translation unit of the 3D morph.
//
// With NDEBUG, CGAL does not check its preconditions, so these checks (check_soup, then the
// rest of mesh_validation in prepare) guard every call:
//   polygon_soup_to_polygon_mesh  valid indices, no degenerate faces, no boundary or
//                                 non-manifold edges or vertices, orientable (oriented here)
//   does_self_intersect, isotropic_remeshing, is_outward_oriented, does_bound_a_volume
//                                 a closed 2-manifold triangle mesh (the above)
//   corefine                      both closed, outward, not self-intersecting, also after
//                                 remeshing (checked again then); coordinates within 1e100
//                                 so that interval filters do not overflow
//   connected_components, AABB trees, winding numbers
//                                 any triangle mesh (after corefine)
// 2D: polygon_core.cpp's intersect() needs simple polygons, checked by check_simple on the
// polygons actually passed (after resampling). Part meshes (part_mesh.cpp) use exact predicates
// and tolerate crossing constraints; a part CGAL cannot mesh falls back to Projection.
#include "detail/mesh_cgal.hpp"

#include "detail/cgal_compat.hpp"
#include "detail/cgal_surface.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/mesh_validation.hpp"
#include "detail/parallel.hpp"
#include "detail/point_hash.hpp"
#include "detail/stage_timer.hpp"
#include "detail/winding_number.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <exception>
#include <memory>
#include <limits>

#include <cmath>
#include <numeric>
#include <unordered_map>
#include <sstream>

#include "coremorph/errors.hpp"

namespace coremorph::detail {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using face_descriptor = boost::graph_traits<Mesh>::face_descriptor;
using edge_descriptor = boost::graph_traits<Mesh>::edge_descriptor;

Mesh to_mesh(const TriangleMesh& m) { return surface_mesh_of(m); }

TriangleMesh to_soup(const Mesh& mesh) {
  TriangleMesh out;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (auto v : mesh.vertices()) {
    index[v.idx()] = int(out.vertices.size());
    const Point& p = mesh.point(v);
    out.vertices.push_back({p.x(), p.y(), p.z()});
  }
  for (auto f : mesh.faces()) {
    Tri t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) t[std::min(k++, 2)] = index[v.idx()];
    out.faces.push_back(t);
  }
  return out;
}

// Each mesh's "f:origin" face property names the input face a face lies in. Corefinement
// splits faces; their pieces inherit it. CGAL copies the visitor: it holds the two meshes'
// property handles, which stay valid while the meshes live.
constexpr const char* kOrigin = "f:origin";
using OriginMap = Mesh::Property_map<face_descriptor, int>;

OriginMap origin_map(Mesh& m) { return m.add_property_map<face_descriptor, int>(kOrigin, -1).first; }

struct CorefineVisitor : PMP::Corefinement::Default_visitor<Mesh> {
  CorefineVisitor(Mesh& a, Mesh& b) : mesh_a(&a), origin_a(origin_map(a)), origin_b(origin_map(b)) {}
  const std::function<void(double)>* progress = nullptr;
  mutable std::size_t faces_total = 1, faces_done = 0;
  const Mesh* mesh_a;
  OriginMap origin_a, origin_b;
  int splitting = -1;  // the origin of the face being split
  OriginMap& origins(const Mesh& tm) { return &tm == mesh_a ? origin_a : origin_b; }
  void before_subface_creations(face_descriptor f, Mesh& tm) { splitting = origins(tm)[f]; }
  void after_subface_created(face_descriptor f, Mesh& tm) { origins(tm)[f] = splitting; }
  void report(double f) const {
    if (progress && *progress) (*progress)(std::clamp(f, 0.0, 1.0));
  }
  void progress_filtering_intersections(double d) const { report(0.1 + 0.4 * d); }
  void start_triangulating_faces(std::size_t n) const { faces_total = std::max<std::size_t>(n, 1), faces_done = 0; }
  void triangulating_faces_step() const {
    if (++faces_done % 256 == 0) report(0.5 + 0.4 * double(faces_done) / double(faces_total));
  }
  void end_triangulating_faces() const { report(0.9); }
};

std::vector<FaceSide> classify_faces(const Mesh& mesh, const Mesh::Property_map<edge_descriptor, bool>& ecm,
                                     const Mesh& other, std::vector<int>& patch) {
  auto fcc = const_cast<Mesh&>(mesh).add_property_map<face_descriptor, std::size_t>("f:cc", 0).first;
  std::size_t ncc = PMP::connected_components(mesh, fcc, CGAL::parameters::edge_is_constrained_map(ecm));
  // Inside or outside: the generalized winding number of `other` at a patch's centroid. Not
  // CGAL's Side_of_triangle_mesh, which shoots random rays until one is unambiguous: on the
  // needle triangles that corefinement makes at 1e-6 scale it never found one (fuzzing hung).
  std::vector<CornerTriangle> triangles;
  triangles.reserve(other.number_of_faces());
  for (auto f : other.faces()) {
    CornerTriangle t{};
    int j = 0;
    for (auto v : CGAL::vertices_around_face(other.halfedge(f), other)) {
      const Point& q = other.point(v);
      if (j < 9) t[j] = q.x(), t[j + 1] = q.y(), t[j + 2] = q.z();
      j += 3;
    }
    triangles.push_back(t);
  }
  // A patch on the other surface (coplanar overlap) is "shared": its centroid, rounded to
  // double, can fall a hair to either side, so it is caught by distance before the side test.
  // Every edge of a coplanar overlap is an intersection edge, so only faces whose three
  // vertices lie on chains need that test, and the distance tree is built on first need.
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<AabbTraits<K, Primitive>>;
  std::unique_ptr<Tree> tree;
  std::vector<char> on_chain(mesh.number_of_vertices(), 0);
  for (auto e : mesh.edges())
    if (ecm[e]) on_chain[mesh.source(mesh.halfedge(e)).idx()] = on_chain[mesh.target(mesh.halfedge(e)).idx()] = 1;
  CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(other);
  double diag = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                          CGAL::square(box.zmax() - box.zmin()));
  const double tol2 = CGAL::square(1e-10 * diag);
  auto on_other_surface = [&](face_descriptor f, const Point& p) {
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      if (!on_chain[v.idx()]) return false;
    if (!tree) {
      tree = std::make_unique<Tree>(faces(other).first, faces(other).second, other);
      tree->accelerate_distance_queries();
    }
    return tree->squared_distance(p) <= tol2;
  };
  // Each patch is judged at its largest face: the centroid of a sliver along a chain lies on
  // the other surface (or within rounding of it), whichever side the patch is on.
  std::vector<face_descriptor> judge(ncc);
  std::vector<double> judge_area(ncc, -1.0);
  for (auto f : mesh.faces()) {
    const double a = CGAL::to_double(PMP::face_area(f, mesh));
    if (a > judge_area[fcc[f]]) judge_area[fcc[f]] = a, judge[fcc[f]] = f;
  }
  std::vector<int> label(ncc, 2);
  for (std::size_t c = 0; c < ncc; ++c) {
    const face_descriptor f = judge[c];
    auto h = mesh.halfedge(f);
    const Point centroid = CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)), mesh.point(mesh.target(mesh.next(h))));
    label[c] = on_other_surface(f, centroid) ? kShared : std::abs(winding_number(triangles, {centroid.x(), centroid.y(), centroid.z()})) > 0.5 ? kInside : kOutside;
  }
  std::vector<FaceSide> out(mesh.number_of_faces());
  patch.assign(mesh.number_of_faces(), 0);
  std::size_t k = 0;
  for (auto f : mesh.faces()) {
    patch[k] = int(fcc[f]);
    out[k++] = FaceSide(label[fcc[f]]);
  }
  const_cast<Mesh&>(mesh).remove_property_map(fcc);
  return out;
}

Mesh prepare(const TriangleMesh& input, const std::string& which, double edge_length, std::vector<std::string>& repairs) {
  const TriangleMesh in = checked_soup(input, which, repairs);
  std::vector<Point> pts;
  for (const Vec3& v : in.vertices) pts.emplace_back(v[0], v[1], v[2]);
  std::vector<std::vector<std::size_t>> polys;
  for (const Tri& f : in.faces) polys.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});

  if (std::size_t bad = misoriented_edges(in)) {
    // Safe repair: flip faces until every edge is used once in each direction. It fails
    // (needs to split vertices) only on non-orientable input, which is refused.
    std::size_t n_before = pts.size();
    if (!PMP::orient_polygon_soup(pts, polys) || pts.size() != n_before)
      throw InputError(which + " mesh is not orientable: its faces cannot be oriented consistently");
    repairs.push_back(which + " mesh: made face orientation consistent (" + counted(bad, "edge") + " had clashing faces)");
  }
  if (std::size_t bad = nonmanifold_vertices(in))
    throw InputError(which + " mesh is not 2-manifold: " + counted(bad, "vertex") + " where faces meet in more than one fan");
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, mesh);

  if (PMP::does_self_intersect(mesh)) {
    std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
    PMP::self_intersections(mesh, std::back_inserter(pairs));
    throw InputError(which + " mesh self-intersects: " + counted(pairs.size(), "pair") +
                     " of faces intersect (repair it first, for example with a voxel remesh)");
  }
  // does_bound_a_volume is costly and only adds to is_outward_oriented for several shells.
  if (shell_count(in) > 1 && !PMP::does_bound_a_volume(mesh)) {
    PMP::orient_to_bound_a_volume(mesh);
    repairs.push_back(which + " mesh: reoriented its shells to bound a volume");
  }
  if (!PMP::is_outward_oriented(mesh)) {
    PMP::reverse_face_orientations(mesh);
    repairs.push_back(which + " mesh: flipped its faces to point outward");
  }
  // Faces were added in the soup's order, which is the input's (validation removes none).
  OriginMap origin = origin_map(mesh);
  for (auto f : mesh.faces()) origin[f] = edge_length > 0 ? -1 : int(f.idx());
  if (edge_length > 0) {
    PMP::isotropic_remeshing(faces(mesh), edge_length, mesh, CGAL::parameters::number_of_iterations(3));
    mesh.collect_garbage();
    // Remeshing a thin part coarsely can fold it through itself: corefine's precondition.
    if (PMP::does_self_intersect(mesh))
      throw InputError(which + " mesh self-intersects after remeshing at edge length " + std::to_string(edge_length) +
                       "; use a smaller edge length");
  }
  return mesh;
}
}  // namespace

TriangleMesh prepared_mesh(const TriangleMesh& in, const std::string& which, double edge_length,
                           std::vector<std::string>& repairs) {
  return to_soup(prepare(in, which, edge_length, repairs));
}

namespace {

// The inputs are validated side by side; a source error is reported first (item 0).
std::pair<Mesh, Mesh> prepare_both(const TriangleMesh& A, const TriangleMesh& B, double edge_length,
                                   std::vector<std::string>& repairs) {
  Mesh a, b;
  std::vector<std::string> repairs_b;
  parallel_for(2, 1, [&](std::size_t i) {
    if (i == 0) a = prepare(A, "source", edge_length, repairs);
    else b = prepare(B, "target", edge_length, repairs_b);
  });
  repairs.insert(repairs.end(), repairs_b.begin(), repairs_b.end());
  return {std::move(a), std::move(b)};
}

std::vector<int> origins(Mesh& m) {
  const OriginMap map = origin_map(m);
  std::vector<int> origin;
  origin.reserve(m.number_of_faces());
  for (auto f : m.faces()) origin.push_back(map[f]);
  return origin;
}

}  // namespace

PreparedPair prepare_pair(const TriangleMesh& A, const TriangleMesh& B, double edge_length,
                          std::vector<std::string>& repairs) {
  std::pair<Mesh, Mesh> both = prepare_both(A, B, edge_length, repairs);
  PreparedPair out;
  Mesh &a = both.first, &b = both.second;
  out.A = to_soup(a), out.B = to_soup(b);
  out.origin_a = origins(a), out.origin_b = origins(b);
  return out;
}

CorefinedPair prepare_and_corefine(const TriangleMesh& A, const TriangleMesh& B, double edge_length,
                                   std::vector<std::string>& repairs, const std::function<void(double)>& progress) {
  std::pair<Mesh, Mesh> both = prepare_both(A, B, edge_length, repairs);
  Mesh &a = both.first, &b = both.second;
  if (progress) progress(0.1);
  auto ecm_a = a.add_property_map<edge_descriptor, bool>("e:chain", false).first;
  auto ecm_b = b.add_property_map<edge_descriptor, bool>("e:chain", false).first;
  CorefineVisitor visitor(a, b);
  visitor.progress = &progress;
  // Preconditions (closed, manifold, outward, no self-intersection) hold: prepared_mesh.
  StageTimer timer;
  PMP::corefine(a, b, CGAL::parameters::edge_is_constrained_map(ecm_a).visitor(visitor),
                CGAL::parameters::edge_is_constrained_map(ecm_b));
  const double corefine_seconds = timer.lap();
  CorefinedPair out;
  // The two classifications only read the other mesh: side by side.
  parallel_for(2, 1, [&](std::size_t i) {
    if (i == 0) out.side_a = classify_faces(a, ecm_a, b, out.patch_a);
    else out.side_b = classify_faces(b, ecm_b, a, out.patch_b);
  });
  auto chains = [](const Mesh& m, const Mesh::Property_map<edge_descriptor, bool>& ecm) {
    std::vector<char> flag(m.number_of_vertices(), 0);
    for (auto e : m.edges())
      if (ecm[e]) flag[m.source(m.halfedge(e)).idx()] = flag[m.target(m.halfedge(e)).idx()] = 1;
    return flag;
  };
  out.chain_a = chains(a, ecm_a);
  out.chain_b = chains(b, ecm_b);
  out.A = to_soup(a);
  out.B = to_soup(b);
  out.origin_a = origins(a);
  out.origin_b = origins(b);
  timer.report("  corefine alone %.3f s, classify and copy %.3f s\n", corefine_seconds, timer.lap());
  if (progress) progress(1.0);
  return out;
}

// Closest-point queries per task on the pool's threads: each is a few microseconds.
constexpr std::size_t kQueriesPerTask = 2048;

struct SurfaceLocator::Impl {
  using Iterator = std::vector<K::Triangle_3>::const_iterator;
  using Tree = CGAL::AABB_tree<AabbTraits<K, AabbTrianglePrimitive<K, Iterator>>>;
  std::vector<K::Triangle_3> tris;
  std::vector<int> index;
  Tree tree;
};

SurfaceLocator::SurfaceLocator(const TriangleMesh& m) : impl_(std::make_unique<Impl>()) {
  for (std::size_t k = 0; k < m.faces.size(); ++k) {
    const Tri& f = m.faces[k];
    K::Triangle_3 t(Point(m.vertices[f[0]][0], m.vertices[f[0]][1], m.vertices[f[0]][2]),
                    Point(m.vertices[f[1]][0], m.vertices[f[1]][1], m.vertices[f[1]][2]),
                    Point(m.vertices[f[2]][0], m.vertices[f[2]][1], m.vertices[f[2]][2]));
    if (!t.is_degenerate()) impl_->tris.push_back(t), impl_->index.push_back(int(k));
  }
  if (impl_->tris.empty()) throw InputError("mesh has no non-degenerate faces");
  impl_->tree.insert(impl_->tris.cbegin(), impl_->tris.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

SurfaceLocator::~SurfaceLocator() = default;

Vec3 SurfaceLocator::closest_point(const Vec3& q) const {
  const Point p = impl_->tree.closest_point(Point(q[0], q[1], q[2]));
  return {p.x(), p.y(), p.z()};
}

MeshPoint SurfaceLocator::closest(const Vec3& q) const {
  auto [p, it] = impl_->tree.closest_point_and_primitive(Point(q[0], q[1], q[2]));
  const std::size_t k = std::size_t(it - impl_->tris.cbegin());
  const K::Triangle_3& t = impl_->tris[k];
  // Barycentric coordinates of p in t, from the normal equations of p − a = s·(b − a) + u·(c − a).
  const K::Vector_3 e1 = t[1] - t[0], e2 = t[2] - t[0], d = p - t[0];
  const double a11 = e1 * e1, a12 = e1 * e2, a22 = e2 * e2, b1 = d * e1, b2 = d * e2, det = a11 * a22 - a12 * a12;
  const double s = std::clamp((a22 * b1 - a12 * b2) / det, 0.0, 1.0), u = std::clamp((a11 * b2 - a12 * b1) / det, 0.0, 1.0 - s);
  return {impl_->index[k], {1.0 - s - u, s, u}};
}

// The tree and its search tree are built with the locator: queries only read them, so threads
// share them. A soup of triangles, so that folded or collapsed frames can be measured too.
std::vector<Vec3> closest_points(const TriangleMesh& m, const std::vector<Vec3>& queries) {
  const SurfaceLocator locator(m);
  std::vector<Vec3> out(queries.size());
  parallel_for(queries.size(), kQueriesPerTask, [&](std::size_t q) { out[q] = locator.closest_point(queries[q]); });
  return out;
}

std::vector<MeshPoint> closest_on_triangles(const TriangleMesh& m, const std::vector<Vec3>& queries) {
  const SurfaceLocator locator(m);
  std::vector<MeshPoint> out(queries.size());
  parallel_for(queries.size(), kQueriesPerTask, [&](std::size_t q) { out[q] = locator.closest(queries[q]); });
  return out;
}

std::vector<char> points_inside(const TriangleMesh& m, const std::vector<Vec3>& queries) {
  Mesh mesh = to_mesh(m);
  CGAL::Side_of_triangle_mesh<Mesh, K> side(mesh);
  std::vector<char> out;
  out.reserve(queries.size());
  for (const Vec3& q : queries) out.push_back(side(Point(q[0], q[1], q[2])) == CGAL::ON_BOUNDED_SIDE);
  return out;
}

std::size_t self_intersecting_pairs(const TriangleMesh& m) {
  Mesh mesh = to_mesh(m);
  std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  auto degenerate = [&](face_descriptor f) {
    auto h = mesh.halfedge(f);
    return CGAL::collinear(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)), mesh.point(mesh.target(mesh.next(h))));
  };
  auto share_vertex = [&](face_descriptor f, face_descriptor g) {
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      for (auto w : CGAL::vertices_around_face(mesh.halfedge(g), mesh))
        if (v == w) return true;
    return false;
  };
  std::size_t n = 0;
  for (auto [f, g] : pairs) n += !degenerate(f) && !degenerate(g) && !share_vertex(f, g);
  return n;
}

std::size_t soup_crossing_faces(const TriangleMesh& soup) {
  std::unordered_map<Vec3, int, ExactPointHash, ExactPointEqual> weld;
  std::vector<int> id(soup.vertices.size());
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) id[v] = weld.emplace(soup.vertices[v], int(weld.size())).first->second;
  std::vector<std::array<int, 3>> faces;
  std::vector<K::Triangle_3> tris;
  std::vector<CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>> boxes;
  for (const Tri& f : soup.faces) {
    const std::array<int, 3> w{id[std::size_t(f[0])], id[std::size_t(f[1])], id[std::size_t(f[2])]};
    auto p = [&](int k) { const Vec3& q = soup.vertices[std::size_t(f[std::size_t(k)])]; return Point(q[0], q[1], q[2]); };
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || CGAL::collinear(p(0), p(1), p(2))) continue;
    tris.emplace_back(p(0), p(1), p(2));
    faces.push_back(w);
    boxes.emplace_back(tris.back().bbox(), tris.size() - 1);
  }
  std::vector<char> crossing(tris.size(), 0);
  auto test = [&](const auto& a, const auto& b) {
    const std::size_t i = a.handle(), j = b.handle();
    for (int x : faces[i])
      for (int y : faces[j])
        if (x == y) return;  // neighbours: touching is not crossing
    if (CGAL::do_intersect(tris[i], tris[j])) crossing[i] = crossing[j] = 1;
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), test);
  return std::size_t(std::count(crossing.begin(), crossing.end(), 1));
}

double boolean_operations_seconds(const TriangleMesh& A, const TriangleMesh& B) {
  Mesh a = to_mesh(A), b = to_mesh(B);
  Mesh out_union, out_inter, out_ab, out_ba;
  std::array<CgalOptional<Mesh*>, 4> outputs;
  outputs[PMP::Corefinement::UNION] = &out_union;
  outputs[PMP::Corefinement::INTERSECTION] = &out_inter;
  outputs[PMP::Corefinement::TM1_MINUS_TM2] = &out_ab;
  outputs[PMP::Corefinement::TM2_MINUS_TM1] = &out_ba;
  StageTimer timer;
  PMP::corefine_and_compute_boolean_operations(a, b, outputs);
  return timer.lap();
}

}  // namespace coremorph::detail
