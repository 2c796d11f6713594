// The parts of a region mesh and their boundary values (the design is in region_morph.hpp).
#include "detail/region_parts.hpp"

#include <algorithm>
#include <cmath>

#include "detail/graph_distance.hpp"
#include "detail/marching_distance.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

// Components of the absorbed and of the grown triangles, and of the core.
void label_parts(const RegionMesh& m, RegionParts& P) {
  const std::size_t nt = m.triangles.size();
  UnionFind uf(nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int n = m.neighbours[t][std::size_t(k)];
      if (n >= 0 && m.kind[std::size_t(n)] == m.kind[t]) uf.join(int(t), n);
    }
  P.of.assign(nt, -1);
  std::vector<int> part_of_root(nt, -1);  // a part, or -2 for a core component already counted
  for (std::size_t t = 0; t < nt; ++t) {
    int& part = part_of_root[std::size_t(uf.find(int(t)))];
    if (m.kind[t] == RegionPiece::Core) {
      if (part == -1) part = -2, ++P.core_components;
      continue;
    }
    if (part < 0) part = P.count++, P.absorbed.push_back(m.kind[t] == RegionPiece::Absorbed);
    P.of[t] = part;
  }
}

// The runs of a part's boundary vertices joined by rim edges it shares with the core (a lone
// vertex where it only touches the core is a run too).
ContactRuns contact_runs(const std::vector<Vec2>& points, const std::vector<char>& contact,
                         const std::vector<WeightedEdge>& rim, const std::vector<char>& on_core) {
  ContactRuns runs{std::vector<int>(points.size(), -1), {}, {}, {}};
  UnionFind joined(points.size());
  for (std::size_t k = 0; k < rim.size(); ++k)
    if (on_core[k] && contact[std::size_t(rim[k].a)] && contact[std::size_t(rim[k].b)])
      joined.join(rim[k].a, rim[k].b), runs.edges.push_back({rim[k].a, rim[k].b});
  std::vector<int> number(points.size(), -1);  // per union-find root: its run
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!contact[i]) continue;
    int& r = number[std::size_t(joined.find(int(i)))];
    if (r < 0) r = int(runs.length.size()), runs.length.push_back(0.0), runs.least.push_back(points[i]);
    runs.of[i] = r;
    if (lexicographically_less(points[i], runs.least[std::size_t(r)])) runs.least[std::size_t(r)] = points[i];
  }
  for (const auto& [a, b] : runs.edges) runs.length[std::size_t(runs.of[std::size_t(a)])] += distance(points[std::size_t(a)], points[std::size_t(b)]);
  return runs;
}

}  // namespace

int longest_run(const ContactRuns& runs) {
  int best = 0;
  for (int r = 1; r < int(runs.length.size()); ++r) {
    const double a = runs.length[std::size_t(r)], b = runs.length[std::size_t(best)];
    if (a > b * (1 + 1e-9) ||
        (a >= b * (1 - 1e-9) && lexicographically_less(runs.least[std::size_t(r)], runs.least[std::size_t(best)])))
      best = r;
  }
  return best;
}

PartBoundary part_boundary(const RegionMesh& m, const RegionParts& P, int p) {
  const auto& vs = P.vertices[std::size_t(p)];
  const auto& value = P.value[std::size_t(p)];
  PartBoundary b;
  b.contact.resize(vs.size());
  for (std::size_t i = 0; i < vs.size(); ++i) b.contact[i] = value[i] == 0.0, b.outer = b.outer || value[i] > 0.0;
  for (int v : vs) b.points.push_back(m.vertices[std::size_t(v)]);
  std::vector<char> on_core;  // per rim edge: a core triangle across it
  const auto& tris = P.triangles[std::size_t(p)];
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const auto& c = P.corners[std::size_t(p)][k];
    for (int e = 0; e < 3; ++e) {
      const int n = m.neighbours[std::size_t(tris[k])][std::size_t(e)];
      const int a = c[std::size_t((e + 1) % 3)], v = c[std::size_t((e + 2) % 3)];
      if (n < 0 || P.of[std::size_t(n)] != p)
        b.rim.push_back({a, v, 0.0}), on_core.push_back(n >= 0 && m.kind[std::size_t(n)] == RegionPiece::Core);
    }
  }
  b.runs = contact_runs(b.points, b.contact, b.rim, on_core);
  return b;
}

