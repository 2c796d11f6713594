#pragma once
// Geodesic distances on a triangle surface from a set of source vertices, by fast marching.
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// Distances (#P) along the surface (points #P×3, faces #F×3, any soup: non-manifold and
/// pinched vertices are fine) from the vertices with source[i] != 0; +∞ where no source is
/// reached. Each face updates its third corner from its other two as a planar front (the
/// unfolded virtual source) where the front crosses the face, else along the edges.
std::vector<double> geodesic_distances(const std::vector<Vec3>& points, const std::vector<Tri>& faces,
                                       const std::vector<char>& source);

}  // namespace coremorph::detail
