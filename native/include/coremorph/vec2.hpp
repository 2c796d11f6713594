#pragma once
// A plain 2D point/vector in double precision, the type that crosses the API boundary.
#include <cmath>

namespace coremorph {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
inline double distance(Vec2 a, Vec2 b) { return norm(b - a); }
/// x first, then y: an order of points that follows the geometry, not a numbering.
inline bool lexicographically_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
/// (1-u)·a + u·b: exact at u = 0 and u = 1, which keeps the morph's ends exact.
inline Vec2 lerp(Vec2 a, Vec2 b, double u) {
  return {(1.0 - u) * a.x + u * b.x, (1.0 - u) * a.y + u * b.y};
}

}  // namespace coremorph
