#pragma once
// Distances inside a planar triangle mesh from a set of its vertices, by fast marching: a wave
// crosses each triangle as a straight front, so a vertex beside a source edge gets its distance
// to that edge, not the length of a path along mesh edges (which zigzags with the mesh).
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

/// Per vertex its distance from the nearest source through the mesh (0 at the sources,
/// infinity where the mesh does not connect it to one). points: the vertices; triangles: corner
/// indices into them.
std::vector<double> marching_distances(const std::vector<Vec2>& points, const std::vector<std::array<int, 3>>& triangles,
                                       const std::vector<char>& source);

}  // namespace coremorph::detail
