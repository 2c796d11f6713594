#pragma once
// Vertex paths of one part (report §4.2.1): Perimeter, Midpoint and Projection growing.
#include <vector>

#include "detail/vertex_track.hpp"

namespace coremorph::detail {

/// Tracks that absorb the outer chain O into the inner chain I of one part.
/// O, I: chains from intersection vertex x to intersection vertex y (both included, shared).
/// Returns the tracks in order from x to y, excluding x and y; spines go into `out.spines`.
/// Every vertex of O is a track's head and every vertex of I a track's tail, so the ends of
/// the morph are exact; missing vertices are inserted on the other chain's edges.
std::vector<Track> absorb_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I,
                               GrowthMethod method, VertexTracks& out);

/// Tracks that shrink a closed outer loop onto a closed inner loop (one shape contains the
/// other, so there are no intersection vertices). The correspondence starts at the closest
/// pair of points and follows both loops by normalized arc length; paths are straight.
std::vector<Track> absorb_loop(const std::vector<Vec2>& outer, const std::vector<Vec2>& inner);

}  // namespace coremorph::detail
