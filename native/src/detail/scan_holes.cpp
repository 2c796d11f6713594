#include "detail/scan_holes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace coremorph::detail {

std::vector<BoundaryLoop> boundary_loops(const FaceScan& scan) {
  // Half-edges bucketed by their lower vertex (counting sort, linear time): an undirected
  // edge that one triangle alone uses is a border. Buckets hold a few edges each.
  const std::size_t nv = scan.vertices.size(), nh = 3 * scan.faces.size();
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const Tri& t : scan.faces)
    for (int k = 0; k < 3; ++k) ++start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), bucket(nh);
  for (std::size_t h = 0; h < nh; ++h) {
    const Tri& t = scan.faces[h / 3];
    const int k = int(h % 3);
    bucket[fill[std::size_t(std::min(t[k], t[(k + 1) % 3]))]++] = std::uint32_t(h);
  }
  auto other = [&](std::uint32_t h) {
    const Tri& t = scan.faces[h / 3];
    return std::max(t[h % 3], t[(h % 3 + 1) % 3]);
  };
  struct HalfEdge { int from, to; Vec2 uv; bool used; };
  std::vector<HalfEdge> edges;
  std::unordered_multimap<int, std::size_t> outgoing;
  const bool has_uv = scan.corner_uvs.size() == scan.faces.size();
  for (std::size_t v = 0; v < nv; ++v)
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      int uses = 0;
      for (std::uint32_t j = start[v]; j < start[v + 1]; ++j) uses += other(bucket[j]) == other(bucket[i]);
      if (uses != 1) continue;
      const std::uint32_t h = bucket[i];
      const Tri& t = scan.faces[h / 3];
      const int k = int(h % 3);
      outgoing.emplace(t[k], edges.size());
      edges.push_back({t[k], t[(k + 1) % 3], has_uv ? scan.corner_uvs[h / 3][k] : Vec2{}, false});
    }
  std::vector<BoundaryLoop> loops;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (edges[start].used) continue;
    BoundaryLoop loop;
    std::size_t e = start;
    while (true) {
      HalfEdge& h = edges[e];
      h.used = true;
      loop.vertices.push_back(h.from);
      if (has_uv) loop.uvs.push_back(h.uv);
      const Vec3 &p = scan.vertices[std::size_t(h.from)], &q = scan.vertices[std::size_t(h.to)];
      loop.length += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      std::size_t next = edges.size();
      for (auto [it, end] = outgoing.equal_range(h.to); it != end; ++it)
        if (!edges[it->second].used) { next = it->second; break; }
      if (next == edges.size()) break;  // closed (or an inconsistently oriented border ends here)
      e = next;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<BoundaryLoop> hole_loops(const FaceScan& scan) {
  std::vector<BoundaryLoop> loops = boundary_loops(scan);
  if (loops.size() <= 1) return {};
  auto border = std::max_element(loops.begin(), loops.end(), [](const BoundaryLoop& a, const BoundaryLoop& b) { return a.length < b.length; });
  loops.erase(border);
  return loops;
}

std::vector<char> inside_any(const std::vector<Vec2>& points, const std::vector<std::vector<Vec2>>& polygons) {
  std::vector<char> inside(points.size(), 0);
  for (const std::vector<Vec2>& poly : polygons) {
    if (poly.size() < 3) continue;
    Vec2 lo = poly[0], hi = poly[0];
    for (Vec2 p : poly) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec2 q = points[i];
      if (inside[i] || q.x < lo.x || q.x > hi.x || q.y < lo.y || q.y > hi.y) continue;
      bool in = false;
      for (std::size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++)
        if ((poly[a].y > q.y) != (poly[b].y > q.y) &&
            q.x < poly[b].x + (q.y - poly[b].y) * (poly[a].x - poly[b].x) / (poly[a].y - poly[b].y))
          in = !in;
      inside[i] = in;
    }
  }
  return inside;
}

}  // namespace coremorph::detail
