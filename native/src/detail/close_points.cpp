// Points welded within eps (close_points.hpp). Points of one cell are found on a grid.
#include "detail/close_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "detail/union_find.hpp"

namespace coremorph::detail {

std::vector<int> close_points(const std::vector<Vec3>& p, double eps) {
  if (p.empty()) return {};
  UnionFind uf(p.size());
  Vec3 lo = p[0];
  for (const Vec3& v : p)
    for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]);
  auto cell = [&](const Vec3& v, std::size_t k) { return std::int64_t(std::floor((v[k] - lo[k]) / eps)); };
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return std::size_t(c[0] * 73856093) ^ std::size_t(c[1] * 19349663) ^ std::size_t(c[2] * 83492791);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> grid;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::array<std::int64_t, 3> c{cell(p[i], 0), cell(p[i], 1), cell(p[i], 2)};
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            const Vec3 &a = p[i], &b = p[std::size_t(j)];
            if (std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) <= eps) uf.join(int(i), j);
          }
        }
    grid[c].push_back(int(i));
  }
  std::vector<int> lowest(p.size(), -1), out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    int& l = lowest[std::size_t(uf.find(int(i)))];
    if (l < 0) l = int(i);
    out[i] = l;
  }
  return out;
}

}  // namespace coremorph::detail
