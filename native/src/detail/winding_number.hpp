#pragma once
// Generalised winding numbers of triangle soups: how often a surface wraps round a point, so
// that inside and outside are told apart on folded, open or self-intersecting surfaces too.
#include <array>
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// A triangle as its corners' coordinates: x0 y0 z0 x1 y1 z1 x2 y2 z2.
using CornerTriangle = std::array<double, 9>;

/// The sum of the triangles' solid angles seen from p, over 4π (Van Oosterom–Strackee): about 1
/// inside a closed outward surface, 0 outside, whatever the triangles' shapes.
double winding_number(const std::vector<CornerTriangle>& triangles, const Vec3& p);

/// See coremorph::winding_numbers (the queries side by side).
std::vector<double> winding_numbers(const TriangleMesh& soup, const std::vector<Vec3>& queries);

}  // namespace coremorph::detail
