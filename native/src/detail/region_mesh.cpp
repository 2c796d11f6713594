// CGAL's constrained Delaunay triangulation for region growth, and the
// contours' crossing check. The only translation unit of region growth that includes CGAL.
#include "detail/region_mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/intersections.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>

#include "detail/cgal_compat.hpp"
#include "detail/region_lattice.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// Exact_predicates_tag: contours of A cross those of B by design; the crossings become vertices.
// The "plus" hierarchy keeps, for every constrained edge, the contours it lies on: the winding
// numbers of all faces then follow exactly from crossing edges, whatever rounding did.
struct FaceInfo {
  std::array<int, 2> winding{0, 0};
  int index = -1;   // output triangle, or -1
  bool seen = false;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT_plus = CGAL::Constrained_triangulation_plus_2<
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>>;

// CGAL's polyline constraint takes points and locates each again, although every contour point
// is already a vertex: this one takes the vertices (the hierarchy and sub-constraint insertion
// are CGAL's own protected members).
class CDT : public CtpWithHierarchy<CDT_plus> {
 public:
  /// The closed polyline through vertices v0, v1, …, back to v0 (consecutive repeats skipped).
  Constraint_id insert_ring(const std::vector<Vertex_handle>& ring) {
    std::vector<Vertex_handle> v;
    for (Vertex_handle h : ring)
      if (v.empty() || v.back() != h) v.push_back(h);
    if (v.size() > 1 && v.front() != v.back()) v.push_back(v.front());
    if (v.size() < 2) return nullptr;
    const Constraint_id id = constraint_hierarchy().insert_constraint(v[0], v[1]);
    constrain(v[0], v[1]);
    for (std::size_t j = 1; j + 1 < v.size(); ++j) constraint_hierarchy().append_constraint(id, v[j], v[j + 1]), constrain(v[j], v[j + 1]);
    return id;
  }

 private:
  // Most contour edges are edges of the triangulation already: they are only marked, as CGAL's
  // insert_subconstraint does first, without the work list it allocates for every edge.
  void constrain(Vertex_handle a, Vertex_handle b) {
    Face_handle f;
    int i;
    if (is_edge(a, b, f, i)) mark_constraint(f, i);
    else insert_subconstraint(a, b);
  }
};

K::Point_2 point(Vec2 p) { return K::Point_2(p.x, p.y); }

}  // namespace

std::optional<ContourCrossing> find_crossing(const Region& region) {
  struct Seg {
    int contour, index, size;
    K::Segment_2 s;
  };
  std::vector<Seg> segs;
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  for (std::size_t c = 0; c < region.size(); ++c) {
    const auto& p = region[c];
    for (std::size_t i = 0, n = p.size(); i < n; ++i) {
      segs.push_back({int(c), int(i), int(n), K::Segment_2(point(p[i]), point(p[(i + 1) % n]))});
      lo_x = std::min(lo_x, p[i].x), hi_x = std::max(hi_x, p[i].x), lo_y = std::min(lo_y, p[i].y), hi_y = std::max(hi_y, p[i].y);
    }
  }
  if (segs.empty()) return std::nullopt;
  // A uniform grid of about one cell per segment; pairs are tested only within a cell.
  const int cells = int(std::clamp(std::sqrt(double(segs.size())), 1.0, 2048.0));
  const double wx = std::max(hi_x - lo_x, 1e-300) / cells, wy = std::max(hi_y - lo_y, 1e-300) / cells;
  auto cx = [&](double x) { return std::clamp(int((x - lo_x) / wx), 0, cells - 1); };
  auto cy = [&](double y) { return std::clamp(int((y - lo_y) / wy), 0, cells - 1); };
  std::vector<std::vector<int>> grid(std::size_t(cells) * std::size_t(cells));
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const auto box = segs[k].s.bbox();
    for (int y = cy(box.ymin()); y <= cy(box.ymax()); ++y)
      for (int x = cx(box.xmin()); x <= cx(box.xmax()); ++x) grid[std::size_t(y) * std::size_t(cells) + std::size_t(x)].push_back(int(k));
  }
  for (const auto& cell : grid)
    for (std::size_t i = 0; i < cell.size(); ++i)
      for (std::size_t j = i + 1; j < cell.size(); ++j) {
        const Seg &a = segs[std::size_t(cell[i])], &b = segs[std::size_t(cell[j])];
        if (a.contour == b.contour) {
          const int d = (b.index - a.index + a.size) % a.size;
          if (d == 1 || d == a.size - 1) {
            // Consecutive edges share a vertex; they meet elsewhere only when they fold back.
            const Seg &first = d == 1 ? a : b, &second = d == 1 ? b : a;
            const auto p = first.s.source(), q = first.s.target(), r = second.s.target();
            if (CGAL::collinear(p, q, r) && !CGAL::collinear_are_ordered_along_line(p, q, r))
              return ContourCrossing{a.contour, a.contour};
            continue;
          }
        }
        if (CGAL::do_intersect(a.s, b.s)) return ContourCrossing{a.contour, b.contour};
      }
  return std::nullopt;
}

