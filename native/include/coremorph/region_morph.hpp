#pragma once
// 2D growth between planar regions: any number of contours per side, filled by the even-odd
// rule (a contour inside another is a hole, one inside that hole an island), with any number
// of core components, parts and topology changes.
//
// Design. A∪B is triangulated once, with every contour of A and of B as constraints and a
// lattice of points inside the parts (the core, whose triangles never move, gets none). Each
// triangle is core (in A and B), absorbed (A only) or grown (B only); the triangles of each
// class fall into parts (edge-connected components). Each part has a harmonic field u
// (cotangent weights): u = 0 on its root, the longest run of its boundary that it shares with
// the core (or another long one, where that keeps the frames from enclosing a pocket of A∪B, a
// hole of the union that neither input has: detail/region_pockets.hpp); on the rest of its boundary C_out, the part's distance from the root (through the
// part, by fast marching), raised along C_out to its running maximum from the root and divided
// by the part's largest; its other core contacts are free (u's level lines meet them square).
// So a frame shows B's own outline wherever the growth has reached it (and A's wherever the
// absorption has not yet left it), and only the moving front is new: a long part grows from its
// base to its tip, an absorbed one retracts into its base, a stroke between two crossings grows
// from one to the other with one front (not two, from both), a front sweeps along a far contact
// rather than reaching all of it at once, and a sliver beside the core (near-identical
// outlines) is swept across evenly. u is nearly linear across a stroke, so its level lines are
// nearly straight on the mesh; its values never dip along C_out from the root and a free vertex
// is a mean of its neighbours, so every piece of a frame starts at the root, unless the solve
// puts a far contact above the boundary just past it (docs/growth2d.md). A part that touches no
// core (an island of one side only) gets u = 1 on its boundary and u = 0 at a seed, the
// interior vertex farthest from its boundary; one bounded only by core (a hole that closes or
// opens) gets u = 1 there; boundary loops of a part that never meet the core keep u = 1.
//
// The frame at t shows the core and, in each part, the sublevel set {u ≤ s}: s = s_grown(t)
// for grown parts and s_absorbed(1 − t) for absorbed ones, where the timing maps a share of
// the part's area to its level. The sublevel set of a piecewise-linear u is exact: inside a
// triangle with corner values u0 ≤ u1 ≤ u2 it is the convex polygon v0, P1, P2, P3 (P1 on edge
// 01, P3 on edge 02, P2 on edge 01 below u1 and on edge 12 above), drawn as two triangles whose
// corners slide along the triangle's edges. So one fixed connectivity carries every frame, the
// region shown is exactly C plus the sublevel sets (holes close and open, fronts merge and
// split where u has a saddle), no triangle ever leaves its own or overlaps another, and the
// triangles of unreached area have zero area. With no interior extrema (the discrete maximum
// principle, non-negative weights on a Delaunay mesh), every piece of a front is connected to
// where its part starts, so nothing pops up from nowhere.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coremorph/growth_options.hpp"
#include "coremorph/vec2.hpp"

namespace coremorph {

/// A planar region: closed contours (no repeated last point needed), filled even-odd.
using Region = std::vector<std::vector<Vec2>>;

/// How contours fill a region: even-odd (Blender's 2D curves and text), or nonzero (SVG's default).
enum class FillRule { EvenOdd, NonZero };

struct RegionMorphOptions {
  HarmonicTiming timing = HarmonicTiming::Area;
  FillRule source_fill = FillRule::EvenOdd, target_fill = FillRule::EvenOdd;
  /// Longest triangle edge of the mesh; 0 chooses one from the regions' size and stroke width.
  double max_edge = 0.0;
};

struct RegionMorphInfo {
  int core_components = 0;  ///< edge-connected components of A∩B
  int absorbed_parts = 0;   ///< components of A∖B
  int grown_parts = 0;      ///< components of B∖A
  int seeded_parts = 0;     ///< parts that start or end at a seed: islands, holes that close or open
  /// Changes of the shown region's topology inside parts: every seed, every saddle of a part's
  /// field (where two fronts meet, or one splits), and at each core contact of a part besides
  /// its root, the front's first touch (joining another core, or closing a loop) and the opening
  /// and filling of every hole it closes against that contact.
  int topology_events = 0;
  int mesh_vertices = 0, mesh_triangles = 0;  ///< of the triangulation of A∪B
  /// Repairs made to the input, as sentences: contours that cross were filled by the nonzero rule.
  std::vector<std::string> repairs;
};

/// Triangle kinds, per output triangle.
enum class RegionPiece : std::int8_t { Core = 0, Absorbed = 1, Grown = 2 };

class RegionTracks;  // detail: what the frames are evaluated from

/// The result of morph_regions: V output vertices that move with t, F fixed triangles
/// (counter-clockwise). The frame's region is the union of its non-degenerate triangles.
class RegionMorph {
 public:
  RegionMorph(std::shared_ptr<const RegionTracks> tracks, RegionMorphInfo info);

  std::size_t vertex_count() const;
  const std::vector<std::int32_t>& triangles() const;  ///< F×3, row-major
  const std::vector<RegionPiece>& pieces() const;      ///< per triangle
  const std::vector<std::int32_t>& parts() const;      ///< per triangle: its part, -1 for core
  const RegionMorphInfo& info() const { return info_; }

  /// Vertex positions at t in [0,1] (clamped): out is V×2, row-major.
  void evaluate(double t, double* out) const;
  /// Frames at `count` times: out is count×V×2.
  void sample(const double* times, std::size_t count, double* out) const;

 private:
  std::shared_ptr<const RegionTracks> tracks_;
  RegionMorphInfo info_;
};

/// Builds the growth from region A to region B. Throws InputError naming the contour for bad
/// input: a non-finite coordinate, fewer than 3 distinct points, zero area, or an empty region.
/// Even-odd contours that cross (themselves or each other) are filled by the nonzero rule
/// instead, reported in info().repairs.
RegionMorph morph_regions(const Region& A, const Region& B, const RegionMorphOptions& options = {});

}  // namespace coremorph
