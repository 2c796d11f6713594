// The parts of a corefined pair and their boundary values (design in solid_parts.hpp). CGAL's
// AABB tree measures the distance of chainless skins to the part's inner surface.
#include "detail/solid_parts.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <unordered_map>

#include "coremorph/errors.hpp"
#include "detail/close_points.hpp"
#include "detail/mesh_box.hpp"
#include "detail/parallel.hpp"
#include "detail/skin_distance.hpp"
#include "detail/tet_faces.hpp"
#include "detail/union_find.hpp"

namespace coremorph::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Points closer than this share of the pair's diagonal are one point (see close_points).
constexpr double kWeldDistance = 1e-10;

double signed_volume(const std::vector<Vec3>& p, const std::vector<Tri>& faces) {
  double v = 0;
  for (const Tri& f : faces) {
    const Vec3 &a = p[std::size_t(f[0])], &b = p[std::size_t(f[1])], &c = p[std::size_t(f[2])];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

// Generalized winding number of a closed triangle set at q (solid angles over 4π).
double winding(const std::vector<Vec3>& p, const std::vector<Tri>& faces, const Vec3& q) {
  double sum = 0;
  for (const Tri& f : faces) {
    double a[3], b[3], c[3];
    for (std::size_t k = 0; k < 3; ++k)
      a[k] = p[std::size_t(f[0])][k] - q[k], b[k] = p[std::size_t(f[1])][k] - q[k], c[k] = p[std::size_t(f[2])][k] - q[k];
    const double la = std::hypot(a[0], a[1], a[2]), lb = std::hypot(b[0], b[1], b[2]), lc = std::hypot(c[0], c[1], c[2]);
    const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], ac = a[0] * c[0] + a[1] * c[1] + a[2] * c[2],
                 bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    sum += 2 * std::atan2(det, la * lb * lc + ab * lc + ac * lb + bc * la);
  }
  return sum / (4 * M_PI);
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Components of a face set joined across shared edges.
std::vector<int> face_components(const std::vector<Tri>& faces, int& count) {
  UnionFind uf(faces.size());
  std::unordered_map<std::uint64_t, int> first;
  first.reserve(2 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = first.emplace(edge_key(faces[f][std::size_t(k)], faces[f][std::size_t((k + 1) % 3)]), int(f));
      if (!fresh) uf.join(int(f), it->second);
    }
  std::vector<int> root(faces.size(), -1), out(faces.size());
  count = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    int& r = root[std::size_t(uf.find(int(f)))];
    if (r < 0) r = count++;
    out[f] = r;
  }
  return out;
}

struct Boundary {  // the faces that bound one kind of part
  std::vector<Tri> faces;
  std::vector<PartFace> kind;
  std::vector<int> source;
  void add(Tri f, PartFace k, int s, bool flip) {
    if (flip) std::swap(f[1], f[2]);
    faces.push_back(f), kind.push_back(k), source.push_back(s);
  }
  // Faces that welding made twins of each other: facing apart they enclose nothing (both go),
  // facing alike one stays.
  void drop_twins() {
    std::unordered_map<FaceKey, std::vector<std::size_t>, FaceKeyHash> at;
    for (std::size_t f = 0; f < faces.size(); ++f) at[sorted_key(faces[f])].push_back(f);
    std::vector<char> gone(faces.size(), 0);
    for (const auto& [key, list] : at)
      for (std::size_t i = 0; i < list.size(); ++i)
        for (std::size_t j = i + 1; j < list.size() && !gone[list[i]]; ++j) {
          if (gone[list[j]]) continue;
          const bool alike = same_orientation(faces[list[i]], faces[list[j]]);
          gone[list[j]] = 1;
          if (!alike) gone[list[i]] = 1;
        }
    Boundary kept;
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (!gone[f]) kept.faces.push_back(faces[f]), kept.kind.push_back(kind[f]), kept.source.push_back(source[f]);
    *this = std::move(kept);
  }
};

// Whether a face is flat to rounding: its area against its longest edge's square.
bool collinear(const std::vector<Vec3>& P, const Tri& f, int& longest) {
  double best = -1, e2[3];
  for (int k = 0; k < 3; ++k) {
    const Vec3 &a = P[std::size_t(f[std::size_t(k)])], &b = P[std::size_t(f[std::size_t((k + 1) % 3)])];
    e2[k] = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]);
    if (e2[k] > best) best = e2[k], longest = k;
  }
  const Vec3 &a = P[std::size_t(f[0])], &b = P[std::size_t(f[1])], &c = P[std::size_t(f[2])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n2 = std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) + std::pow(u[0] * v[1] - u[1] * v[0], 2);
  return n2 <= 1e-24 * best * best;
}