struct RegionTriangulation::Impl {
  CDT cdt;
  FillRule fill_a, fill_b;
  std::map<CDT::Constraint_id, int> region_of;  // 0: a contour of A, 1: of B

  Impl(FillRule fa, FillRule fb) : fill_a(fa), fill_b(fb) {}

  // Winding numbers of A and B in every face's info, from the infinite faces (0) across edges:
  // an edge on a contour running a→b has the face it bounds counter-clockwise on its left, where
  // that contour winds once more than on its right.
  void find_windings() {
    // How many times the contours of each side run along each constrained edge, per direction,
    // from the constraints' vertex lists (which hold the crossings CGAL made), once: asking the
    // hierarchy per edge (its contexts) searched trees at every step of the walk below.
    int id = 0;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = id++;
    auto key = [](int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); };
    std::unordered_map<std::uint64_t, std::array<int, 2>> runs;
    for (const auto& [constraint, side] : region_of) {
      auto v = cdt.vertices_in_constraint_begin(constraint);
      const auto end = cdt.vertices_in_constraint_end(constraint);
      for (auto prev = v++; v != end; prev = v++) runs[key((*prev)->info(), (*v)->info())][std::size_t(side)] += 1;
    }
    auto along = [&](int a, int b, std::size_t side) {
      const auto it = runs.find(key(a, b));
      return it == runs.end() ? 0 : it->second[side];
    };
    std::vector<CDT::Face_handle> stack;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
      f->info() = FaceInfo{};
      if (cdt.is_infinite(f)) f->info().seen = true, stack.push_back(f);
    }
    while (!stack.empty()) {
      const CDT::Face_handle f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle g = f->neighbor(i);
        if (g->info().seen) continue;
        std::array<int, 2> there = f->info().winding;
        if (cdt.is_constrained(CDT::Edge(f, i))) {  // a contour running a → b has f on its left
          const int a = f->vertex(CDT::ccw(i))->info(), b = f->vertex(CDT::cw(i))->info();
          for (std::size_t side = 0; side < 2; ++side) there[side] += along(b, a, side) - along(a, b, side);
        }
        g->info().winding = there, g->info().seen = true, stack.push_back(g);
      }
    }
  }
};

namespace {

// Edges (unordered pairs of points, exactly) of a region's contours, sorted to be searched.
using EdgeKey = std::array<double, 4>;
EdgeKey edge_key(Vec2 a, Vec2 b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y) ? EdgeKey{a.x, a.y, b.x, b.y} : EdgeKey{b.x, b.y, a.x, a.y};
}
std::vector<EdgeKey> edges_of(const Region& r) {
  std::vector<EdgeKey> out;
  for (const auto& c : r)
    for (std::size_t i = 0, n = c.size(); i < n; ++i) out.push_back(edge_key(c[i], c[(i + 1) % n]));
  std::sort(out.begin(), out.end());
  return out;
}

