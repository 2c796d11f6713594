#pragma once
// The growth surface of harmonic growth in 3D: the boundary of core ∪ {u ≤ s} per part, drawn
// with one fixed connectivity whose corners slide along the parts' tetrahedron edges.
//
// In every part tetrahedron the level surface is a quad whose four corners slide along vertex
// chains of the tetrahedron (a triangle, a quad, a triangle as s passes the corner values); on
// every skin face its sublevel polygon (the input's own triangle, cut along the level line);
// and the faces where A and B coincide. A corner crosses its edge where a monotone cubic in u,
// whose slopes are the ends' recovered gradients, takes the level, not where the line does: the
// caps follow a smooth field rather than bending at every tetrahedron face (on the line under
// Area timing, whose volume table is the linear field's). Corners on the same edge at the same
// level are computed alike and move one way along their edges, so the surface is watertight,
// nested in s, never crosses itself and stays within A∪B; unreached corners collapse. At s = 0 a
// grown part's level surface lies on its C_in, at s = 1 its skin is whole: frame 0 is A and
// frame 1 is B, face for face.
#include <memory>
#include <optional>
#include <vector>

#include "detail/piece_motion.hpp"
#include "detail/front_travel.hpp"
#include "detail/solid_field.hpp"
#include "detail/sublevel_area.hpp"

namespace coremorph::detail {

/// A part's level at morph time t: the share of its way done is t (grown parts) or 1 − t
/// (absorbed), by its volume table (Area), as the level (Level), or (Speed) as a weighted mean
/// of its front's travelled share and its volume's: an even pace alone keeps both kinds of
/// part's caps out at once mid-way (a fat middle frame), even volume alone makes thin ends
/// jump; the mean keeps each front's step within 1 / kPaceWeight of an even pace's.
/// The Speed timing's weight of the front's pace (the rest is volume's): at a half, the ends of
/// fronts that travel half the diagonal or more jumped by over 1 % of it in 1 % of the time;
/// at 0.8 the longest fronts still reached 1 %, and pace alone grows thin crescents too late.
constexpr double kPaceWeight = 0.9;

struct SolidClock {
  bool absorbed = false;
  HarmonicTiming timing = HarmonicTiming::Speed;
  std::optional<SublevelVolume> volume;  ///< Area and Speed timing's table
  FrontTravel travel;                   ///< Speed timing's table (empty otherwise)
  double level(double t) const {
    const double share = absorbed ? 1.0 - t : t;
    // The exact ends: C_in alone (the boundary's u = 0; interior values stay above it), or all.
    if (share <= 0) return -kLogitBound;
    if (share >= 1) return kLogitBound;
    switch (timing) {
      case HarmonicTiming::Level: return logit(share);
      case HarmonicTiming::Area: return volume ? volume->level_for(share) : logit(share);
      case HarmonicTiming::Speed: return paced(share);
    }
    return logit(share);
  }

 private:
  // Both shares rise with the level: bisection on the logit.
  double paced(double share) const {
    if (!volume || !(volume->total() > 0)) return travel.level_for(share);
    double lo = -kLogitBound, hi = kLogitBound;
    for (int i = 0; i < 64; ++i) {
      const double mid = 0.5 * (lo + hi);
      (kPaceWeight * travel.share_at(mid) + (1 - kPaceWeight) * volume->at(mid) / volume->total() < share ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

struct GrowthSurface {
  std::shared_ptr<const PieceMotion> motion;
  std::vector<Tri> faces;
  std::vector<signed char> source_input;  ///< per face: 0 A's, 1 B's (caps take B's)
  std::vector<int> source_face;           ///< per face: the corefined input's face, -1 on caps
  std::vector<Vec3> rest;                 ///< per vertex: where it lies while its face is shown whole
};

/// The growth surface of meshed parts; clocks: one per part, in part order.
GrowthSurface growth_surface(const SolidMesh& mesh, const SolidParts& parts, std::vector<SolidClock> clocks);

}  // namespace coremorph::detail
