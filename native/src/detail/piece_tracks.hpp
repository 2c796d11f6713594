#pragma once
// Vertex paths of one 3D piece. A vertex is fixed, follows a tree path toward a chain root
// (Perimeter growing: BFS parents), or moves straight to a target point.
#include <cstdint>
#include <vector>

#include "coremorph/mesh_morph.hpp"
#include "detail/piece_motion.hpp"

namespace coremorph {

class PieceTracks : public PieceMotion {
 public:
  enum Mode : std::uint8_t { kFixed, kTree, kStraight };

  std::vector<Vec3> pos;         ///< each vertex's own position (its end of the path)
  std::vector<Mode> mode;
  std::vector<int> parent;       ///< kTree: next vertex toward the root (-1 at a root)
  std::vector<Vec3> target;      ///< kStraight: the other end of the path
  std::vector<char> grows;       ///< per vertex: 0 starts at pos and ends at the root/target; 1 reverse
  double t0 = 0, t1 = 1;         ///< global time interval that maps to the path
  /// Topological distance (BFS steps from the chains): positive on C_out (outside the other
  /// mesh), negative on C_in (inside it), 0 on chains and shared faces. Perimeter pieces only.
  std::vector<int> distance;

  /// Builds the derived tables (arc lengths to the roots, ancestor jumps). Call once.
  void finalize();
  std::size_t vertex_count() const override { return pos.size(); }
  void evaluate(double t, Interpolation interpolation, double* out) const override;
  const std::vector<int>& topological_distance() const override { return distance; }

 private:
  Vec3 along_tree(int v, double s, Interpolation interpolation) const;
  int ancestor(int v, int k) const;

  std::vector<double> up_;        ///< arc length from a vertex to its root
  std::vector<int> depth_;
  std::vector<std::vector<int>> jump_;  ///< jump_[k][v]: the 2^k-th ancestor, -1 past the root
};

}  // namespace coremorph
