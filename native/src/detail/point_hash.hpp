#pragma once
// Hashing points by their exact coordinates, for sets and maps keyed by position (exact
// predicates and corefinement give bit-identical points where shapes meet).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// FNV-1a over the coordinates' bits; −0 hashes as +0, since the two compare equal.
struct ExactPointHash {
  std::size_t operator()(const Vec2& p) const { return mix(mix(kBasis, p.x), p.y); }
  std::size_t operator()(const Vec3& p) const { return mix(mix(mix(kBasis, p[0]), p[1]), p[2]); }

 private:
  static constexpr std::uint64_t kBasis = 1469598103934665603ull;
  static std::uint64_t mix(std::uint64_t h, double c) {
    if (c == 0) c = 0;  // one key for ±0
    std::uint64_t w;
    std::memcpy(&w, &c, sizeof w);
    return (h ^ w) * 1099511628211ull;
  }
};

struct ExactPointEqual {
  bool operator()(const Vec2& a, const Vec2& b) const { return a.x == b.x && a.y == b.y; }
  bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
};

}  // namespace coremorph::detail
