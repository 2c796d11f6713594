#pragma once
// Harmonic growth in 3D: each part of A∖B shrinks into the core and each part of B∖A grows out
// of it as the sublevel sets {u ≤ s} of a harmonic field u on the part's own tetrahedral mesh.
//
// The parts are bounded by the inputs' own (corefined) triangles (solid_parts.hpp); each is
// tetrahedralised with those triangles as its boundary faces, and u takes 0 on C_in and the
// normalised geodesic distance from the chains on the skin C_out (solid_field.hpp). So the
// frame at t shows the inputs' own skins wherever the growth has reached (cut exactly along the
// level line), and new geometry only at the moving front (solid_tracks.hpp). s follows the
// part's exact volume table (Even Volume timing) or s = t (Level).
//
// Pieces: A for t ≤ kEndSpan and B from 1 − kEndSpan, with the inputs' own looks, and the
// growth between, which is A and B face for face at its ends.
#include <functional>
#include <vector>

#include "coremorph/mesh_morph.hpp"
#include "detail/mesh_cgal.hpp"

namespace coremorph::detail {

/// How long the exact inputs are shown at the ends: less than any frame step.
constexpr double kEndSpan = 1e-6;

/// The three pieces of harmonic growth; info gets the tetrahedra, parts and containment;
/// progress gets [0,1] after each stage. cell_size > 0 bounds the tetrahedra's size (else they
/// follow the surfaces). Throws InputError if A and B have no common volume.
std::vector<MeshPiece> harmonic_growth(const CorefinedPair& cp, HarmonicTiming timing, double cell_size,
                                       MeshMorphInfo& info, const std::function<void(double)>& progress = {});

}  // namespace coremorph::detail
