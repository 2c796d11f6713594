#pragma once
// 3D core-based growth morph between two closed triangle meshes (report §4.3, app. B.3–B.5).
//
// The result is a list of pieces. Each piece is a fixed triangle mesh whose vertices move, and
// it is visible during a time interval. Frame(0) is A, frame(1) is B.
//
// Harmonic growing has three pieces: A at t = 0, B at t = 1 and between them the
// boundary of core ∪ {u ≤ s} for a harmonic field u in each part, on the part's own
// tetrahedral mesh (detail/solid_growth.hpp): closed and nested in every frame, with no swap,
// showing the inputs' own triangles wherever the growth has reached.
//
// Perimeter growing has two pieces. One mesh cannot carry the connectivity change of
// Fig. 4.12, so the swap happens between pieces:
//   piece 0 = A (corefined), visible [0, ½]: every part surface of A collapses along BFS
//             parents onto the intersection chains;
//   piece 1 = B (corefined), visible [½, 1]: every part surface of B grows out of the chains.
// At t = ½ both are collapsed onto the chains, so the swap shows no jump. Shared (coplanar)
// faces and the chains stay fixed.
//
// Projection growing uses the same two pieces with straight paths. Each part's C_out and C_in
// vertices are matched through Voronoi cells in a plane fitted to the part's chains; piece 0
// moves A's vertices halfway to their partners on B during [0, ½], piece 1 brings B's from
// halfway during [½, 1]. (One supermesh with one path per vertex, as in the report, cannot
// reproduce C_in exactly at the ends; see mesh_morph.cpp.)
//
// Containment: one mesh lies inside the other, so there are no chains. Then each vertex of A
// moves halfway to its closest point on B during [0, ½], and each vertex of B comes from
// halfway to its closest point on A during [½, 1].
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coremorph/growth_options.hpp"
#include "coremorph/types.hpp"

namespace coremorph {

/// The growth methods 3D morphs offer. Harmonic shows a closed solid between the core and A∪B
/// in every frame; Perimeter and Projection do not (see README).
inline constexpr GrowthMethod kMeshGrowthMethods[] = {GrowthMethod::Perimeter, GrowthMethod::Projection,
                                                      GrowthMethod::Harmonic};

struct MeshMorphOptions {
  GrowthMethod method = GrowthMethod::Harmonic;  ///< one of kMeshGrowthMethods
  double edge_length = 0.0;  ///< > 0: isotropic remeshing of both inputs to this edge length
  /// Harmonic: how each part's front follows t (Speed: at an even pace; Area: evenly by
  /// volume; Level: u = t).
  HarmonicTiming timing = HarmonicTiming::Speed;
  /// Harmonic: the spacing of the points that fill the parts' insides; 0: a fortieth of the
  /// diagonal (near the surfaces, their own triangles' size rules).
  double cell_size = 0.0;
  std::function<void(double)> progress;  ///< called with a fraction in [0,1]; may be empty
};

struct MeshMorphInfo {
  int chain_vertices = 0;    ///< vertices on intersection chains (in A's corefined copy); 0 for Harmonic
  int absorbed_parts = 0;    ///< surface components of A outside B (Harmonic: solid parts of A∖B)
  int grown_parts = 0;       ///< surface components of B outside A (Harmonic: solid parts of B∖A)
  bool contained = false;    ///< one solid inside the other: the surfaces do not cross
  int tetrahedra = 0;        ///< Harmonic: tetrahedra of the parts' meshes
  int seeded_parts = 0;      ///< Harmonic: parts that grow from or shrink to a seed (islands, cavities)
  int fanned_parts = 0;      ///< Harmonic: slivers too thin to tetrahedralise, filled from their centroid
};

class PieceMotion;  // detail: how the piece's vertices move

/// One visible mesh of the morph: fixed faces, moving vertices, a visibility interval.
class MeshPiece {
 public:
  MeshPiece(std::vector<Tri> faces, double t0, double t1, std::shared_ptr<const PieceMotion> motion,
            std::vector<int> source_faces = {});
  /// A piece whose faces come from both inputs: per face its input (0: A, 1: B), and per
  /// vertex its rest position, where it lies while its face is shown whole.
  MeshPiece(std::vector<Tri> faces, double t0, double t1, std::shared_ptr<const PieceMotion> motion,
            std::vector<int> source_faces, std::vector<signed char> source_inputs, std::vector<Vec3> rest);
  const std::vector<Tri>& faces() const { return faces_; }
  /// Per face, the face of its input that it lies in, so that materials and UVs carry over; -1
  /// where that is unknown (after remeshing) or none (a growth front).
  const std::vector<int>& source_faces() const { return source_faces_; }
  /// Per face, its input: 0 for A, 1 for B. Empty for a piece of one input (A for piece 0 of
  /// Perimeter and Projection and of Harmonic, B for piece 1).
  const std::vector<signed char>& source_inputs() const { return source_inputs_; }
  /// Per vertex, a rest position in its face's input (empty where the input's vertices are).
  const std::vector<Vec3>& rest_positions() const { return rest_; }
  double visible_from() const { return t0_; }
  double visible_to() const { return t1_; }
  std::size_t vertex_count() const;
  /// Per vertex, BFS steps from the chains: > 0 on C_out, < 0 on C_in, 0 on chains (report
  /// Fig. 4.11). Empty for Projection and Harmonic pieces.
  const std::vector<int>& topological_distance() const;
  /// Vertex positions at global time t (clamped to the piece's interval): out is K×3.
  void evaluate(double t, Interpolation interpolation, double* out) const;
  /// Positions at `count` times: out is count×K×3 (frames are computed in parallel).
  void sample(const double* times, std::size_t count, Interpolation interpolation, double* out) const;

 private:
  std::vector<Tri> faces_;
  std::vector<int> source_faces_;
  std::vector<signed char> source_inputs_;
  std::vector<Vec3> rest_;
  double t0_, t1_;
  std::shared_ptr<const PieceMotion> motion_;
};

struct MeshMorph {
  std::vector<MeshPiece> pieces;
  std::vector<std::string> repairs;  ///< what validation repaired, e.g. face orientation
  MeshMorphInfo info;
};

/// Builds the growth morph from closed mesh A to closed mesh B. Throws InputError for bad
/// input: empty, non-finite, degenerate faces, open, non-manifold, self-intersecting,
/// non-orientable, not overlapping, or touching with a zero-volume core.
MeshMorph morph_meshes(const TriangleMesh& A, const TriangleMesh& B, const MeshMorphOptions& options = {});

}  // namespace coremorph