// Corefinement can leave a face whose corners are collinear after rounding (its third corner on
// its longest edge), where shapes meet symmetrically; TetGen cannot mesh it. Each goes, and its
// neighbour across that edge is split at the corner: the same surface, with the same sources.
void drop_flat_faces(const std::vector<Vec3>& P, Boundary& b) {
  for (int round = 0; round < 8; ++round) {
    std::unordered_map<std::uint64_t, std::size_t> across;  // directed edge (a → b) → its face
    for (std::size_t f = 0; f < b.faces.size(); ++f)
      for (int k = 0; k < 3; ++k)
        across[(std::uint64_t(std::uint32_t(b.faces[f][std::size_t(k)])) << 32) | std::uint32_t(b.faces[f][std::size_t((k + 1) % 3)])] = f;
    std::vector<char> gone(b.faces.size(), 0);
    std::vector<std::pair<std::size_t, Tri>> added;  // (the neighbour's index for its kind and source, face)
    bool any = false;
    for (std::size_t f = 0; f < b.faces.size(); ++f) {
      int k = 0;
      if (gone[f] || !collinear(P, b.faces[f], k)) continue;
      const int x = b.faces[f][std::size_t(k)], y = b.faces[f][std::size_t((k + 1) % 3)], c = b.faces[f][std::size_t((k + 2) % 3)];
      auto it = across.find((std::uint64_t(std::uint32_t(y)) << 32) | std::uint32_t(x));
      if (it == across.end() || gone[it->second] || it->second == f) continue;
      const Tri& n = b.faces[it->second];
      const int d = n[0] + n[1] + n[2] - x - y;  // the neighbour (y, x, d), in some rotation
      gone[f] = gone[it->second] = 1, any = true;
      added.push_back({it->second, Tri{y, c, d}});
      added.push_back({it->second, Tri{c, x, d}});
    }
    if (!any) return;
    Boundary kept;
    for (std::size_t f = 0; f < b.faces.size(); ++f)
      if (!gone[f]) kept.faces.push_back(b.faces[f]), kept.kind.push_back(b.kind[f]), kept.source.push_back(b.source[f]);
    for (const auto& [from, face] : added) kept.faces.push_back(face), kept.kind.push_back(b.kind[from]), kept.source.push_back(b.source[from]);
    b = std::move(kept);
  }
}

// Whether every edge of the faces is used once in each direction. Welding nearly coincident
// surfaces leaves open debris (a face whose twin went to the faces that A and B share).
bool closed(const std::vector<Tri>& faces) {
  std::unordered_map<std::uint64_t, int> balance;
  for (const Tri& f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      balance[edge_key(a, b)] += a < b ? 1 : -1;
    }
  return std::all_of(balance.begin(), balance.end(), [](const auto& e) { return e.second == 0; });
}

// Shells of one kind's boundary, grouped into parts: each outer shell (positive volume) is a
// part, and each cavity shell (negative) belongs to the smallest outer shell around it.
std::vector<SolidPart> group_parts(const std::vector<Vec3>& points, Boundary all, bool absorbed, double tiny) {
  all.drop_twins();
  drop_flat_faces(points, all);
  int shells = 0;
  const std::vector<int> shell_of = face_components(all.faces, shells);
  std::vector<std::vector<Tri>> shell_faces(static_cast<std::size_t>(shells));
  for (std::size_t f = 0; f < all.faces.size(); ++f) shell_faces[std::size_t(shell_of[f])].push_back(all.faces[f]);
  std::vector<double> volume(static_cast<std::size_t>(shells));
  for (int s = 0; s < shells; ++s)
    volume[std::size_t(s)] = closed(shell_faces[std::size_t(s)]) ? signed_volume(points, shell_faces[std::size_t(s)]) : 0.0;
  std::vector<int> part_of(std::size_t(shells), -1);
  std::vector<SolidPart> parts;
  for (int s = 0; s < shells; ++s)
    if (volume[std::size_t(s)] > tiny) part_of[std::size_t(s)] = int(parts.size()), parts.emplace_back();
  for (int s = 0; s < shells; ++s) {
    if (volume[std::size_t(s)] >= -tiny) continue;
    const Tri& f = shell_faces[std::size_t(s)][0];
    Vec3 q{};
    for (int v : f)
      for (std::size_t k = 0; k < 3; ++k) q[k] += points[std::size_t(v)][k] / 3;
    int best = -1;
    for (int o = 0; o < shells; ++o)
      if (part_of[std::size_t(o)] >= 0 && (best < 0 || volume[std::size_t(o)] < volume[std::size_t(best)]) &&
          winding(points, shell_faces[std::size_t(o)], q) > 0.5)
        best = o;
    if (best >= 0) part_of[std::size_t(s)] = part_of[std::size_t(best)];
  }
  for (std::size_t f = 0; f < all.faces.size(); ++f) {
    const int p = part_of[std::size_t(shell_of[f])];
    if (p < 0) continue;  // a shell of no volume (a sliver where the surfaces nearly coincide), or open
    SolidPart& part = parts[std::size_t(p)];
    part.faces.push_back(all.faces[f]), part.kind.push_back(all.kind[f]), part.source.push_back(all.source[f]);
  }
  for (SolidPart& part : parts) part.absorbed = absorbed, part.volume = signed_volume(points, part.faces);
  return parts;
}

