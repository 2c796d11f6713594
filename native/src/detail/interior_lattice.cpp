// Interior lattice points (design in interior_lattice.hpp). Inside is decided per lattice line
// along x by the surface's signed crossings (scan conversion with a consistent rule for lines
// through an edge or vertex), which costs one pass over the faces instead of a test per point.
#include "detail/interior_lattice.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>

#include "detail/mesh_cgal.hpp"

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
  // Away from the surface: a tenth of h of jitter stays inside where the margin is kept.
  const SurfaceLocator surface(TriangleMesh{P, faces});
  std::vector<Vec3> out;
  for (const Vec3& p : inside) {
    const MeshPoint c = surface.closest(p);
    const Tri& f = faces[std::size_t(c.tri)];
    Vec3 q{0, 0, 0};
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t d = 0; d < 3; ++d) q[d] += c.bary[k] * P[std::size_t(f[k])][d];
    if (std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) > margin * h) out.push_back(p);
  }
  return out;
}

}  // namespace coremorph::detail
