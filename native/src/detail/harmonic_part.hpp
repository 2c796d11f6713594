#pragma once
// Harmonic growing of one part. The part is triangulated (part_mesh), Laplace's
// equation is solved with cotangent weights for u = 1 on the outer chain O and u = 0 on the
// inner chain I, and every vertex moves along a streamline of ∇u. At time t every moving
// vertex sits on the level set u = 1 - t, so a frame is one level curve: the front never
// crosses itself, never enters the core and never leaves the part.
#include <vector>

#include "detail/part_mesh.hpp"
#include "detail/vertex_track.hpp"

namespace coremorph::detail {

struct HarmonicField {
  PartMesh mesh;
  std::vector<double> u;     ///< per mesh vertex, in [0,1]
  std::vector<Vec2> grad;    ///< per triangle (u is linear on each)
};

/// Meshes the part and solves for u (one sparse Cholesky factorisation). Throws as mesh_part.
HarmonicField solve_harmonic(const std::vector<Vec2>& O, const std::vector<Vec2>& I);

/// u at point p, by barycentric interpolation in the triangle holding it (tests; linear search).
/// Returns -1 when p is in no triangle.
double field_value(const HarmonicField& field, Vec2 p);

/// Tracks that absorb O into I along the streamlines, as absorb_part: in order from x to y,
/// excluding x and y, with every vertex of O a head and every vertex of I a tail. Each path
/// is a timed spine (its arc-length table holds the time τ at each point), so that all moving
/// tracks of the part sit on one level curve of u at every time: u = 1 - τ (Level), or the
/// level that has swept the share τ of the part's area (Area).
/// Throws PartNotMeshed when the part cannot be meshed or a streamline gets stuck.
std::vector<Track> harmonic_part(const std::vector<Vec2>& O, const std::vector<Vec2>& I, VertexTracks& out,
                                 HarmonicTiming timing = HarmonicTiming::Level);

/// Share of the part's area where u ≤ level, tabulated (for Area timing and its tests).
class AreaBelowLevel {
 public:
  explicit AreaBelowLevel(const HarmonicField& field, int levels = 2048);
  double operator()(double level) const;

 private:
  std::vector<double> table_;  ///< table_[k]: share where u ≤ k / (size - 1)
};

}  // namespace coremorph::detail