// Distances to a part's inner and contact faces (where it starts from), for skins that touch none.
class InnerSurface {
 public:
  InnerSurface(const std::vector<Vec3>& points, const SolidPart& part) {
    for (std::size_t f = 0; f < part.faces.size(); ++f) {
      if (part.kind[f] == PartFace::Skin) continue;
      const auto& t = part.faces[f];
      auto at = [&](int k) { const Vec3& v = points[std::size_t(t[std::size_t(k)])]; return K::Point_3(v[0], v[1], v[2]); };
      const K::Triangle_3 tri(at(0), at(1), at(2));
      if (!tri.is_degenerate()) triangles_.push_back(tri);
    }
    if (triangles_.empty()) return;
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();  // both trees before the queries, which run side by side
    tree_.accelerate_distance_queries();
  }
  bool empty() const { return triangles_.empty(); }
  std::vector<double> distances(const std::vector<Vec3>& queries) const {
    constexpr std::size_t kQueriesPerTask = 2048;
    std::vector<double> out(queries.size());
    parallel_for(queries.size(), kQueriesPerTask, [&](std::size_t i) {
      const Vec3& q = queries[i];
      out[i] = std::sqrt(tree_.squared_distance(K::Point_3(q[0], q[1], q[2])));
    });
    return out;
  }

 private:
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::const_iterator>>>;
  std::vector<K::Triangle_3> triangles_;
  Tree tree_;
};

// The geodesic distance's weight in a skin's measure; the rest is the straight distance to the
// part's inner surface. The geodesic alone reveals the far side of a thick part late, though the
// core lies just inside it, and the part's cap is then most of the frame; the straight distance
// alone is flat where the skin runs alongside the core, and reveals it all at once. Half is the
// least weight at which the measure never falls along a geodesic from the chains (the straight
// distance changes by at most the way walked), so no patch of skin is revealed before the skin
// between it and its chains.
constexpr double kGeodesicWeight = 0.5;

// The values on one part's skin, as (point, value): its measure of the way from the chains (the
// points whose value is 0), over the part's largest.
std::vector<std::pair<int, double>> skin_values(const std::vector<Vec3>& points, const SolidPart& part,
                                                const std::vector<double>& value) {
  std::vector<Tri> skin;
  for (std::size_t f = 0; f < part.faces.size(); ++f)
    if (part.kind[f] == PartFace::Skin) skin.push_back(part.faces[f]);
  int components = 0;
  const std::vector<int> comp = face_components(skin, components);
  const InnerSurface inner(points, part);
  std::vector<std::vector<double>> dist(static_cast<std::size_t>(components));
  std::vector<std::vector<int>> global(static_cast<std::size_t>(components));
  double largest = 0;
  for (int c = 0; c < components; ++c) {
    std::unordered_map<int, int> local;
    std::vector<Vec3> p;
    std::vector<Tri> faces;
    std::vector<char> source;
    auto& ids = global[std::size_t(c)];
    for (std::size_t f = 0; f < skin.size(); ++f) {
      if (comp[f] != c) continue;
      Tri t{};
      for (std::size_t k = 0; k < 3; ++k) {
        auto [it, fresh] = local.emplace(skin[f][k], int(p.size()));
        if (fresh) p.push_back(points[std::size_t(skin[f][k])]), ids.push_back(skin[f][k]), source.push_back(value[std::size_t(skin[f][k])] == 0);
        t[k] = it->second;
      }
      faces.push_back(t);
    }
    if (std::any_of(source.begin(), source.end(), [](char s) { return s != 0; })) {
      std::vector<double>& d = dist[std::size_t(c)];
      d = geodesic_distances(p, faces, source);
      if (!inner.empty()) {
        const std::vector<double> straight = inner.distances(p);
        for (std::size_t i = 0; i < d.size(); ++i) d[i] = kGeodesicWeight * d[i] + (1 - kGeodesicWeight) * straight[i];
      }
    } else if (!inner.empty()) {
      // No chain on this skin (it lies around the other solid): it is revealed nearest first,
      // by the straight distance to the part's inner surface.
      dist[std::size_t(c)] = inner.distances(p);
    }
    for (double d : dist[std::size_t(c)]) largest = std::max(largest, d);
  }
  std::vector<std::pair<int, double>> out;
  for (int c = 0; c < components; ++c) {
    const auto& ids = global[std::size_t(c)];
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (value[std::size_t(ids[i])] == 0) continue;
      // Above 0 strictly: a skin vertex at 0 would be part of the start, a flat sliver.
      out.emplace_back(ids[i], dist[std::size_t(c)].empty() || !(largest > 0)
                                   ? 1.0
                                   : std::clamp(dist[std::size_t(c)][i] / largest, 1e-9, 1.0));
    }
  }
  return out;
}


