// The soup-level checks of the 3D morph's inputs, before any CGAL algorithm sees them. No
// CGAL here: these are counts over indices and positions.
#include "detail/mesh_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>

#include "coremorph/errors.hpp"
#include "detail/coordinate_range.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {

std::string counted(std::size_t n, const char* what) {
  std::string word(what);
  if (n != 1) {
    const std::string vertex = "vertex";  // the one irregular plural the messages use
    const bool irregular = word.size() >= vertex.size() && word.compare(word.size() - vertex.size(), vertex.size(), vertex) == 0;
    word = irregular ? word.substr(0, word.size() - 2) + "ices" : word + "s";
  }
  return std::to_string(n) + " " + word;
}

// The soup-level checks, in the order that makes each message meaningful.
void check_soup(const TriangleMesh& m, const std::string& which) {
  if (m.vertices.empty() || m.faces.empty()) throw InputError(which + " mesh is empty");
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (double c : m.vertices[i])
      if (!std::isfinite(c)) {
        std::ostringstream s;
        s << which << " mesh has a non-finite coordinate at vertex " << i;
        throw InputError(s.str());
      }
  {
    double max_abs = 0, extent = 0;
    for (int k = 0; k < 3; ++k) {
      double lo = m.vertices[0][k], hi = lo;
      for (const Vec3& v : m.vertices) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
      max_abs = std::max({max_abs, std::abs(lo), std::abs(hi)});
      extent = std::max(extent, hi - lo);
    }
    check_coordinate_range(max_abs, extent, which + " mesh");
  }
  const int n = int(m.vertices.size());
  std::size_t degenerate = 0;
  for (std::size_t k = 0; k < m.faces.size(); ++k) {
    const Tri& f = m.faces[k];
    for (int i : f)
      if (i < 0 || i >= n) {
        std::ostringstream s;
        s << which << " mesh: face " << k << " refers to vertex " << i << ", but there are " << n << " vertices";
        throw InputError(s.str());
      }
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || (cx == 0 && cy == 0 && cz == 0)) ++degenerate;
  }
  if (degenerate) throw InputError(which + " mesh has " + counted(degenerate, "degenerate face") + " (zero area)");
}

// Boundary and non-manifold edge counts.
std::pair<std::size_t, std::size_t> edge_defects(const TriangleMesh& m) {
  // Directed edges as sorted 64-bit keys: closedness, manifoldness and orientation in one pass.
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * m.faces.size());
  for (const Tri& f : m.faces)
    for (int e = 0; e < 3; ++e) {
      std::uint64_t a = std::uint32_t(f[e]), b = std::uint32_t(f[(e + 1) % 3]);
      keys.push_back(std::min(a, b) << 33 | std::max(a, b) << 1 | (a > b ? 1u : 0u));
    }
  std::sort(keys.begin(), keys.end());
  std::size_t boundary = 0, nonmanifold = 0;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && (keys[j] >> 1) == (keys[i] >> 1)) ++j;
    if (j - i == 1) ++boundary;
    if (j - i > 2) ++nonmanifold;
    i = j;
  }
  return {boundary, nonmanifold};
}

void check_topology(const TriangleMesh& m, const std::string& which) {
  auto [boundary, nonmanifold] = edge_defects(m);
  if (boundary) throw InputError(which + " mesh is not closed: " + counted(boundary, "boundary edge"));
  if (nonmanifold)
    throw InputError(which + " mesh is not 2-manifold: " + counted(nonmanifold, "edge") + " shared by more than two faces");
}

// Edges walked twice in one direction: their two faces disagree on orientation.
std::size_t misoriented_edges(const TriangleMesh& m) {
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * m.faces.size());
  for (const Tri& f : m.faces)
    for (int e = 0; e < 3; ++e) directed.push_back(std::uint64_t(std::uint32_t(f[e])) << 32 | std::uint32_t(f[(e + 1) % 3]));
  std::sort(directed.begin(), directed.end());
  std::size_t bad = 0;
  for (std::size_t i = 1; i < directed.size(); ++i) bad += directed[i] == directed[i - 1];
  return bad;
}

