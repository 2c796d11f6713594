#pragma once
// The harmonic field of one part of a 2D outline morph: the part triangulated (part_mesh), and
// Laplace's equation solved with cotangent weights for u = 1 on the outer chain O and u = 0 on
// the inner chain I; the share of the part's area below each level of u.
#include <array>
#include <vector>

#include "detail/part_mesh.hpp"
#include "detail/sublevel_area.hpp"

namespace coremorph::detail {

struct HarmonicField {
  PartMesh mesh;
  std::vector<double> u;     ///< per mesh vertex, in [0,1]
  std::vector<Vec2> grad;    ///< of u, per triangle (u is linear on each)
};

/// Meshes the part and solves for u (one sparse Cholesky factorisation). Throws as mesh_part.
HarmonicField solve_harmonic(const std::vector<Vec2>& O, const std::vector<Vec2>& I);

/// u at point p, by barycentric interpolation in the triangle holding it (tests; linear search).
/// Returns -1 when p is in no triangle.
double field_value(const HarmonicField& field, Vec2 p);

/// Share of the part's area where u ≤ level, exactly (u is linear on each triangle), for many
/// levels: the triangles are gathered once, in order of their highest value of u, and each one
/// partly below a level is measured by the region growth's formula (sublevel_area.hpp).
class AreaShares {
 public:
  explicit AreaShares(const HarmonicField& field);
  double below(double level) const;

 private:
  struct Corners {
    TriangleLevels at;  ///< the corners' levels, ascending
    double area;
  };
  std::vector<Corners> tri_;  ///< by their highest level
  std::vector<double> whole_;  ///< whole_[k]: area of tri_[0 .. k)
};

/// AreaShares(field).below(level), once.
double area_share_below(const HarmonicField& field, double level);

}  // namespace coremorph::detail
