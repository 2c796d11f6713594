// CGAL's 2D constrained Delaunay triangulation and Delaunay refinement for harmonic growing.
// The only translation unit that includes CGAL's Mesh_2: it is slow to compile.
#include "detail/part_mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <set>
#include <unordered_map>

#include "detail/segment_grid.hpp"
#include "detail/point_hash.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: should the chains cross (thinned, or by rounding), the crossing becomes
// a vertex instead of a precondition violation, and mesh_part then refuses the part.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;

// Faces inside the constraints: those not reachable from the infinite faces without crossing
// a constrained edge (the polygon is simple, so that is its interior).
void mark_domain(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(true);
  std::vector<CDT::Face_handle> stack;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    if (cdt.is_infinite(f)) f->set_in_domain(false), stack.push_back(f);
  while (!stack.empty()) {
    CDT::Face_handle f = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      CDT::Face_handle g = f->neighbor(k);
      if (g->is_in_domain() && !cdt.is_constrained(CDT::Edge(f, k))) g->set_in_domain(false), stack.push_back(g);
    }
  }
}

}  // namespace

namespace {

// The boundary cycle: x = O[0], O[1..], y = O.back(), then I's interior backwards.
std::vector<Vec2> part_cycle(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  std::vector<Vec2> cycle(O.begin(), O.end());
  for (std::size_t j = I.size() - 2; j >= 1; --j) cycle.push_back(I[j]);
  return cycle;
}

// The cycle's size (its bounding box's diagonal), twice its signed area and its perimeter.
struct CycleShape {
  double size = 0, area2 = 0, perimeter = 0;
};

// Features far below the part's size cannot be refined in double precision: the midpoint of
// a 5e-324 edge is one of its ends, and CGAL's mesher then followed a null face (a fuzzed
// crash). A part with an edge, or a vertex near an edge, closer than 1e-10 of its size is not
// meshed (its caller falls back to another method); nor is one of zero area, or one that
// would need more than `cap` points.
CycleShape check_meshable(const std::vector<Vec2>& cycle, const SegmentGrid& grid, std::size_t cap) {
  using F = HarmonicFallback;
  const std::size_t n = cycle.size();
  CycleShape shape;
  double lo_x = cycle[0].x, hi_x = lo_x, lo_y = cycle[0].y, hi_y = lo_y;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = cycle[k], q = cycle[(k + 1) % n];
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    shape.area2 += cross(p, q), shape.perimeter += distance(p, q);
  }
  shape.size = std::hypot(hi_x - lo_x, hi_y - lo_y);
  // A cycle of zero area (its points collinear, or fewer than 3 distinct) gives a CDT of
  // dimension 1, on which CGAL's mesher follows a null face.
  if (!(std::abs(shape.area2) > 0)) throw PartNotMeshed(F::Degenerate, "the part has zero area");
  // Delaunay refinement puts about 0.15–0.65 · P²/A points into a part of perimeter P and area
  // A (its width is about 2A/P and its points are spaced by that width). A part that would
  // need more than the point budget is left to the caller before any work is done: the
  // slivers between near-identical outlines are 1e9 times longer than wide.
  if (shape.perimeter * shape.perimeter > double(cap) * 0.5 * std::abs(shape.area2))
    throw PartNotMeshed(F::Sliver, "the part is a sliver: refining it would need over " + std::to_string(cap) + " points");
  const double feature = 1e-10 * shape.size;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = cycle[k], q = cycle[(k + 1) % n];
    const double d = distance(p, q);
    if ((d > 0 && d < feature) || grid.other_edge_within(p, feature))
      throw PartNotMeshed(F::TinyFeature, "the part has a feature under 1e-10 of its size");
  }
  return shape;
}

