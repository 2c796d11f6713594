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

#include "detail/cgal_compat.hpp"
#include "detail/parallel.hpp"
#include "detail/region_cut.hpp"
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
  /// The polyline through vertices v0, v1, … (consecutive repeats skipped), back to v0 if closed.
  Constraint_id insert_path(const std::vector<Vertex_handle>& path, bool closed) {
    std::vector<Vertex_handle> v;
    for (Vertex_handle h : path)
      if (v.empty() || v.back() != h) v.push_back(h);
    if (closed && v.size() > 1 && v.front() != v.back()) v.push_back(v.front());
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

// The cut between two triangulations, each of one side: its points bottom to top, and the
// windings of A and B on each piece between them.
struct CutLine {
  double x;
  std::vector<double> heights;
  std::vector<std::array<int, 2>> winding;
  // The piece of the line that edge e lies on, or -1.
  int piece(const CDT::Edge& e) const {
    const K::Point_2 &p = e.first->vertex(CDT::ccw(e.second))->point(), &q = e.first->vertex(CDT::cw(e.second))->point();
    return p.x() == x && q.x() == x ? point(std::min(p.y(), q.y())) : -1;
  }
  // The index of the line's point at height y.
  int point(double y) const { return int(std::lower_bound(heights.begin(), heights.end(), y) - heights.begin()); }
};

// A polyline to constrain through points (indices): a contour's (side 0 A, 1 B), or the cut (-1).
struct PointPath {
  std::vector<std::size_t> points;
  int side;
  bool closed;
};

// One constrained triangulation: of all of A∪B, or of one side of the cut.
struct Pane {
  CDT cdt;
  std::map<CDT::Constraint_id, int> region_of;  // 0: a contour of A, 1: of B

  // The points in spatial order (as CGAL's range insertion does), keeping each point's vertex,
  // then the paths constrained through those vertices.
  void build(const std::vector<K::Point_2>& points, const std::vector<PointPath>& paths) {
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_2<K, CGAL::Pointer_property_map<K::Point_2>::const_type>(
                           CGAL::make_property_map(points)));
    std::vector<CDT::Vertex_handle> vertex(points.size());
    CDT::Face_handle hint;
    for (std::size_t i : order) vertex[i] = cdt.insert(points[i], hint), hint = vertex[i]->face();
    std::vector<CDT::Vertex_handle> path;
    for (const PointPath& p : paths) {
      path.clear();
      for (std::size_t i : p.points) path.push_back(vertex[i]);
      const CDT::Constraint_id id = cdt.insert_path(path, p.closed);
      if (p.side >= 0 && id != nullptr) region_of.emplace(id, p.side);
    }
  }

  // Winding numbers of A and B in every face's info, from the infinite faces (0) across edges:
  // an edge on a contour running a→b has the face it bounds counter-clockwise on its left, where
  // that contour winds once more than on its right. On one side of a cut, the faces along the
  // line start from its windings instead: there the infinite faces are not outside A∪B.
  void find_windings(const CutLine* cut) {
    // How many times the contours of each side run along each constrained edge, per direction,
    // from the constraints' vertex lists (which hold the crossings CGAL made), once: asking the
    // hierarchy per edge (its contexts) searched trees at every step of the walk below.
    int id = 0;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = id++;
    auto key = [](int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); };
    std::vector<std::pair<std::uint64_t, int>> runs;  // (a → b, side), once per run along it; sorted, not hashed: one allocation
    for (const auto& [constraint, side] : region_of) {
      auto v = cdt.vertices_in_constraint_begin(constraint);
      const auto end = cdt.vertices_in_constraint_end(constraint);
      for (auto prev = v++; v != end; prev = v++) runs.push_back({key((*prev)->info(), (*v)->info()), int(side)});
    }
    std::sort(runs.begin(), runs.end());
    auto along = [&](int a, int b, std::size_t side) {
      const auto [first, last] = std::equal_range(runs.begin(), runs.end(), std::pair<std::uint64_t, int>{key(a, b), int(side)});
      return int(last - first);
    };
    std::vector<CDT::Face_handle> stack;
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
      f->info() = FaceInfo{};
      if (cdt.is_infinite(f)) f->info().seen = true, stack.push_back(f);
    }
    if (cut)
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
        for (int i = 0; i < 3; ++i)
          if (const int k = cut->piece(CDT::Edge(f, i)); k >= 0)
            f->info().winding = cut->winding[std::size_t(k)], f->info().seen = true, stack.push_back(f);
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

