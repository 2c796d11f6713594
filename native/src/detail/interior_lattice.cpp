// Interior lattice points (design in interior_lattice.hpp). Inside is decided per lattice line
// along x by the surface's signed crossings (scan conversion with a consistent rule for lines
// through an edge or vertex), which costs one pass over the faces instead of a test per point.
#include "detail/interior_lattice.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace coremorph::detail {
namespace {

// A number in [-1, 1) from lattice indices (splitmix64).
double jitter(long i, long j, long k, int axis) {
  std::uint64_t x = std::uint64_t(i) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(j) * 0xC2B2AE3D27D4EB4Full ^
                    std::uint64_t(k) * 0x165667B19E3779F9ull ^ std::uint64_t(axis + 1) * 0x27D4EB2F165667C5ull;
  x ^= x >> 30, x *= 0xBF58476D1CE4E5B9ull, x ^= x >> 27, x *= 0x94D049BB133111EBull, x ^= x >> 31;
  return double(x >> 11) * 0x1p-52 - 1.0;
}

// The edge function of p against edge (a, b) in the (y, z) plane, computed from the lower
// vertex index so that the two faces of an edge get exactly opposite values.
double edge(const std::vector<Vec3>& P, int a, int b, double py, double pz) {
  const bool flip = a > b;
  if (flip) std::swap(a, b);
  const Vec3 &x = P[std::size_t(a)], &y = P[std::size_t(b)];
  const double e = (y[1] - x[1]) * (pz - x[2]) - (y[2] - x[2]) * (py - x[1]);
  return flip ? -e : e;
}

// A point on the edge (e = 0) belongs to the face for which the edge runs down, or left if level.
bool owns(const std::vector<Vec3>& P, int a, int b, double e) {
  if (e != 0) return e > 0;
  const double du = P[std::size_t(b)][1] - P[std::size_t(a)][1], dv = P[std::size_t(b)][2] - P[std::size_t(a)][2];
  return dv < 0 || (dv == 0 && du < 0);
}

struct Crossing {
  double x;
  int sign;  // +1 entering the solid along +x
  bool operator<(const Crossing& o) const { return x < o.x || (x == o.x && sign < o.sign); }
};

// Cells of side h, keyed by their integer coordinates (biased to stay positive).
std::uint64_t cell_key(long i, long j, long k) {
  constexpr long kBias = 1l << 20;
  return (std::uint64_t(i + kBias) << 42) | (std::uint64_t(j + kBias) << 21) | std::uint64_t(k + kBias);
}

// The points farther than r from every face. A face can only be that near a point in a cell its
// box, grown by r, overlaps: faces are listed in the points' cells alone, so a surface far finer
// than the lattice costs a pass over its faces and few distances (no search tree of all faces).
std::vector<Vec3> away_from_surface(const std::vector<Vec3>& P, const std::vector<Tri>& faces, const std::vector<Vec3>& points,
                                    const Vec3& origin, double h, double r) {
  auto cell = [&](double x, std::size_t axis) { return long(std::floor((x - origin[axis]) / h)); };
  std::unordered_map<std::uint64_t, std::vector<int>> near;  // cell → faces that may be within r of it
  for (const Vec3& p : points) near.emplace(cell_key(cell(p[0], 0), cell(p[1], 1), cell(p[2], 2)), std::vector<int>{});
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::array<long, 3> lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      double l = INFINITY, u = -INFINITY;
      for (int v : faces[f]) l = std::min(l, P[std::size_t(v)][a]), u = std::max(u, P[std::size_t(v)][a]);
      lo[a] = cell(l - r, a), hi[a] = cell(u + r, a);
    }
    for (long i = lo[0]; i <= hi[0]; ++i)
      for (long j = lo[1]; j <= hi[1]; ++j)
        for (long k = lo[2]; k <= hi[2]; ++k)
          if (auto it = near.find(cell_key(i, j, k)); it != near.end()) it->second.push_back(int(f));
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto point = [&](const Vec3& v) { return K::Point_3(v[0], v[1], v[2]); };
  std::vector<Vec3> out;
  for (const Vec3& p : points) {
    const std::vector<int>& candidates = near.at(cell_key(cell(p[0], 0), cell(p[1], 1), cell(p[2], 2)));
    const bool clear = std::none_of(candidates.begin(), candidates.end(), [&](int f) {
      const Tri& t = faces[std::size_t(f)];
      const K::Triangle_3 tri(point(P[std::size_t(t[0])]), point(P[std::size_t(t[1])]), point(P[std::size_t(t[2])]));
      return !(CGAL::squared_distance(point(p), tri) > r * r);
    });
    if (clear) out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<Vec3> interior_lattice(const std::vector<Vec3>& P, const std::vector<Tri>& faces, const Vec3& origin, double h,
                                   double margin) {
  if (P.empty() || faces.empty() || !(h > 0)) return {};
  // Lines along x, keyed by (sub-lattice, j, k): y = origin + (j + s/2) h, z likewise.
  std::map<std::array<long, 3>, std::vector<Crossing>> lines;
  for (const Tri& t : faces) {
    const double area = edge(P, t[0], t[1], P[std::size_t(t[2])][1], P[std::size_t(t[2])][2]);
    if (area == 0) continue;  // parallel to x
    // Counter-clockwise in (y, z); its normal's x has the sign of `area`.
    const Tri f = area > 0 ? t : Tri{t[0], t[2], t[1]};
    const int sign = area > 0 ? -1 : 1;
    double ylo = INFINITY, yhi = -INFINITY, zlo = INFINITY, zhi = -INFINITY;
    for (int v : f) ylo = std::min(ylo, P[std::size_t(v)][1]), yhi = std::max(yhi, P[std::size_t(v)][1]),
                    zlo = std::min(zlo, P[std::size_t(v)][2]), zhi = std::max(zhi, P[std::size_t(v)][2]);
    for (int s = 0; s < 2; ++s)
      for (long j = long(std::ceil((ylo - origin[1]) / h - 0.5 * s)); origin[1] + (double(j) + 0.5 * s) * h <= yhi; ++j)
        for (long k = long(std::ceil((zlo - origin[2]) / h - 0.5 * s)); origin[2] + (double(k) + 0.5 * s) * h <= zhi; ++k) {
          const double y = origin[1] + (double(j) + 0.5 * s) * h, z = origin[2] + (double(k) + 0.5 * s) * h;
          const double e0 = edge(P, f[1], f[2], y, z), e1 = edge(P, f[2], f[0], y, z), e2 = edge(P, f[0], f[1], y, z);
          if (!owns(P, f[1], f[2], e0) || !owns(P, f[2], f[0], e1) || !owns(P, f[0], f[1], e2)) continue;
          const double w = e0 + e1 + e2;
          const double x = (e0 * P[std::size_t(f[0])][0] + e1 * P[std::size_t(f[1])][0] + e2 * P[std::size_t(f[2])][0]) / w;
          lines[{long(s), j, k}].push_back({x, sign});
        }
  }
  std::vector<Vec3> inside;
  for (auto& [key, crossings] : lines) {
    std::sort(crossings.begin(), crossings.end());
    const double s = 0.5 * double(key[0]);
    int winding = 0;
    for (std::size_t c = 0; c + 1 < crossings.size(); ++c) {
      winding += crossings[c].sign;
      if (winding <= 0) continue;
      // Lattice points between this crossing and the next are inside.
      for (long i = long(std::ceil((crossings[c].x - origin[0]) / h - s)); origin[0] + (double(i) + s) * h < crossings[c + 1].x; ++i) {
        const long ii = 2 * i + key[0], jj = 2 * key[1] + key[0], kk = 2 * key[2] + key[0];  // one index per point
        inside.push_back({origin[0] + (0.5 * double(ii) + 0.1 * jitter(ii, jj, kk, 0)) * h,
                          origin[1] + (0.5 * double(jj) + 0.1 * jitter(ii, jj, kk, 1)) * h,
                          origin[2] + (0.5 * double(kk) + 0.1 * jitter(ii, jj, kk, 2)) * h});
      }
    }
  }
  if (inside.empty()) return inside;
  return away_from_surface(P, faces, inside, origin, h, margin * h);
}

}  // namespace coremorph::detail
