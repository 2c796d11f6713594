#pragma once
// The outline of a set of 2D triangles (a projected mesh): rasterised, traced, simplified.
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph {

/// The largest outer contour of the union of the triangles (holes ignored), counter-clockwise.
/// The union is rasterised on a grid whose longer side has `resolution` cells; the contour is
/// simplified to within `tolerance` cells (Douglas–Peucker) and mapped back to coordinates.
/// Throws InputError for empty or non-finite input, or a resolution outside [16, 8192].
std::vector<Vec2> silhouette(const std::vector<Vec2>& points, const std::vector<std::array<int, 3>>& triangles,
                             int resolution = 512, double tolerance = 0.5);

}  // namespace coremorph
