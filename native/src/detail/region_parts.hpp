#pragma once
// The parts of a triangulation of A∪B (edge-connected components of the absorbed and of the grown
// triangles) and the boundary values of their fields.
#include <algorithm>
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"
#include "detail/region_mesh.hpp"

namespace coremorph::detail {

struct RegionParts {
  std::vector<int> of;         // per triangle: its part, -1 for core
  std::vector<bool> absorbed;  // per part
  int count = 0, core_components = 0;
  // Per part: its triangles, its vertices (mesh indices) and their values: 0 where it touches
  // the core, 1 on the rest of its boundary (in (0, 1] once graded), NaN inside (free); once
  // graded, 0 on its root only and NaN on its other core contacts too. And its triangles'
  // corners as indices into its vertices.
  std::vector<std::vector<int>> triangles, vertices;
  std::vector<std::vector<std::array<int, 3>>> corners;
  std::vector<std::vector<double>> value;
  // Per part, once graded: its core contacts other than its root, which are free: a run number
  // per vertex (-1 elsewhere; empty if the part has no root), and the edges along them that it
  // shares with the core.
  std::vector<std::vector<int>> far_run;
  std::vector<std::vector<std::array<int, 2>>> far_edges;
};

/// Parts per block of a parallel loop over them: all on the calling thread unless they hold
/// enough triangles (some tens of microseconds of work) for waking a pool thread to pay.
inline std::size_t part_grain(const RegionParts& P) {
  std::size_t triangles = 0;
  for (const auto& t : P.triangles) triangles += t.size();
  return triangles >= 400 ? 1 : std::max<std::size_t>(1, std::size_t(P.count));
}

/// The parts of a mesh, with the values of their fields' boundaries: 0 and 1.
RegionParts find_parts(const RegionMesh& m);

/// Grades the values of part p's outer boundary C_out (its boundary away from the core) into
/// (0, 1]: see region_morph.hpp.
void grade_outer_values(const RegionMesh& m, RegionParts& P, int p);

/// Splits m so that every part's field is non-constant on every triangle and edge inside it: an
/// inner edge whose ends are boundary with one value (a chord) at its midpoint, a triangle whose
/// corners all are (an ear) at its centroid, in place (a point inside a part moves nothing else).
/// Returns the number of points added; P is updated to the split mesh.
int split_flat_pieces(RegionMesh& m, RegionParts& P);

}  // namespace coremorph::detail