// The cycle's vertices in the CDT: each one's handle, the cycle index of each input vertex (the
// mesher's Steiner points are not in it; vertex info would not do: CGAL leaves the info of
// inserted Steiner points uninitialised), and the pinches, points on both chains, as their O
// and I cycle indices.
struct CycleVertices {
  std::size_t n_outer_edges = 0;
  std::vector<CDT::Vertex_handle> handles;
  std::unordered_map<CDT::Vertex_handle, int> cycle_index;
  std::vector<std::pair<int, int>> pinches;
};

// Inserts the cycle and constrains its edges; throws unless the CDT holds the cycle as it is.
CycleVertices insert_cycle(CDT& cdt, const std::vector<Vec2>& cycle, std::size_t n_outer_edges) {
  using F = HarmonicFallback;
  const std::size_t n = cycle.size();
  CycleVertices cv;
  cv.n_outer_edges = n_outer_edges;
  cv.handles.resize(n);
  // One range insertion (spatially sorted inside CGAL: inserting along the outline one point
  // at a time was 3x slower than the whole refinement); the handles are then found by position.
  {
    std::vector<K::Point_2> points;
    points.reserve(n);
    for (Vec2 p : cycle) points.push_back(K::Point_2(p.x, p.y));
    cdt.insert(points.begin(), points.end());
    std::unordered_map<Vec2, CDT::Vertex_handle, ExactPointHash, ExactPointEqual> at;
    at.reserve(n);
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) at.emplace(Vec2{v->point().x(), v->point().y()}, v);
    for (std::size_t k = 0; k < n; ++k) cv.handles[k] = at.at(cycle[k]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    auto [it, fresh] = cv.cycle_index.emplace(cv.handles[k], int(k));  // a repeated point keeps its first index
    if (!fresh && it->second < int(n_outer_edges) && k > n_outer_edges) cv.pinches.push_back({it->second, int(k)});
  }
  // Constraints that cross get a new vertex; one that runs through a vertex is split there.
  // Either way the CDT then holds more constrained edges than the cycle has distinct edges,
  // and the part is not meshed: an intersection vertex CGAL constructs can sit closer to
  // another vertex than the feature guard allows.
  std::set<std::pair<CDT::Vertex_handle, CDT::Vertex_handle>> cycle_edges;
  for (std::size_t k = 0; k < n; ++k)
    if (cv.handles[k] != cv.handles[(k + 1) % n]) {
      cdt.insert_constraint(cv.handles[k], cv.handles[(k + 1) % n]);
      cycle_edges.insert(std::minmax(cv.handles[k], cv.handles[(k + 1) % n]));
    }
  std::size_t constrained = 0;
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) constrained += cdt.is_constrained(*e);
  if (cdt.dimension() != 2) throw PartNotMeshed(F::Degenerate, "the part's points are collinear");
  if (cdt.number_of_vertices() != cv.cycle_index.size() || constrained != cycle_edges.size())
    throw PartNotMeshed(F::ChainsCross, "the part's chains cross or touch");
  return cv;
}

