#pragma once
// Compact vertex paths. A path is  head → spine(a) … spine(b) → tail : an optional piece of a
// shared "spine" polyline between two straight end pieces. Perimeter and Midpoint paths of one
// part share most of their points, so storing them as spine intervals keeps memory linear.
#include <cstdint>
#include <vector>

#include "coremorph/growth_options.hpp"
#include "detail/polyline.hpp"

namespace coremorph {

struct Track {
  Vec2 head;          ///< position at t = 0
  Vec2 tail;          ///< position at t = 1
  int spine = -1;     ///< index into VertexTracks::spines, or -1 for a straight path
  double a = 0, b = 0;  ///< arc-length interval on the spine, walked from a to b

  // Derived by VertexTracks::finalize(): the spine's end points and the three piece lengths.
  Vec2 sa, sb;
  double lh = 0, ls = 0, lt = 0;
  std::uint32_t first = 0, count = 0;  ///< spine vertices strictly inside the interval

  /// The same path walked backwards (a growing part is an absorbed part in reverse time).
  Track reversed() const { return make(tail, head, spine, b, a); }
  static Track fixed(Vec2 p) { return make(p, p, -1, 0, 0); }
  static Track straight(Vec2 from, Vec2 to) { return make(from, to, -1, 0, 0); }
  static Track make(Vec2 head, Vec2 tail, int spine, double a, double b) {
    Track t;
    t.head = head, t.tail = tail, t.spine = spine, t.a = a, t.b = b;
    return t;
  }
};

class VertexTracks {
 public:
  std::vector<detail::Polyline> spines;
  std::vector<Track> tracks;  ///< superpolygon order

  /// Caches each track's derived fields; call once after the tracks are built.
  void finalize();
  /// Position of a track at t in [0,1], at constant speed along its path. `hint` speeds up
  /// runs of tracks on one spine (any value is correct).
  Vec2 evaluate(const Track& track, double t, Interpolation interpolation, std::size_t& hint) const;
  /// All tracks at time t: out is K×2.
  void evaluate_all(double t, Interpolation interpolation, double* out) const;
  /// The path's points, consecutive duplicates removed.
  void path_points(const Track& track, std::vector<Vec2>& out) const;
};

}  // namespace coremorph
