#pragma once
// The fronts of one harmonic part (harmonic_part.hpp): the tracks' seeds with their values of
// the stream function ψ, the levels of u every track passes through (the knots) with the time
// at each, and every seed's point on each knot's level curve.
#include <cstddef>
#include <utility>
#include <vector>

#include "coremorph/growth_options.hpp"
#include "detail/chain_thinning.hpp"
#include "detail/harmonic_field.hpp"
#include "detail/level_curve.hpp"
#include "detail/polyline.hpp"

namespace coremorph::detail {

/// Where one track starts: an inner vertex of O (its head is exact), of I (its tail is exact),
/// or a value of ψ between two tracks (refinement: both ends free).
struct Seed {
  enum Kind : char { Outer, Inner, Between } kind;
  double pos = 0;        ///< along the full chain of its exact end
  Vec2 exact;            ///< that end
  double c = 0;          ///< its value of ψ
  bool fixed = false;    ///< on both chains (a pinch): it stays where it is, at O's value of ψ
  double fixed_outer = 0, fixed_inner = 0;  ///< a pinch's places on O and I
};

/// Arc length along the meshed chain where its ψ equals c (values: ψ at `along`, increasing).
double chain_position(const std::vector<std::pair<double, int>>& along, const std::vector<double>& values, double c);

/// One chain as the part's mesh sees it: its boundary vertices in order, (arc length along the
/// meshed chain, mesh vertex), ψ at each, and the way back to the full chain.
struct ChainSide {
  std::vector<std::pair<double, int>> along;
  std::vector<double> values;
  const ThinChain* thin = nullptr;
  Polyline full;
  /// Arc length along the full chain where ψ is c.
  double position_of(double c) const { return thin->full_position(chain_position(along, values, c)); }
  Vec2 point_of(double c) const { return full.point_at(position_of(c)); }
};

/// The fronts of one part at the knots: curves[j][s] is level j's curve in segment s (the
/// first and last knots are O and I themselves, and have none).
struct Fronts {
  std::vector<std::vector<LevelCurve>> curves;
  std::vector<Vec2> corner;      ///< corner s (x, pinches, y)
  std::vector<double> pinch_c;   ///< ψ of each pinch along O: where one segment gives way to the next

  std::size_t segment_of(double c) const {
    return std::size_t(std::upper_bound(pinch_c.begin(), pinch_c.end(), c) - pinch_c.begin());
  }
  /// Where the track of ψ = c stands at knot j (0 < j < last), or `previous` where the curve
  /// is missing.
  Vec2 at(std::size_t j, double c, Vec2 previous) const {
    const LevelCurve& curve = curves[j][segment_of(c)];
    return curve.pts.empty() ? previous : curve.at(c);
  }
};

/// The knots in order, from O (τ = 0) to I (τ = 1): each one's time, and every seed's point
/// at each, points[i * K + j] for seed i at knot j. Their level curves go to Fronts::curves.
struct KnotTable {
  std::size_t K = 0;
  std::vector<double> taus;
  std::vector<Vec2> points;
};

/// The knots of one part: the clock's (evenly spaced in u and in the area swept), and more
/// wherever the tracks' straight moves between two knots stray from the level curve halfway
/// (in u) between them by more than `knot_tol`, within a budget of knots.
/// seeds: in the order of ψ; o, i: the chains, with ψ increasing along them.
KnotTable make_knots(const std::vector<Seed>& seeds, Fronts& fronts, const LevelCurveWalker& walker, const ChainSide& o,
                     const ChainSide& i, const HarmonicField& field, HarmonicTiming timing, double knot_tol);

/// Values of ψ for tracks added between neighbouring seeds, per gap (gap k lies before seed k;
/// the last after the last seed): where some front's chord strays from its level curve by more
/// than `tol`. first_c, last_c: ψ at x and at y.
std::vector<std::vector<double>> refine_gaps(const Fronts& fronts, std::size_t segments, const std::vector<Seed>& seeds,
                                             const KnotTable& knots, double first_c, double last_c, double tol);

}  // namespace coremorph::detail
