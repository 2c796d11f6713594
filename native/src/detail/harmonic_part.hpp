#pragma once
// Harmonic growing of one part. The part is triangulated (part_mesh), Laplace's
// equation is solved with cotangent weights for u = 1 on the outer chain O and u = 0 on the
// inner chain I, and every vertex moves along a streamline of ∇u. At time t every moving
// vertex sits on the level set u = 1 - t, so a frame is one level curve: the front never
// crosses itself, never enters the core and never leaves the part.
//
// The streamlines are not traced along ∇u. Each track keeps its value c of the stream function
// ψ, u's discrete harmonic conjugate (level_curve.hpp); at each of the clock's knots it stands
// on the level curve at the unique point where ψ = c, and it moves straight between knots. ψ
// is monotone along every level curve, so the order along every front is that of the chains,
// by construction, and a track whose streamline starts where ∇u vanishes (a notch, a concave
// corner) cannot stall there. Where neighbours drift apart, tracks are added between them.
#include <vector>

#include "coremorph/growth_options.hpp"
#include "detail/harmonic_field.hpp"
#include "detail/vertex_track.hpp"

namespace coremorph::detail {

/// Tracks that absorb O into I along the streamlines, as absorb_part: in order from x to y,
/// excluding x and y, with every vertex of O a head and every vertex of I a tail. Each path
/// is a timed spine (its arc-length table holds the time τ at each knot), so that all moving
/// tracks of the part sit on one level curve of u at every knot, and between knots move
/// straight: u = 1 - τ (Level), or the level that has swept the share τ of the part's area
/// (Area).
/// Where neighbouring streamlines drift apart, so that the chord between them strays from the
/// level curve, tracks are added between them (their heads and tails lie on O and I between
/// their neighbours' heads and tails, so the ends stay exact).
/// Throws PartNotMeshed when the part cannot be meshed or a level curve is lost.
std::vector<Track> harmonic_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I, VertexTracks& out,
                                 HarmonicTiming timing = HarmonicTiming::Level);

}  // namespace coremorph::detail
