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

/// Share of the part's area where u ≤ level (u is linear on each triangle), for many levels:
/// the region growth's sublevel measure (sublevel_area.hpp) on the logits of u, exact on parts
/// of up to 1000 triangles and within a fraction of a percent on larger ones.
class AreaShares {
 public:
  explicit AreaShares(const HarmonicField& field);
  double below(double level) const;

 private:
  SublevelArea area_;
};

/// AreaShares(field).below(level), once.
double area_share_below(const HarmonicField& field, double level);

}  // namespace coremorph::detail
