#pragma once
// Axis-aligned bounding boxes of triangle meshes, in plain arrays.
#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "coremorph/types.hpp"

namespace coremorph::detail {

struct Box3 {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  double diagonal() const {
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  }
  /// Whether two closed boxes meet.
  bool meets(const Box3& o) const {
    for (std::size_t k = 0; k < 3; ++k)
      if (hi[k] < o.lo[k] || o.hi[k] < lo[k]) return false;
    return true;
  }
};

/// The box of every vertex of the meshes.
inline Box3 bounding_box(std::initializer_list<const TriangleMesh*> meshes) {
  Box3 b;
  for (const TriangleMesh* m : meshes)
    for (const Vec3& p : m->vertices)
      for (std::size_t k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], p[k]), b.hi[k] = std::max(b.hi[k], p[k]);
  return b;
}

}  // namespace coremorph::detail
