#pragma once
// Points to fill a solid's inside with, for its tetrahedral mesh: a body-centred cubic lattice.
#include <vector>

#include "coremorph/types.hpp"

namespace coremorph::detail {

/// The points of a body-centred cubic lattice of spacing h (aligned to `origin`) inside the
/// solid bounded by the closed, outward surface (points, faces), at least margin·h from it,
/// each moved by up to a tenth of h in each axis by a hash of its lattice position: a lattice's
/// coplanar and cospherical points stop TetGen on an assertion. The same points in any run.
std::vector<Vec3> interior_lattice(const std::vector<Vec3>& points, const std::vector<Tri>& faces, const Vec3& origin,
                                   double h, double margin);

}  // namespace coremorph::detail