// Refinement: no seeds, so the domain is the bounded region the constraints enclose.
// B = 0.125 bounds the minimum angle near 20.7°, where CGAL's refinement is proven to
// terminate (small input angles are protected by its clusters).
// Near-degenerate tiny parts can still refine without end (fuzzing found one at 1e-9
// scale), so the refinement is stepped and capped; a part over the cap is not meshed.
// Sharp input corners (slivers, grazing intersections) make a 20.7° bound insert points
// without end around them, each insertion slower than the last: there a bound near 8° does.
void refine(CDT& cdt, const std::vector<Vec2>& cycle, const CycleShape& shape, bool sized, std::size_t cap) {
  const std::size_t n = cycle.size();
  double sharpest = M_PI;
  for (std::size_t k = 0; k < n; ++k) {
    Vec2 a = cycle[(k + n - 1) % n] - cycle[k], b = cycle[(k + 1) % n] - cycle[k];
    if (norm(a) > 0 && norm(b) > 0) sharpest = std::min(sharpest, std::abs(std::atan2(cross(a, b), dot(a, b))));
  }
  // A size bound of an eighth of the part's mean width (2A/P) puts several triangles across
  // its thin stretches, where the angle bound alone spans a protrusion with one triangle and
  // its level curves cut across it. It is loosened so that it adds at most `budget` points
  // inside and as many along the boundary. Near a grazing corner it can still drive the mesh
  // over the cap (CGAL protects small angles from the angle bound, not from the size bound):
  // then the part is meshed again without it (see mesh_part below).
  const double area = 0.5 * std::abs(shape.area2), perimeter = shape.perimeter, budget = 1500.0 + double(n);
  const double size_bound =
      sized ? std::max({0.25 * area / perimeter, std::sqrt(1.2 * area / budget), perimeter / budget}) : 0.0;
  Mesher mesher(cdt, Criteria(sharpest < M_PI / 9 ? 0.02 : 0.125, size_bound));
  mesher.init();
  while (mesher.step_by_step_refine_mesh())  // one Steiner point per step (edges first)
    if (cdt.number_of_vertices() > cap)
      throw PartNotMeshed(HarmonicFallback::RefinementCap, "the part's refinement exceeds " + std::to_string(cap) + " vertices");
}

// The mesh of the domain, with every vertex's role and arc positions. Input vertices know
// their cycle index; Steiner points on the boundary (the mesher splits constrained edges) lie
// on one cycle edge: the nearest one.
PartMesh extract(const CDT& cdt, const std::vector<Vec2>& O, const std::vector<Vec2>& I, const CycleVertices& cv,
                 const SegmentGrid& grid, double size) {
  using F = HarmonicFallback;
  const std::size_t n_outer_edges = cv.n_outer_edges;
  PartMesh out;
  std::unordered_map<CDT::Vertex_handle, int> index;
  index.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    index[v] = int(out.vertices.size());
    out.vertices.push_back({v->point().x(), v->point().y()});
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) out.triangles.push_back({index[f->vertex(0)], index[f->vertex(1)], index[f->vertex(2)]});
  if (out.triangles.empty()) throw PartNotMeshed(F::Degenerate, "the part has no interior to mesh");

  std::vector<double> cum_o(O.size(), 0.0), cum_i(I.size(), 0.0);
  for (std::size_t k = 1; k < O.size(); ++k) cum_o[k] = cum_o[k - 1] + distance(O[k - 1], O[k]);
  for (std::size_t k = 1; k < I.size(); ++k) cum_i[k] = cum_i[k - 1] + distance(I[k - 1], I[k]);
  const std::size_t m = out.vertices.size();
  out.role.assign(m, BoundaryRole::Interior);
  out.outer_pos.assign(m, 0.0);
  out.inner_pos.assign(m, 0.0);
  // Cycle position c → (role, arc length on O or I).
  auto place = [&](int v, std::size_t c, double along) {  // along: fraction on edge c → c+1
    if (c == 0 && along == 0.0) {
      out.role[v] = BoundaryRole::Corner, out.outer_pos[v] = 0, out.inner_pos[v] = 0;
    } else if (c == n_outer_edges && along == 0.0) {
      out.role[v] = BoundaryRole::Corner, out.outer_pos[v] = cum_o.back(), out.inner_pos[v] = cum_i.back();
    } else if (c < n_outer_edges) {
      out.role[v] = BoundaryRole::Outer;
      out.outer_pos[v] = cum_o[c] + along * (cum_o[c + 1] - cum_o[c]);
    } else {
      // Cycle position c ≥ |O|-1 walks I backwards: c = |O|-1 is y = I.back().
      std::size_t j = I.size() - 1 - (c - n_outer_edges);  // I index of cycle vertex c
      out.role[v] = BoundaryRole::Inner;
      out.inner_pos[v] = cum_i[j] - along * (cum_i[j] - cum_i[j - 1]);
    }
  };
  const double tol = 1e-7 * size;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const int i = index[v];
    auto input = cv.cycle_index.find(v);
    if (input != cv.cycle_index.end()) {
      place(i, std::size_t(input->second), 0.0);
    } else if (cdt.are_there_incident_constraints(v)) {
      Vec2 p{v->point().x(), v->point().y()};
      auto hit = grid.nearest_within(p, tol);
      if (hit.edge < 0) throw PartNotMeshed(F::BoundaryLost, "a boundary Steiner point lies on no chain edge");
      // A Steiner point is never a cycle vertex, so along > 0 (it would not be a corner).
      place(i, std::size_t(hit.edge), std::max(hit.u, 1e-300));
    }
  }
  // A pinch (the chains touch between x and y) is on both chains: it stays put, like x and y.
  for (auto [c_outer, c_inner] : cv.pinches) {
    const int v = index[cv.handles[c_outer]];
    const std::size_t j = I.size() - 1 - (std::size_t(c_inner) - n_outer_edges);
    out.role[v] = BoundaryRole::Corner, out.outer_pos[v] = cum_o[c_outer], out.inner_pos[v] = cum_i[j];
  }
  out.outer_vertex.resize(O.size());
  out.inner_vertex.resize(I.size());
  for (std::size_t k = 0; k < O.size(); ++k) out.outer_vertex[k] = index[cv.handles[k]];
  out.inner_vertex.front() = out.outer_vertex.front();
  out.inner_vertex.back() = out.outer_vertex.back();
  for (std::size_t j = 1; j + 1 < I.size(); ++j) out.inner_vertex[j] = index[cv.handles[n_outer_edges + (I.size() - 1 - j)]];
  return out;
}