// The input points, every edge split into pieces no longer than h (corners stay exact), per
// contour; edges that the other region has too are left whole: they bound the core against the
// outside, where no part needs points.
Region split_edges(const Region& r, const std::vector<EdgeKey>& shared, double h) {
  Region out;
  for (const auto& c : r) {
    std::vector<Vec2> p;
    for (std::size_t i = 0, n = c.size(); i < n; ++i) {
      const Vec2 a = c[i], b = c[(i + 1) % n];
      const bool whole = std::binary_search(shared.begin(), shared.end(), edge_key(a, b));
      const int pieces = whole ? 1 : int(std::min(1e6, std::max(1.0, std::ceil(distance(a, b) / h))));
      for (int k = 0; k < pieces; ++k) {
        Vec2 q = lerp(a, b, double(k) / pieces);
        if (a.x == b.x) q.x = a.x;  // (1-u)·a + u·a need not round to a: keep axis-parallel edges exact
        if (a.y == b.y) q.y = a.y;
        p.push_back(q);
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

RegionTriangulation::RegionTriangulation(const Region& A_in, FillRule fill_a, const Region& B_in, FillRule fill_b,
                                         double max_edge)
    : impl_(std::make_unique<Impl>(fill_a, fill_b)) {
  CDT& cdt = impl_->cdt;
  // No Delaunay refinement: between near-identical outlines it puts points without end into the
  // slivers. Edges split to the bound and a lattice inside give the field its resolution, and
  // negative cotangent weights are clamped by the solver.
  const Region A = split_edges(A_in, edges_of(B_in), max_edge), B = split_edges(B_in, edges_of(A_in), max_edge);
  std::vector<K::Point_2> points;
  for (const Region* r : {&A, &B})
    for (const auto& c : *r)
      for (Vec2 p : c) points.push_back(point(p));
  const std::size_t on_contours = points.size();
  for (Vec2 p : part_lattice(A_in, B_in, fill_a, fill_b, max_edge))
    points.push_back(point(p));
  // All points in spatial order (as CGAL's range insertion does), keeping each contour point's
  // vertex, then the contours constrained through those vertices.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  CGAL::spatial_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<K, CGAL::Pointer_property_map<K::Point_2>::type>(
                         CGAL::make_property_map(points)));
  std::vector<CDT::Vertex_handle> vertex(on_contours);
  CDT::Face_handle hint;
  for (std::size_t i : order) {
    const CDT::Vertex_handle v = cdt.insert(points[i], hint);
    hint = v->face();
    if (i < on_contours) vertex[i] = v;
  }
  std::size_t next = 0;
  for (int side = 0; side < 2; ++side)
    for (const auto& c : side == 0 ? A : B) {
      const std::vector<CDT::Vertex_handle> ring(vertex.begin() + std::ptrdiff_t(next), vertex.begin() + std::ptrdiff_t(next + c.size()));
      next += c.size();
      impl_->region_of.emplace(cdt.insert_ring(ring), side);
    }
}

RegionTriangulation::~RegionTriangulation() = default;

RegionMesh RegionTriangulation::mesh() {
  CDT& cdt = impl_->cdt;
  RegionMesh out;
  if (cdt.dimension() != 2) return out;
  impl_->find_windings();
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  std::vector<CDT::Face_handle> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto w = f->info().winding;
    const bool in_a = filled(w[0], impl_->fill_a), in_b = filled(w[1], impl_->fill_b);
    if (!in_a && !in_b) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const CDT::Vertex_handle v = f->vertex(k);
      if (v->info() < 0) v->info() = int(out.vertices.size()), out.vertices.push_back({v->point().x(), v->point().y()});
      tri[std::size_t(k)] = v->info();
    }
    f->info().index = int(out.triangles.size());
    faces.push_back(f);
    out.triangles.push_back(tri);
    out.kind.push_back(in_a && in_b ? RegionPiece::Core : in_a ? RegionPiece::Absorbed : RegionPiece::Grown);
  }
  out.neighbours.resize(out.triangles.size());
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const CDT::Face_handle g = faces[i]->neighbor(k);
      out.neighbours[i][std::size_t(k)] = cdt.is_infinite(g) ? -1 : g->info().index;
    }
  return out;
}

}  // namespace coremorph::detail