std::vector<double> outer_grades(const RegionParts& P, int p, const PartBoundary& b, int root_run, std::vector<double>* reach) {
  const auto& value = P.value[std::size_t(p)];
  std::vector<char> root(b.points.size(), 0);
  for (std::size_t i = 0; i < root.size(); ++i) root[i] = b.runs.of[i] == root_run;
  const std::vector<double> depth = marching_distances(b.points, P.corners[std::size_t(p)], root);
  const std::vector<double> raised =
      graph_distances(root.size(), b.rim, root, [&](double key, double, int to) { return std::max(key, depth[std::size_t(to)]); });
  double top = 0;
  for (std::size_t i = 0; i < root.size(); ++i)
    if (value[i] > 0.0 && std::isfinite(raised[i])) top = std::max(top, raised[i]);
  std::vector<double> grade(root.size(), NAN);
  for (std::size_t i = 0; i < root.size(); ++i)
    if (value[i] > 0.0) grade[i] = std::isfinite(raised[i]) && top > 0 ? std::clamp(raised[i] / top, 1e-12, 1.0) : 1.0;
  if (reach) {
    reach->resize(root.size());
    for (std::size_t i = 0; i < root.size(); ++i)
      (*reach)[i] = value[i] > 0.0 ? grade[i] : std::isfinite(depth[i]) && top > 0 ? std::min(depth[i] / top, 1.0) : 1.0;
  }
  return grade;
}

void root_part_at(RegionParts& P, int p, const PartBoundary& b, int root_run, const std::vector<double>& grade) {
  auto& value = P.value[std::size_t(p)];
  auto& far = P.far_run[std::size_t(p)];
  far.assign(value.size(), -1);
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i] > 0.0) value[i] = grade[i];
    const int run = b.runs.of[i];
    if (run >= 0) value[i] = run == root_run ? 0.0 : NAN, far[i] = run == root_run ? -1 : run - (run > root_run);
  }
  auto& edges = P.far_edges[std::size_t(p)];
  edges.clear();
  for (const auto& e : b.runs.edges)
    if (b.runs.of[std::size_t(e[0])] != root_run) edges.push_back(e);
}

// The part grows out of its root and retracts into it (u = 0 there): its longest core contact
// unless a pocket of A∪B asks for another (region_pockets.hpp). Its other core contacts are
// left free, so its level lines meet them square: a front fed from one end sweeps along a far
// contact instead of reaching all of it at once, which left a hairline slit of the frame open
// just before, and a stroke between two crossings grows from one of them with one front, not
// from both with two (each front's corners turn as much as a stroke's end).
// C_out's values: the distance from the root through the part, raised along the boundary to its
// running maximum from the root (a bottleneck path: the least over boundary paths from the root
// of the largest distance on them), over the part's largest (region_morph.hpp says why). The
// paths may cross free contacts, whose values the solve sets: kept off them, the boundary
// beyond a far contact kept 1, and a bowl between two contacts thinned along its outline into
// a strip of pixels.
void grade_outer_values(const RegionMesh& m, RegionParts& P, int p) {
  const PartBoundary b = part_boundary(m, P, p);
  if (!b.rooted()) return;
  const int root_run = longest_run(b.runs);
  root_part_at(P, p, b, root_run, outer_grades(P, p, b, root_run));
}

