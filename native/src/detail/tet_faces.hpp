#pragma once
// Faces and edges of tetrahedra, and triangles keyed by their corners, shared by the part meshes
// and the growth surface of harmonic growth in 3D.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

constexpr std::array<std::array<int, 2>, 6> kTetEdges{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

/// A triangle's corners, sorted: the same key for every orientation.
struct FaceKey {
  std::array<int, 3> v;
  bool operator==(const FaceKey& o) const { return v == o.v; }
};
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    return (std::size_t(k.v[0]) * 73856093u) ^ (std::size_t(k.v[1]) * 19349663u) ^ (std::size_t(k.v[2]) * 83492791u);
  }
};
inline FaceKey sorted_key(Tri f) {
  std::sort(f.begin(), f.end());
  return {f};
}

/// Whether two triangles on the same corners have the same orientation.
inline bool same_orientation(const Tri& a, const Tri& b) {
  for (std::size_t r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3]) return true;
  return false;
}

/// The face of a positively oriented tetrahedron opposite corner i, ordered to face outward.
inline Tri outward_face(const std::array<int, 4>& t, int i) {
  Tri f{};
  for (int k = 0, j = 0; k < 4; ++k)
    if (k != i) f[std::size_t(j++)] = t[std::size_t(k)];
  // (a, b, c, i) with a < b < c in corner order has 3 − i inversions: even means (a, b, c)
  // faces corner i (inward).
  if ((3 - i) % 2 == 0) std::swap(f[1], f[2]);
  return f;
}

/// The unsigned volume of tetrahedron t.
inline double tet_volume(const std::vector<Vec3>& p, const std::array<int, 4>& t) {
  const Vec3& o = p[std::size_t(t[0])];
  double d[3][3];
  for (std::size_t k = 1; k < 4; ++k)
    for (std::size_t c = 0; c < 3; ++c) d[k - 1][c] = p[std::size_t(t[k])][c] - o[c];
  return std::abs(d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                  d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0])) / 6.0;
}

}  // namespace coremorph::detail
