#pragma once
// Compact vertex paths. A path is  head → spine(a) … spine(b) → tail : an optional piece of a
// shared "spine" polyline between two straight end pieces. Perimeter and Midpoint paths of one
// part share most of their points, so storing them as spine intervals keeps memory linear.
#include <cstdint>
#include <vector>

#include "coremorph/polygon_morph.hpp"
#include "detail/polyline.hpp"

namespace coremorph {

struct Track {
  Vec2 head;          ///< position at t = 0
  Vec2 tail;          ///< position at t = 1
  int spine = -1;     ///< index into VertexTracks::spines, or -1 for a straight path
  double a = 0, b = 0;  ///< arc-length interval on the spine, walked from a to b

  /// The same path walked backwards (a growing part is an absorbed part in reverse time).
  Track reversed() const { return {tail, head, spine, b, a}; }
  static Track fixed(Vec2 p) { return {p, p, -1, 0, 0}; }
  static Track straight(Vec2 from, Vec2 to) { return {from, to, -1, 0, 0}; }
};

class VertexTracks {
 public:
  std::vector<detail::Polyline> spines;
  std::vector<Track> tracks;  ///< superpolygon order

  /// Position of track k at t in [0,1], at constant speed along its path.
  Vec2 evaluate(const Track& track, double t, Interpolation interpolation) const;
  /// The path's points, consecutive duplicates removed.
  void path_points(const Track& track, std::vector<Vec2>& out) const;
};

}  // namespace coremorph