namespace {

// Per part its triangles, vertices, corners and boundary values, from P.of.
void collect_parts(const RegionMesh& m, RegionParts& P) {
  const std::size_t nt = m.triangles.size(), nv = m.vertices.size();
  // Per vertex: touches core, lies on the outside of A∪B; per (part, vertex): incident count.
  std::vector<char> core(nv, 0), outside(nv, 0);
  std::vector<int> degree(nv, 0);
  P.outline.clear();
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = m.triangles[t][std::size_t(k)];
      ++degree[std::size_t(v)];
      if (m.kind[t] == RegionPiece::Core) core[std::size_t(v)] = 1;
      if (m.neighbours[t][std::size_t(k)] < 0)  // the edge opposite corner k
        outside[std::size_t(m.triangles[t][std::size_t((k + 1) % 3)])] = 1,
            outside[std::size_t(m.triangles[t][std::size_t((k + 2) % 3)])] = 1, P.outline.push_back({int(t), k});
    }
  P.vertices.assign(std::size_t(P.count), {});
  P.value.assign(std::size_t(P.count), {});
  P.far_run.assign(std::size_t(P.count), {});
  P.far_edges.assign(std::size_t(P.count), {});
  std::vector<int> local_degree(nv, 0), stamp(nv, -1), slot(nv, -1);
  P.triangles.assign(std::size_t(P.count), {});
  P.corners.assign(std::size_t(P.count), {});
  for (std::size_t t = 0; t < nt; ++t)
    if (P.of[t] >= 0) P.triangles[std::size_t(P.of[t])].push_back(int(t));
  for (int p = 0; p < P.count; ++p) {
    auto& vs = P.vertices[std::size_t(p)];
    for (int t : P.triangles[std::size_t(p)]) {
      std::array<int, 3> local;
      for (int k = 0; k < 3; ++k) {
        const int v = m.triangles[std::size_t(t)][std::size_t(k)];
        if (stamp[std::size_t(v)] != p)
          stamp[std::size_t(v)] = p, local_degree[std::size_t(v)] = 0, slot[std::size_t(v)] = int(vs.size()), vs.push_back(v);
        ++local_degree[std::size_t(v)];
        local[std::size_t(k)] = slot[std::size_t(v)];
      }
      P.corners[std::size_t(p)].push_back(local);
    }
    auto& val = P.value[std::size_t(p)];
    for (int v : vs) {
      const bool interior = local_degree[std::size_t(v)] == degree[std::size_t(v)] && !outside[std::size_t(v)];
      val.push_back(interior ? NAN : core[std::size_t(v)] ? 0.0 : 1.0);
    }
  }
}

}  // namespace

RegionParts find_parts(const RegionMesh& m) {
  RegionParts P;
  label_parts(m, P);
  collect_parts(m, P);
  return P;
}

namespace {

// The triangles a split made from one, chained: a split of triangle t puts the triangle it adds
// at the head of t's chain. The triangle holding an edge of t's is t or one of its chain.
struct SplitChains {
  std::vector<int> next;
  // The triangle among t and its chain that holds the directed edge a → b, and its corner
  // opposite it; (-1, -1) if none does.
  std::pair<int, int> find(const RegionMesh& m, int t, int a, int b) const {
    for (int c = t; c >= 0; c = next[std::size_t(c)])
      for (int k = 0; k < 3; ++k) {
        const auto& v = m.triangles[std::size_t(c)];
        if (v[std::size_t((k + 1) % 3)] == a && v[std::size_t((k + 2) % 3)] == b) return {c, k};
      }
    return {-1, -1};
  }
  void split(int t, int added) {
    next.resize(std::max(next.size(), std::size_t(added) + 1), -1);
    next[std::size_t(added)] = next[std::size_t(t)], next[std::size_t(t)] = added;
  }
};

// Triangle t's neighbour across the edge opposite its corner k, told that its triangle there is
// now u.
void repoint(RegionMesh& m, int t, int k, int u) {
  const int n = m.neighbours[std::size_t(t)][std::size_t(k)];
  if (n < 0) return;
  for (int& back : m.neighbours[std::size_t(n)])
    if (back == t) back = u;
}

// A triangle split off triangle `from`: of its kind and part (part: per triangle).
int add_triangle(RegionMesh& m, std::vector<int>& part, std::array<int, 3> v, int from) {
  m.triangles.push_back(v), m.kind.push_back(m.kind[std::size_t(from)]), m.neighbours.push_back({-1, -1, -1});
  const int of = part[std::size_t(from)];
  part.push_back(of);
  return int(m.triangles.size()) - 1;
}

// The edge of triangle t opposite corner k split at its midpoint, with the triangle across it.
void split_edge(RegionMesh& m, std::vector<int>& part, SplitChains& chains, int t, int k) {
  const std::array<int, 3> a = m.triangles[std::size_t(t)];
  const int x = a[std::size_t(k)], u = a[std::size_t((k + 1) % 3)], v = a[std::size_t((k + 2) % 3)];
  const int n = m.neighbours[std::size_t(t)][std::size_t(k)];
  if (n < 0) return;
  const auto [n_check, kn] = chains.find(m, n, v, u);
  if (n_check != n) return;
  const int y = m.triangles[std::size_t(n)][std::size_t(kn)];
  const int mid = int(m.vertices.size());
  m.vertices.push_back(0.5 * (m.vertices[std::size_t(u)] + m.vertices[std::size_t(v)]));
  const auto tn = m.neighbours[std::size_t(t)], nn = m.neighbours[std::size_t(n)];
  const int t1 = add_triangle(m, part, {x, mid, v}, t), n1 = add_triangle(m, part, {y, mid, u}, n);
  repoint(m, t, (k + 1) % 3, t1);  // across v → x, and for n across u → y
  repoint(m, n, (kn + 1) % 3, n1);
  m.triangles[std::size_t(t)] = {x, u, mid}, m.triangles[std::size_t(n)] = {y, v, mid};
  m.neighbours[std::size_t(t)] = {n1, t1, tn[std::size_t((k + 2) % 3)]};
  m.neighbours[std::size_t(t1)] = {n, tn[std::size_t((k + 1) % 3)], t};
  m.neighbours[std::size_t(n)] = {t1, n1, nn[std::size_t((kn + 2) % 3)]};
  m.neighbours[std::size_t(n1)] = {t, nn[std::size_t((kn + 1) % 3)], n};
  chains.split(t, t1), chains.split(n, n1);
}

// Triangle t split at its centroid into three.
void split_triangle(RegionMesh& m, std::vector<int>& part, int t) {
  const std::array<int, 3> v = m.triangles[std::size_t(t)];
  const auto old = m.neighbours[std::size_t(t)];
  const int c = int(m.vertices.size());
  m.vertices.push_back((1.0 / 3.0) * (m.vertices[std::size_t(v[0])] + m.vertices[std::size_t(v[1])] + m.vertices[std::size_t(v[2])]));
  const int t1 = add_triangle(m, part, {v[1], v[2], c}, t), t2 = add_triangle(m, part, {v[2], v[0], c}, t);
  repoint(m, t, 0, t1), repoint(m, t, 1, t2);
  m.triangles[std::size_t(t)] = {v[0], v[1], c};
  m.neighbours[std::size_t(t)] = {t1, t2, old[2]};
  m.neighbours[std::size_t(t1)] = {t2, t, old[0]};
  m.neighbours[std::size_t(t2)] = {t, t1, old[1]};
}

}  // namespace