// A skin face whose three corners lie on chains (a sliver that corefinement leaves between two
// runs of a chain) would be revealed whole at the start, a flake of B's skin on A: it is split
// at its centroid, a skin point whose distance the skin's measure gives.
void split_chain_skin_faces(SolidParts& out) {
  for (SolidPart& p : out.parts) {
    const std::size_t n = p.faces.size();
    for (std::size_t f = 0; f < n; ++f) {
      const Tri t = p.faces[f];
      if (p.kind[f] != PartFace::Skin || !(out.value[std::size_t(t[0])] == 0 && out.value[std::size_t(t[1])] == 0 &&
                                           out.value[std::size_t(t[2])] == 0))
        continue;
      const int mid = int(out.points.size());
      Vec3 c{0, 0, 0};
      for (int v : t)
        for (std::size_t d = 0; d < 3; ++d) c[d] += out.points[std::size_t(v)][d] / 3;
      out.points.push_back(c);
      out.value.push_back(std::numeric_limits<double>::quiet_NaN());
      p.faces[f] = {t[0], t[1], mid};
      for (const Tri& g : {Tri{t[1], t[2], mid}, Tri{t[2], t[0], mid}})
        p.faces.push_back(g), p.kind.push_back(PartFace::Skin), p.source.push_back(p.source[f]);
    }
  }
}

// Welds A's and B's vertices into out.points (chain points are bit-identical in both, and
// corefinement leaves near-duplicates within kWeldDistance): A's ids are returned, B's kept.
std::vector<int> weld_inputs(const CorefinedPair& cp, SolidParts& out) {
  std::vector<Vec3> all = cp.A.vertices;
  all.insert(all.end(), cp.B.vertices.begin(), cp.B.vertices.end());
  const std::vector<int> rep = close_points(all, kWeldDistance * bounding_box({&cp.A, &cp.B}).diagonal());
  std::vector<int> id(all.size(), -1);
  for (std::size_t i = 0; i < all.size(); ++i) {
    int& r = id[std::size_t(rep[i])];
    if (r < 0) r = int(out.points.size()), out.points.push_back(all[std::size_t(rep[i])]);
    id[i] = r;
  }
  out.of_b.assign(id.begin() + std::ptrdiff_t(cp.A.vertices.size()), id.end());
  return std::vector<int>(id.begin(), id.begin() + std::ptrdiff_t(cp.A.vertices.size()));
}

