#pragma once
// Thinning a part's chains before it is meshed (harmonic growing). A dense outline
// (10,000 vertices) would make the quality mesh, the solve and every streamline pay for
// vertices the field does not need: the chains are meshed with a subset of their vertices,
// and each left-out vertex starts its streamline from its place on the thin edge that replaces
// it. Its track still starts at the vertex itself (see harmonic_part).
#include <utility>
#include <vector>

#include "coremorph/vec2.hpp"

namespace coremorph::detail {

/// One chain and the vertices of it that the mesh keeps.
struct ThinChain {
  std::vector<int> kept;          ///< indices into the full chain, increasing, first and last included
  std::vector<Vec2> points;       ///< the kept vertices: the chain the part is meshed with
  std::vector<double> full_cum;   ///< arc length along the full chain at each of its vertices
  std::vector<double> thin_cum;   ///< arc length along the thin chain at each kept vertex
  std::vector<int> kept_index;    ///< per full vertex: its index in `kept`, or -1 if left out

  /// Every vertex kept.
  static ThinChain whole(const std::vector<Vec2>& chain);
  bool thinned() const { return kept.size() < full_cum.size(); }
  /// Arc length along the thin chain of full vertex k: each thin edge stands for the run of
  /// full edges between its ends, mapped linearly by arc length.
  double thin_position(int k) const;
  /// The inverse map: arc length along the full chain of the point at arc length s on the thin one.
  double full_position(double s) const;
};

/// Thins O and I, chains from x to y: a vertex is left out when it lies within `tol` of the
/// segment that replaces its run, that segment is shorter than half the part's width there
/// (the distance to the other chain, so near x and y nothing is left out), and the run is
/// shorter than `max_run`. x, y and the vertices on both chains (pinches) are always kept.
/// The thin chains could still cross each other; the mesher checks that (mesh_part).
/// reach: widths are measured up to this distance (a wider part counts as this wide).
std::pair<ThinChain, ThinChain> thin_chains(const std::vector<Vec2>& O, const std::vector<Vec2>& I, double tol,
                                            int max_run, double reach);

/// The thinning harmonic growing uses: none below 400 chain vertices in all; above, at most
/// 7 vertices in a row left out, each within 5 % of the median edge length of its thin edge.
std::pair<ThinChain, ThinChain> thin_for_meshing(const std::vector<Vec2>& O, const std::vector<Vec2>& I);

}  // namespace coremorph::detail