int split_flat_pieces(RegionMesh& m, RegionParts& P) {
  std::vector<double> value(m.vertices.size(), NAN);
  std::vector<std::array<int, 3>> chords;  // (t, u, v): the edge u → v, held by t when found
  std::vector<int> ears;
  for (int p = 0; p < P.count; ++p) {
    const auto& vs = P.vertices[std::size_t(p)];
    for (std::size_t i = 0; i < vs.size(); ++i) value[std::size_t(vs[i])] = P.value[std::size_t(p)][i];
    for (int t : P.triangles[std::size_t(p)]) {
      const auto& tri = m.triangles[std::size_t(t)];
      const double a = value[std::size_t(tri[0])], b = value[std::size_t(tri[1])], c = value[std::size_t(tri[2])];
      if (a == b && b == c) ears.push_back(t);  // NaN never compares equal: interior corners are never ears
      for (int k = 0; k < 3; ++k) {
        const int n = m.neighbours[std::size_t(t)][std::size_t(k)];
        const int u = tri[std::size_t((k + 1) % 3)], v = tri[std::size_t((k + 2) % 3)];
        if (n > t && P.of[std::size_t(n)] == p && value[std::size_t(u)] == value[std::size_t(v)]) chords.push_back({t, u, v});
      }
    }
  }
  if (chords.empty() && ears.empty()) return 0;
  const std::size_t before = m.vertices.size(), triangles = m.triangles.size();
  SplitChains chains{std::vector<int>(triangles, -1)};
  std::vector<char> touched(triangles, 0);
  for (const auto& [first, u, v] : chords) {
    const auto [t, k] = chains.find(m, first, u, v);
    if (t < 0) continue;
    touched[std::size_t(first)] = 1;
    const int n = m.neighbours[std::size_t(t)][std::size_t(k)];
    if (n >= 0 && std::size_t(n) < triangles) touched[std::size_t(n)] = 1;
    split_edge(m, P.of, chains, t, k);
  }
  for (int t : ears) {
    // A sliver (three points of one straight run of the outline) would split into triangles of
    // no area; its flat field shows nothing anyone sees.
    const auto& v = m.triangles[std::size_t(t)];
    const Vec2 a = m.vertices[std::size_t(v[0])], b = m.vertices[std::size_t(v[1])], c = m.vertices[std::size_t(v[2])];
    const double longest = std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)});
    if (!touched[std::size_t(t)] && cross(b - a, c - a) > 1e-3 * longest) split_triangle(m, P.of, t);
  }
  collect_parts(m, P);  // the parts are the same: each added triangle is in the part it split
  return int(m.vertices.size() - before);
}

}  // namespace coremorph::detail