// Every welded face of A and B into the boundary of the absorbed or grown parts, or into the
// fixed faces (the shared ones that bound both the core and A∪B).
void sort_faces(const CorefinedPair& cp, const std::vector<int>& of_a, SolidParts& out, Boundary& absorbed, Boundary& grown) {
  auto welded_a = [&](const Tri& f) { return Tri{of_a[std::size_t(f[0])], of_a[std::size_t(f[1])], of_a[std::size_t(f[2])]}; };
  auto welded_b = [&](const Tri& f) { return Tri{out.of_b[std::size_t(f[0])], out.of_b[std::size_t(f[1])], out.of_b[std::size_t(f[2])]}; };
  auto collapsed = [](const Tri& f) { return f[0] == f[1] || f[1] == f[2] || f[0] == f[2]; };
  // Shared faces: A's and B's copies of a coplanar overlap, matched by their corners; facing
  // the same way they bound the core and A∪B, facing apart they are a contact.
  std::map<std::array<int, 3>, int> shared_b;
  for (std::size_t f = 0; f < cp.B.faces.size(); ++f)
    if (cp.side_b[f] == kShared) {
      Tri t = welded_b(cp.B.faces[f]);
      if (collapsed(t)) continue;
      std::sort(t.begin(), t.end());
      shared_b.emplace(t, int(f));
    }
  for (std::size_t f = 0; f < cp.A.faces.size(); ++f) {
    const Tri t = welded_a(cp.A.faces[f]);
    if (collapsed(t)) continue;
    switch (cp.side_a[f]) {
      case kOutside: absorbed.add(t, PartFace::Skin, int(f), false); break;
      case kInside: grown.add(t, PartFace::Inner, int(f), true); break;
      case kShared: {
        Tri key = t;
        std::sort(key.begin(), key.end());
        auto it = shared_b.find(key);
        const bool contact = it != shared_b.end() && !same_orientation(t, welded_b(cp.B.faces[std::size_t(it->second)]));
        if (contact) {
          absorbed.add(t, PartFace::Contact, int(f), false);
          grown.add(welded_b(cp.B.faces[std::size_t(it->second)]), PartFace::Contact, it->second, false);
        } else {
          out.fixed_faces.push_back(t), out.fixed_source.push_back(int(f));
        }
        break;
      }
    }
  }
  for (std::size_t f = 0; f < cp.B.faces.size(); ++f) {
    const Tri t = welded_b(cp.B.faces[f]);
    if (collapsed(t)) continue;
    if (cp.side_b[f] == kOutside) grown.add(t, PartFace::Skin, int(f), false);
    else if (cp.side_b[f] == kInside) absorbed.add(t, PartFace::Inner, int(f), true);
    // A shared face of B without an exact twin in A lies in a coplanar overlap that the two
    // meshes triangulate apart: A's faces show it.
  }
}

// The growth field's starts on the parts' boundaries: 0 on chains and inner faces, 1 on the
// skin until measure_skins.
void set_starts(SolidParts& out) {
  out.value.assign(out.points.size(), std::numeric_limits<double>::quiet_NaN());
  for (const SolidPart& p : out.parts)
    for (std::size_t f = 0; f < p.faces.size(); ++f)
      if (p.kind[f] != PartFace::Skin)
        for (int v : p.faces[f]) out.value[std::size_t(v)] = 0;
  split_chain_skin_faces(out);
  for (const SolidPart& p : out.parts)
    for (std::size_t f = 0; f < p.faces.size(); ++f)
      if (p.kind[f] == PartFace::Skin)
        for (int v : p.faces[f])
          if (std::isnan(out.value[std::size_t(v)])) out.value[std::size_t(v)] = 1;
}
}  // namespace

void measure_skins(SolidParts& out) {
  std::vector<std::vector<std::pair<int, double>>> skins(out.parts.size());
  parallel_for(out.parts.size(), 1, [&](std::size_t p) { skins[p] = skin_values(out.points, out.parts[p], out.value); });
  // A vertex where two parts' skins touch takes the lesser value, in part order.
  std::vector<char> set(out.points.size(), 0);
  for (std::size_t p = 0; p < skins.size(); ++p) {
    for (auto [v, g] : skins[p]) {
      double& x = out.value[std::size_t(v)];
      x = set[std::size_t(v)] ? std::min(x, g) : g, set[std::size_t(v)] = 1;
    }
  }
}

SolidParts solid_parts(const CorefinedPair& cp) {
  SolidParts out;
  const std::vector<int> of_a = weld_inputs(cp, out);
  Boundary absorbed, grown;
  sort_faces(cp, of_a, out, absorbed, grown);
  const double volume_a = signed_volume(cp.A.vertices, cp.A.faces);
  const double tiny = 1e-12 * std::max(volume_a, signed_volume(cp.B.vertices, cp.B.faces));
  out.parts = group_parts(out.points, absorbed, true, tiny);
  std::vector<SolidPart> more = group_parts(out.points, grown, false, tiny);
  out.parts.insert(out.parts.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  double absorbed_volume = 0, grown_volume = 0;
  for (const SolidPart& p : out.parts) (p.absorbed ? absorbed_volume : grown_volume) += p.volume;
  out.core_volume = volume_a - absorbed_volume;
  out.union_volume = volume_a + grown_volume;
  if (!(out.core_volume > 1e-9 * out.union_volume)) throw InputError("source and target do not overlap: they have no common volume");
  set_starts(out);
  return out;
}

}  // namespace coremorph::detail
