#pragma once
// How the vertices of one 3D piece move: along vertex paths (piece_tracks.hpp) or as the
// sliding corners of sublevel sets (solid_growth.hpp).
#include <cstddef>
#include <vector>

#include "coremorph/mesh_morph.hpp"

namespace coremorph {

class PieceMotion {
 public:
  virtual ~PieceMotion() = default;
  virtual std::size_t vertex_count() const = 0;
  /// Positions at global time t: out is K×3.
  virtual void evaluate(double t, Interpolation interpolation, double* out) const = 0;
  /// Per vertex, BFS steps from the chains (Perimeter pieces); empty otherwise.
  virtual const std::vector<int>& topological_distance() const {
    static const std::vector<int> none;
    return none;
  }
};

}  // namespace coremorph