PartMesh mesh_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I, bool sized) {
  const std::vector<Vec2> cycle = part_cycle(O, I);
  const std::size_t n = cycle.size();
  if (n < 3) throw PartNotMeshed(HarmonicFallback::Degenerate, "the part has fewer than 3 boundary vertices");
  const SegmentGrid grid(cycle);
  const std::size_t cap = 50 * n + 50000;
  const CycleShape shape = check_meshable(cycle, grid, cap);
  CDT cdt;
  const CycleVertices cv = insert_cycle(cdt, cycle, O.size() - 1);
  refine(cdt, cycle, shape, sized, cap);
  PartMesh out = extract(cdt, O, I, cv, grid, shape.size);
  // Ears: a triangle with its three vertices on one chain has a constant u, so no streamline
  // can cross it. Its centroid goes in and the mesh is refined again, for a few rounds, until
  // the field has a gradient everywhere.
  for (int round = 0; round < 6; ++round) {
    std::vector<K::Point_2> extra;
    for (const auto& t : out.triangles) {
      BoundaryRole r = out.role[t[0]];
      if ((r == BoundaryRole::Outer || r == BoundaryRole::Inner) && out.role[t[1]] == r && out.role[t[2]] == r) {
        Vec2 c = (1.0 / 3.0) * (out.vertices[t[0]] + out.vertices[t[1]] + out.vertices[t[2]]);
        extra.push_back(K::Point_2(c.x, c.y));
      }
    }
    if (extra.empty()) break;
    // One range insertion: CGAL sorts the points spatially and locates each from the last.
    // One at a time, each located from an arbitrary face, made the rounds quadratic on long
    // slivers (a fuzzed part took 10 s).
    cdt.insert(extra.begin(), extra.end());
    mark_domain(cdt);
    out = extract(cdt, O, I, cv, grid, shape.size);
  }
  return out;
}

}  // namespace

PartMesh mesh_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I) {
  try {
    return mesh_part(O, I, true);
  } catch (const PartNotMeshed& e) {
    if (e.reason != HarmonicFallback::RefinementCap) throw;
    return mesh_part(O, I, false);
  }
}

}  // namespace coremorph::detail
