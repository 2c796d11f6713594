#pragma once
// The parts of a triangulation of A∪B (edge-connected components of the absorbed and of the grown
// triangles) and the boundary values of their fields.
#include <algorithm>
#include <array>
#include <vector>

#include "coremorph/vec2.hpp"
#include "detail/logit_field.hpp"
#include "detail/region_mesh.hpp"

namespace coremorph::detail {

struct RegionParts {
  std::vector<int> of;         // per triangle: its part, -1 for core
  std::vector<bool> absorbed;  // per part
  int count = 0, core_components = 0;
  std::vector<std::array<int, 2>> outline;  // the edges of A∪B's outline: (triangle, its corner opposite)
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

/// A part's core contacts: per vertex its run (-1 off the core); per run its length and its
/// least point (x, then y); and the edges along them that the part shares with the core.
struct ContactRuns {
  std::vector<int> of;
  std::vector<double> length;
  std::vector<Vec2> least;
  std::vector<std::array<int, 2>> edges;
};

/// A part's boundary before grading, in its local vertex numbering: its points, which of them
/// touch the core, whether any lies on C_out, its rim edges and its core contacts.
struct PartBoundary {
  std::vector<Vec2> points;
  std::vector<char> contact;
  bool outer = false;
  std::vector<WeightedEdge> rim;
  ContactRuns runs;
  /// Whether the part has a root: it touches the core and has a boundary away from it.
  bool rooted() const { return outer && !runs.length.empty(); }
};

/// Read off part p's values before grading (0 on the core, 1 on C_out).
PartBoundary part_boundary(const RegionMesh& m, const RegionParts& P, int p);

/// The longest run; lengths within rounding of each other (a symmetric input's two contacts)
/// are told apart by their least points.
int longest_run(const ContactRuns& runs);

/// C_out's graded values with run `root_run` of b as the root: in (0, 1] on C_out, NaN elsewhere
/// (the part's values may be graded already: only their sign is read).
/// reach, if given: per vertex, those values on C_out and elsewhere the distance from the root
/// over the same largest one, a rough shape of the field that a solve would give.
std::vector<double> outer_grades(const RegionParts& P, int p, const PartBoundary& b, int root_run,
                                 std::vector<double>* reach = nullptr);

/// Parts per block of a parallel loop over them (all of them, or those listed): all on the
/// calling thread unless they hold enough triangles (some tens of microseconds of work) for
/// waking a pool thread to pay.
inline std::size_t part_grain(const RegionParts& P, const std::vector<int>* listed = nullptr) {
  std::size_t triangles = 0, count = 0;
  for (int p = 0; p < P.count; ++p)
    if (!listed || std::binary_search(listed->begin(), listed->end(), p)) triangles += P.triangles[std::size_t(p)].size(), ++count;
  return triangles >= 400 ? 1 : std::max<std::size_t>(1, count);
}

/// The parts of a mesh, with the values of their fields' boundaries: 0 and 1.
RegionParts find_parts(const RegionMesh& m);

/// Grades the values of part p's outer boundary C_out (its boundary away from the core) into
/// (0, 1] from its root, its longest core contact: see region_morph.hpp.
void grade_outer_values(const RegionMesh& m, RegionParts& P, int p);

/// Roots part p at run `root_run` of b: C_out takes `grade` (from outer_grades), the root 0 and
/// the other contacts are freed (NaN, with far_run and far_edges). Part p may be rooted already.
void root_part_at(RegionParts& P, int p, const PartBoundary& b, int root_run, const std::vector<double>& grade);

/// Splits m so that every part's field is non-constant on every triangle and edge inside it: an
/// inner edge whose ends are boundary with one value (a chord) at its midpoint, a triangle whose
/// corners all are (an ear) at its centroid, in place (a point inside a part moves nothing else).
/// Returns the number of points added; P is updated to the split mesh.
int split_flat_pieces(RegionMesh& m, RegionParts& P);

}  // namespace coremorph::detail