// Vertices whose faces form more than one fan (a closed, edge-manifold soup is assumed).
// Each face corner joins the vertex's two incident edges in that face; a vertex is manifold
// when all its edge incidences end up in one set.
std::size_t nonmanifold_vertices(const TriangleMesh& m) {
  const std::size_t nf = m.faces.size();
  std::vector<std::uint64_t> inc;  // (vertex << 32 | other end), one per corner side
  inc.reserve(6 * nf);
  for (const Tri& f : m.faces)
    for (int e = 0; e < 3; ++e) {
      std::uint64_t v = std::uint32_t(f[e]);
      inc.push_back(v << 32 | std::uint32_t(f[(e + 1) % 3]));
      inc.push_back(v << 32 | std::uint32_t(f[(e + 2) % 3]));
    }
  std::vector<std::uint64_t> keys = inc;
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  auto id = [&](std::uint64_t k) { return int(std::lower_bound(keys.begin(), keys.end(), k) - keys.begin()); };
  UnionFind sets(keys.size());
  auto find = [&](int x) { return sets.find(x); };
  for (std::size_t c = 0; c < inc.size(); c += 2) sets.join(id(inc[c]), id(inc[c + 1]));
  std::size_t bad = 0;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    int root = find(int(i));
    bool split = false;
    while (j < keys.size() && (keys[j] >> 32) == (keys[i] >> 32)) split |= find(int(j)) != root, ++j;
    bad += split;
    i = j;
  }
  return bad;
}

// Shells of a closed soup (union-find over face vertices).
std::size_t shell_count(const TriangleMesh& m) {
  UnionFind sets(m.vertices.size());
  for (const Tri& f : m.faces) sets.join(f[1], f[0]), sets.join(f[2], f[0]);
  std::size_t n = 0;
  std::vector<char> used(m.vertices.size(), 0);
  for (const Tri& f : m.faces) used[f[0]] = 1;
  for (std::size_t v = 0; v < used.size(); ++v) n += used[v] && sets.find(int(v)) == int(v);
  return n;
}

// Safe repair: vertices with bit-identical coordinates become one (STL-style soups give every
// face its own copies). Unused vertices are dropped. Returns the number merged away.
std::size_t weld_identical_vertices(TriangleMesh& m) {
  std::vector<int> order(m.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.vertices[a] < m.vertices[b]; });
  std::vector<int> remap(m.vertices.size());
  std::vector<Vec3> kept;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || m.vertices[order[k]] != m.vertices[order[k - 1]]) kept.push_back(m.vertices[order[k]]);
    remap[order[k]] = int(kept.size()) - 1;
  }
  std::size_t merged = m.vertices.size() - kept.size();
  if (merged == 0) return 0;
  for (Tri& f : m.faces)
    for (int& i : f) i = remap[i];
  m.vertices = std::move(kept);
  return merged;
}

TriangleMesh checked_soup(const TriangleMesh& input, const std::string& which, std::vector<std::string>& repairs) {
  check_soup(input, which);  // finite coordinates, index range, degenerate faces
  TriangleMesh in = input;
  // An open soup whose vertices repeat (STL style) is welded; a closed one is left alone, so
  // that touching shells are not fused into a non-manifold mesh.
  if (edge_defects(in).first > 0) {
    TriangleMesh welded = in;
    if (std::size_t merged = weld_identical_vertices(welded); merged > 0 && edge_defects(welded) == std::make_pair<std::size_t, std::size_t>(0, 0)) {
      in = std::move(welded);
      repairs.push_back(which + " mesh: merged " + counted(merged, "duplicate vertex") + " at identical positions");
    }
  }
  check_topology(in, which);
  return in;
}

}  // namespace coremorph::detail
