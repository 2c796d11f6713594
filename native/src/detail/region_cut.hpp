#pragma once
// A vertical line that cuts the triangulation of A∪B in two. With the line as a constraint, each
// side's constrained Delaunay triangulation is that of its own points, so the two sides can be
// meshed apart, on two threads, and joined along the line: CGAL's 2D triangulations are serial,
// and meshing is the largest serial stage of region growth. No CGAL here.
#include <array>
#include <optional>
#include <vector>

#include "coremorph/region_morph.hpp"

namespace coremorph::detail {

struct RegionCut {
  double x = 0;               ///< the line; no contour point lies on it
  double low = 0, high = 0;   ///< its ends, below and above both regions
};

/// Whether regions of this many contour points are cut: below some hundreds, one
/// triangulation takes a few tenths of a millisecond, and a second one would not pay.
bool cut_pays(const Region& A, const Region& B);

/// The line, among some through the middle of the contour points, that runs the shortest way
/// through the parts (A or B, not both), where its points and edges show in the frames; none
/// where cut_pays does not hold.
std::optional<RegionCut> find_cut(const Region& A, FillRule fill_a, const Region& B, FillRule fill_b, double h);

/// Where a contour crosses the line: the height, and +1 where it runs right (the side above
/// winds once more), -1 where it runs left.
struct CutCrossing {
  double y;
  int turn;
};

/// Every edge of r that crosses the line gets its point on it (the same point for an edge of A
/// and the same edge of B, whichever way each runs); returns the crossings.
std::vector<CutCrossing> cut_contours(Region& r, const RegionCut& cut);

/// The points on the line, bottom to top and distinct: where the contours cross it, and about h
/// apart between them, none nearer than 0.45·h to a crossing.
std::vector<double> cut_heights(const RegionCut& cut, const std::vector<CutCrossing>& a, const std::vector<CutCrossing>& b,
                                double h);

/// The winding numbers of A and B on each piece of the line between neighbouring heights.
std::vector<std::array<int, 2>> cut_windings(const std::vector<double>& heights, std::vector<CutCrossing> a,
                                             std::vector<CutCrossing> b);

}  // namespace coremorph::detail
