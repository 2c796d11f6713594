// CGAL Mesh_3 on A∪B as a labelled domain: a point's label is 1 in A only, 2 in B only, 3 in
// both, 0 outside, from inside tests on the corefined surfaces. Not a polyhedral complex of
// the corefined patches: its feature protection asserts (or crashes) on the needle faces that
// corefinement makes where the surfaces meet symmetrically, and a labelled domain has no
// preconditions on the surfaces. The price is that creases (the chains, sharp input edges) are
// not protected: the mesh follows them within its facet distance.
#include "detail/solid_mesh.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "detail/cgal_surface.hpp"
#include "detail/mesh_box.hpp"
#include "detail/parallel.hpp"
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

#ifdef CGAL_LINKED_WITH_TBB
using Concurrency = CGAL::Parallel_tag;
#else
using Concurrency = CGAL::Sequential_tag;
#endif
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Concurrency>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
using Inside = CGAL::Side_of_triangle_mesh<Surface, K>;
using Tree = Inside::AABB_tree;

// A point's label (1 A only, 2 B only, 3 both, 0 outside), with the labels of grid cells that no
// face of either surface crosses found once each: inside tests are most of Mesh_3's time, and
// most points it asks about (cell centres) lie in such cells. Safe to call from Mesh_3's
// threads: a cell's label is found at most a few times over, and always the same.
class SolidLabels {
 public:
  /// counting: keep the counts of calls and inside tests (for timing reports; shared counters
  /// would cost the threads on every call otherwise).
  SolidLabels(const Tree& a, const Tree& b, const CGAL::Bbox_3& box, double step, bool counting)
      : tree_a_(a), tree_b_(b), in_a_(a), in_b_(b), box_(box), counting_(counting) {
    const double extent = std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
    step_ = std::max(step, extent / 160);  // bounded memory for a small cell size
    for (int k = 0; k < 3; ++k) n_[std::size_t(k)] = std::max(1, int(std::ceil((box.max(k) - box.min(k)) / step_)));
    state_ = std::vector<std::atomic<signed char>>(std::size_t(n_[0]) * std::size_t(n_[1]) * std::size_t(n_[2]));
    for (auto& s : state_) s.store(kUnknown, std::memory_order_relaxed);
  }

  int operator()(const Point& p) const {
    if (counting_) calls_.fetch_add(1, std::memory_order_relaxed);
    std::size_t at = 0;
    int c[3];
    for (int k = 0; k < 3; ++k) {
      const double x = (p[k] - box_.min(k)) / step_;
      if (!(x >= 0 && x < n_[std::size_t(k)])) return exact(p);
      c[k] = int(x);
    }
    at = (std::size_t(c[2]) * std::size_t(n_[1]) + std::size_t(c[1])) * std::size_t(n_[0]) + std::size_t(c[0]);
    signed char s = state_[at].load(std::memory_order_relaxed);
    if (s == kUnknown) {
      // The cell's box, a little enlarged: if no face meets it, one label holds all through it.
      const double pad = 1e-9 * step_;
      double lo[3], hi[3];
      for (int k = 0; k < 3; ++k) lo[k] = box_.min(k) + c[k] * step_ - pad, hi[k] = lo[k] + step_ + 2 * pad;
      const CGAL::Bbox_3 cell(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
      s = tree_a_.do_intersect(cell) || tree_b_.do_intersect(cell)
              ? kCrossed
              : static_cast<signed char>(exact(Point(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]))));
      state_[at].store(s, std::memory_order_relaxed);
    }
    return s == kCrossed ? exact(p) : s;
  }

  std::size_t calls() const { return calls_; }
  std::size_t inside_tests() const { return tests_; }

 private:
  static constexpr signed char kUnknown = -2, kCrossed = -1;
  int exact(const Point& p) const {
    if (counting_) tests_.fetch_add(1, std::memory_order_relaxed);
    return int(in_a_(p) == CGAL::ON_BOUNDED_SIDE) + 2 * int(in_b_(p) == CGAL::ON_BOUNDED_SIDE);
  }

  const Tree &tree_a_, &tree_b_;
  const Inside in_a_, in_b_;
  CGAL::Bbox_3 box_;
  bool counting_;
  double step_ = 1;
  std::array<int, 3> n_{};
  mutable std::vector<std::atomic<signed char>> state_;
  mutable std::atomic<std::size_t> calls_{0}, tests_{0};
};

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

// Built in place and never moved: the trees refer to the surfaces.
struct Surfaces final : SolidSurfaces {
  explicit Surfaces(const PreparedPair& cp)
      : a(surface_mesh_of(cp.A)), b(surface_mesh_of(cp.B)), tree_a(faces(a).first, faces(a).second, a),
        tree_b(faces(b).first, faces(b).second, b) {
    tree_a.build(), tree_b.build();
    tree_a.accelerate_distance_queries(), tree_b.accelerate_distance_queries();
  }
  std::vector<Vec3> closest(int which, const std::vector<Vec3>& queries) const override {
    const Tree& tree = which == 0 ? tree_a : tree_b;
    std::vector<Vec3> out(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const Point q = tree.closest_point(Point(queries[i][0], queries[i][1], queries[i][2]));
      out[i] = {q.x(), q.y(), q.z()};
    }
    return out;
  }
  Surface a, b;
  Tree tree_a, tree_b;
};

}  // namespace

SolidMesh tetrahedralise_union(const PreparedPair& cp, double size) {
  StageTimer timer;
  auto surfaces = std::make_shared<const Surfaces>(cp);
  const Tree &tree_a = surfaces->tree_a, &tree_b = surfaces->tree_b;
  // A margin, so that the box's own faces never touch the solids.
  const Box3 both = bounding_box({&cp.A, &cp.B});
  const double margin = 0.05 * both.diagonal();
  const CGAL::Bbox_3 box(both.lo[0] - margin, both.lo[1] - margin, both.lo[2] - margin, both.hi[0] + margin,
                         both.hi[1] + margin, both.hi[2] + margin);
  const SolidLabels labels(tree_a, tree_b, box, size / 2, timer.on());
  auto label = [&](const Point& p) { return labels(p); };
  namespace params = CGAL::parameters;
  SeededDomain domain(params::function = label, params::bounding_object = box, params::relative_error_bound = 1e-4);
  seed_shells(cp.A, label, size / 8, 8, domain);
  seed_shells(cp.B, label, size / 8, 8, domain);
  Criteria criteria(params::facet_angle = 25, params::facet_size = size, params::facet_distance = size / 25,
                    params::cell_radius_edge_ratio = 3, params::cell_size = size);
  const double t_setup = timer.lap();
#ifdef CGAL_LINKED_WITH_TBB
  // As many threads as every other parallel loop here (COREMORPH_THREADS on a cluster worker).
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, thread_count());
#endif
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  timer.report("  Mesh_3 set-up %.3f s, meshing %.3f s, %zu labels, %zu of them by inside tests\n", t_setup, timer.lap(),
               labels.calls(), labels.inside_tests());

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
  out.surfaces = std::move(surfaces);
  return out;
}

}  // namespace coremorph::detail
