#pragma once
// Harmonic growth in 3D: the 2D region construction (region_morph.hpp) one dimension up.
//
// A∪B is tetrahedralised once, its facets following both surfaces (solid_mesh.hpp).
// Tetrahedra are core, absorbed (A only) or grown (B only); the parts are the face-connected
// components of the last two kinds. Each part has a harmonic field u (stiffness weights held
// above a small floor, so the discrete maximum principle holds): u = 0 where it touches the
// core (or the other kind of part), 1 on ∂(A∪B), or 0/1 at a seed for a part that touches no
// core or has no other boundary. The shown solid at t is the core plus {u ≤ s} in each part, s from
// the part's exact volume table (Even Volume timing) or s = t (Level).
//
// The surface of that solid is drawn with one fixed connectivity: the core's own faces on
// ∂(A∪B); in every part tetrahedron the level surface as a quad whose four corners slide along
// the tetrahedron's edges (a triangle, a quad, a triangle as s passes the corner values); on
// every part face on ∂(A∪B) the sublevel polygon of the face.
// Corners on the same edge at the same level are computed alike, so the surface is watertight,
// nested in t, never crosses itself and stays within A∪B; unreached corners collapse.
//
// The tetrahedral mesh approximates the input surfaces (within 1/25 of its size), so the
// exact inputs are shown at the ends: piece 0 is A for t ≤ kEndSpan, piece 1 is B from
// 1 − kEndSpan, piece 2 the growth between. Each edge from the core into a part is shown at
// least as far as the core reaches past the mesh's facet there, so that the growth's end frames
// enclose the core too.
#include <functional>
#include <vector>

#include "coremorph/mesh_morph.hpp"
#include "detail/mesh_cgal.hpp"

namespace coremorph::detail {

/// How long the exact inputs are shown at the ends: less than any frame step.
constexpr double kEndSpan = 1e-6;

/// The tetrahedral mesh's size for harmonic growth by default: a fortieth of the diagonal of A∪B.
double default_cell_size(const PreparedPair& cp);

/// The three pieces of harmonic growth; info gets the tetrahedra, parts and containment;
/// progress gets [0,1] after each stage (none during Mesh_3, which reports nothing).
/// Throws InputError if A and B have no common volume, or no volume apart (the same shape, to
/// within the mesh).
std::vector<MeshPiece> harmonic_growth(const PreparedPair& cp, HarmonicTiming timing, double cell_size,
                                       MeshMorphInfo& info, const std::function<void(double)>& progress = {});

}  // namespace coremorph::detail
