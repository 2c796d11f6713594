#pragma once
// The CGAL-backed steps of region growth: crossing checks on contours, and the quality
// triangulation of A∪B with every contour of both as constraints. Only plain arrays cross this
// header, so no CGAL type leaks into other units.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "coremorph/region_morph.hpp"

namespace coremorph::detail {

/// Two contours of one region that cross or touch (a == b: the contour meets itself away from
/// its consecutive edges' shared vertices).
struct ContourCrossing {
  int a = -1, b = -1;
};
/// The first crossing found, or none. Exact predicates.
std::optional<ContourCrossing> find_crossing(const Region& region);

struct RegionMesh {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;   ///< counter-clockwise, each in A or in B
  std::vector<RegionPiece> kind;               ///< per triangle
  std::vector<std::array<int, 3>> neighbours;  ///< across the edge opposite corner k; -1: outside A∪B
};

/// A∪B triangulated with all contours as constraints (crossings become vertices), their edges
/// split to at most max_edge and a hexagonal lattice of that spacing inside. Triangles are
/// classified by the winding numbers of their sides of the constraints. Regions of some hundreds
/// of points or more are cut by a vertical line (region_cut.hpp) into two triangulations, made
/// at once on two threads and joined along it; the line is chosen from the inputs alone, so the
/// mesh is the same under any thread count.
class RegionTriangulation {
 public:
  RegionTriangulation(const Region& A, FillRule fill_a, const Region& B, FillRule fill_b, double max_edge);
  ~RegionTriangulation();
  RegionTriangulation(const RegionTriangulation&) = delete;
  RegionTriangulation& operator=(const RegionTriangulation&) = delete;

  RegionMesh mesh();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coremorph::detail
