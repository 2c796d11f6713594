#pragma once
// Hashing points by their exact coordinates (for sets and maps keyed by position).
#include <cstddef>
#include <functional>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

struct Vec2Hash {
  std::size_t operator()(Vec2 p) const { return std::hash<double>()(p.x) * 31 + std::hash<double>()(p.y); }
};
struct Vec2Equal {
  bool operator()(Vec2 a, Vec2 b) const { return a.x == b.x && a.y == b.y; }
};

}  // namespace coremorph::detail