struct RegionTriangulation::Impl {
  std::vector<std::unique_ptr<Pane>> panes;  // one, or the two sides of the cut
  std::optional<CutLine> cut;
  FillRule fill_a, fill_b;
  Impl(FillRule fa, FillRule fb) : fill_a(fa), fill_b(fb) {}
};

namespace {

// Edges (unordered pairs of points, exactly) of a region's contours, sorted to be searched.
using EdgeKey = std::array<double, 4>;
EdgeKey edge_key(Vec2 a, Vec2 b) {
  return lexicographically_less(a, b) ? EdgeKey{a.x, a.y, b.x, b.y} : EdgeKey{b.x, b.y, a.x, a.y};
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

void add_point(std::vector<K::Point_2>& points, PointPath& path, Vec2 p) {
  path.points.push_back(points.size()), points.push_back(point(p));
}

// A∪B in one triangulation.
std::unique_ptr<Pane> triangulate_whole(const Region& A, const Region& B, const std::vector<Vec2>& inside) {
  std::vector<K::Point_2> points;
  std::vector<PointPath> paths;
  for (int side = 0; side < 2; ++side)
    for (const auto& c : side == 0 ? A : B) {
      paths.push_back({{}, side, true});
      for (Vec2 p : c) add_point(points, paths.back(), p);
    }
  for (Vec2 p : inside) points.push_back(point(p));
  auto pane = std::make_unique<Pane>();
  pane->build(points, paths);
  if (pane->cdt.dimension() == 2) pane->find_windings(nullptr);
  return pane;
}

// Whether a side's triangulation lies on its side of the line, with exactly the line's points on
// it, and no contour runs along the line: a crossing of A and B that rounding put on or past the
// line, or snapped to a point on it, breaks that (then the whole is triangulated at once).
bool keeps_to_its_side(const Pane& pane, int sign, const CutLine& cut) {
  if (pane.cdt.dimension() != 2) return false;
  std::size_t on = 0;
  for (auto v = pane.cdt.finite_vertices_begin(); v != pane.cdt.finite_vertices_end(); ++v) {
    const double x = v->point().x();
    if (x == cut.x) ++on;
    else if ((x > cut.x) != (sign > 0)) return false;
  }
  if (on != cut.heights.size()) return false;
  for (const auto& [constraint, side] : pane.region_of) {
    auto v = pane.cdt.vertices_in_constraint_begin(constraint);
    const auto end = pane.cdt.vertices_in_constraint_end(constraint);
    for (auto prev = v++; v != end; prev = v++)
      if ((*prev)->point().x() == cut.x && (*v)->point().x() == cut.x) return false;
  }
  return true;
}

// The two sides of the cut, triangulated at once on two threads; none if they do not join.
std::vector<std::unique_ptr<Pane>> triangulate_sides(const Region& A, const Region& B, const std::vector<Vec2>& inside,
                                                     const CutLine& cut, double h) {
  std::array<std::vector<K::Point_2>, 2> points;
  std::array<std::vector<PointPath>, 2> paths;
  auto pane_of = [&](Vec2 p) { return p.x < cut.x ? 0 : 1; };
  // Each contour whole on its side, or in runs between its points on the line.
  for (int side = 0; side < 2; ++side)
    for (const auto& c : side == 0 ? A : B) {
      const std::size_t n = c.size();
      std::size_t start = 0;
      while (start < n && c[start].x != cut.x) ++start;
      if (start == n) {
        const int q = pane_of(c[0]);
        paths[q].push_back({{}, side, true});
        for (Vec2 p : c) add_point(points[q], paths[q].back(), p);
        continue;
      }
      for (std::size_t i = start, end = start + n; i < end;) {
        const int q = pane_of(c[(i + 1) % n]);
        paths[q].push_back({{}, side, false});
        add_point(points[q], paths[q].back(), c[i % n]);
        do add_point(points[q], paths[q].back(), c[++i % n]);
        while (c[i % n].x != cut.x);
      }
    }
  for (int q = 0; q < 2; ++q) {
    paths[q].push_back({{}, -1, false});
    for (double y : cut.heights) add_point(points[q], paths[q].back(), {cut.x, y});
  }
  for (Vec2 p : inside)
    if (std::abs(p.x - cut.x) >= 0.45 * h) points[pane_of(p)].push_back(point(p));
  std::vector<std::unique_ptr<Pane>> panes;
  panes.push_back(std::make_unique<Pane>()), panes.push_back(std::make_unique<Pane>());
  std::array<bool, 2> joins{false, false};
  parallel_for(2, 1, [&](std::size_t q) {
    panes[q]->build(points[q], paths[q]);
    joins[q] = keeps_to_its_side(*panes[q], q == 0 ? -1 : 1, cut);
    if (joins[q]) panes[q]->find_windings(&cut);
  });
  if (!joins[0] || !joins[1]) return {};
  return panes;
}

}  // namespace

RegionTriangulation::RegionTriangulation(const Region& A_in, FillRule fill_a, const Region& B_in, FillRule fill_b,
                                         double max_edge)
    : impl_(std::make_unique<Impl>(fill_a, fill_b)) {
  // No Delaunay refinement: between near-identical outlines it puts points without end into the
  // slivers. Edges split to the bound and a lattice inside give the field its resolution, and
  // negative cotangent weights are clamped by the solver.
  Region A = split_edges(A_in, edges_of(B_in), max_edge), B = split_edges(B_in, edges_of(A_in), max_edge);
  std::vector<Vec2> inside;
  std::optional<CutLine> line;
  // The lattice needs only the inputs, so it is made while the contours are cut (on the
  // calling thread alone for regions too small to cut).
  const bool cut_them = cut_pays(A, B);
  parallel_for(2, cut_them ? 1 : 2, [&](std::size_t task) {
    if (task == 0) {
      inside = part_lattice(A_in, B_in, fill_a, fill_b, max_edge);
      return;
    }
    if (!cut_them) return;
    if (const std::optional<RegionCut> cut = find_cut(A, fill_a, B, fill_b, max_edge)) {
      const std::vector<CutCrossing> on_a = cut_contours(A, *cut), on_b = cut_contours(B, *cut);
      line = CutLine{cut->x, cut_heights(*cut, on_a, on_b, max_edge), {}};
      line->winding = cut_windings(line->heights, on_a, on_b);
    }
  });
  if (line) {
    impl_->panes = triangulate_sides(A, B, inside, *line, max_edge);
    if (!impl_->panes.empty()) {
      impl_->cut = std::move(line);
      return;
    }
  }
  impl_->panes.push_back(triangulate_whole(A, B, inside));
}

RegionTriangulation::~RegionTriangulation() = default;

namespace {

// Where the two sides meet: per point on the line its output vertex, and per piece of the line
// the triangle on each side along it (and its corner opposite the piece).
struct Seam {
  std::vector<int> vertex;
  std::vector<std::array<std::array<int, 2>, 2>> along;
};

// A pane's faces in A∪B appended to out.
void add_pane(Pane& pane, int q, const CutLine* cut, FillRule fill_a, FillRule fill_b, Seam& seam, RegionMesh& out) {
  CDT& cdt = pane.cdt;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  std::vector<CDT::Face_handle> faces;
  const std::size_t first = out.triangles.size();
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto w = f->info().winding;
    const bool in_a = filled(w[0], fill_a), in_b = filled(w[1], fill_b);
    if (!in_a && !in_b) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const CDT::Vertex_handle v = f->vertex(k);
      int& index = cut && v->point().x() == cut->x ? seam.vertex[std::size_t(cut->point(v->point().y()))] : v->info();
      if (index < 0) index = int(out.vertices.size()), out.vertices.push_back({v->point().x(), v->point().y()});
      tri[std::size_t(k)] = index;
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
      out.neighbours[first + i][std::size_t(k)] = cdt.is_infinite(g) ? -1 : g->info().index;
      if (const int piece = cut ? cut->piece(CDT::Edge(faces[i], k)) : -1; piece >= 0)
        seam.along[std::size_t(piece)][std::size_t(q)] = {int(first + i), k};
    }
}

}  // namespace

RegionMesh RegionTriangulation::mesh() {
  RegionMesh out;
  for (const auto& pane : impl_->panes)
    if (pane->cdt.dimension() != 2) return out;
  const CutLine* cut = impl_->cut ? &*impl_->cut : nullptr;
  Seam seam;
  if (cut) seam.vertex.assign(cut->heights.size(), -1), seam.along.assign(cut->heights.size(), {{{-1, -1}, {-1, -1}}});
  for (std::size_t q = 0; q < impl_->panes.size(); ++q) add_pane(*impl_->panes[q], int(q), cut, impl_->fill_a, impl_->fill_b, seam, out);
  for (const auto& [left, right] : seam.along)  // the triangles on the two sides of a piece are neighbours
    if (left[0] >= 0 && right[0] >= 0)
      out.neighbours[std::size_t(left[0])][std::size_t(left[1])] = right[0], out.neighbours[std::size_t(right[0])][std::size_t(right[1])] = left[0];
  return out;
}

}  // namespace coremorph::detail
