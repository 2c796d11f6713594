// CGAL steps of point_queries: a 2D Delaunay triangulation with vertex indices, and a kd-tree
// (Spatial_searching) for k nearest neighbours. Inputs are checked in point_queries.cpp:
// finite points, at least 3 not collinear (Delaunay), 1 ≤ k ≤ #sites (kd-tree). Also the 3D
// morph's nearest sites (Delaunay), whose points mesh_morph.cpp has validated.
#include "detail/point_search.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "detail/parallel.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;

// Site indices stand for their points in the tree, so that a search returns indices.
struct SiteMap {
  using key_type = std::size_t;
  using value_type = Point3;
  using reference = const Point3&;
  using category = boost::readable_property_map_tag;
  const std::vector<Point3>* points = nullptr;
  friend reference get(const SiteMap& m, std::size_t i) { return (*m.points)[i]; }
};

}  // namespace

std::vector<Tri> delaunay_faces(const std::vector<Vec2>& points) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
  Delaunay dt;
  Delaunay::Face_handle hint;
  // One point at a time in input order (no spatial sort), so that the triangles of cocircular
  // points depend on the input alone; a repeated point keeps its first index.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t before = dt.number_of_vertices();
    auto v = dt.insert(K::Point_2(points[i].x, points[i].y), hint);
    if (dt.number_of_vertices() > before) v->info() = int(i);
    hint = v->face();
  }
  std::vector<Tri> out;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return out;
}

Neighbours k_nearest(const std::vector<Vec3>& sites, const std::vector<Vec3>& queries, int k) {
  using Base = CGAL::Search_traits_3<K>;
  using Traits = CGAL::Search_traits_adapter<std::size_t, SiteMap, Base>;
  using Distance = CGAL::Distance_adapter<std::size_t, SiteMap, CGAL::Euclidean_distance<Base>>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits, Distance>;
  std::vector<Point3> pts;
  pts.reserve(sites.size());
  for (const Vec3& s : sites) pts.emplace_back(s[0], s[1], s[2]);
  SiteMap map{&pts};
  std::vector<std::size_t> ids(pts.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  Search::Tree tree(ids.begin(), ids.end(), Search::Tree::Splitter(), Traits(map));
  tree.build();  // before the parallel queries: the tree would otherwise build on first use
  Neighbours out{k, std::vector<int>(queries.size() * std::size_t(k)), std::vector<double>(queries.size() * std::size_t(k))};
  parallel_for(queries.size(), 256, [&](std::size_t q) {
    Search search(tree, Point3(queries[q][0], queries[q][1], queries[q][2]), unsigned(k), 0, true, Distance(map));
    std::vector<std::pair<double, std::size_t>> found;
    for (const auto& hit : search) found.emplace_back(hit.second, hit.first);
    std::sort(found.begin(), found.end());  // nearest first, equal distances in index order
    for (int j = 0; j < k; ++j) {
      out.index[q * std::size_t(k) + std::size_t(j)] = int(found[std::size_t(j)].second);
      out.distance[q * std::size_t(k) + std::size_t(j)] = std::sqrt(found[std::size_t(j)].first);
    }
  });
  return out;
}

std::vector<int> nearest_sites(const std::vector<Vec2>& sites, const std::vector<Vec2>& queries) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
  std::vector<std::pair<K::Point_2, int>> pts;
  for (std::size_t i = 0; i < sites.size(); ++i) pts.emplace_back(K::Point_2(sites[i].x, sites[i].y), int(i));
  Delaunay dt(pts.begin(), pts.end());
  std::vector<int> out;
  out.reserve(queries.size());
  Delaunay::Face_handle hint;  // queries come in mesh order, so the last answer is close by
  for (const Vec2& q : queries) {
    auto v = dt.nearest_vertex(K::Point_2(q.x, q.y), hint);
    out.push_back(v == nullptr ? -1 : v->info());
    if (v != nullptr) hint = v->face();
  }
  return out;
}

}  // namespace coremorph::detail
