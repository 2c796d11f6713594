#pragma once
// The solid parts of a corefined pair, for harmonic growth in 3D: each part of A∖B (absorbed)
// and of B∖A (grown) as the closed surface that bounds it, made of the inputs' own triangles,
// and the value its field takes on that surface.
//
// A part's boundary is its skin C_out (the input's own faces outside the other solid: A's for an
// absorbed part, B's for a grown one) and its inner surface C_in (the other input's faces inside
// it, which the part shares with the core), oriented outward of the part. Where A and B touch
// face to face from outside, a contact face bounds an absorbed and a grown part; where they
// coincide facing the same way, the face bounds the core and A∪B, and is always shown.
//
// Boundary values: 0 on C_in and contact faces (the part grows from there, or shrinks to
// there), and on C_out the mean of the geodesic distance along the skin from the part's chains
// (where C_in and C_out meet) and the straight distance to C_in, divided by its largest value in
// the part: so a grown part's own skin is revealed from its base to its tip, soonest where the
// core lies just inside it, and an absorbed part's retracts from its tip to its base. A skin
// component with no chain (around the other solid) takes the straight distance alone, over the
// same largest value; an island's skin takes 1.
#include <vector>

#include "coremorph/types.hpp"
#include "detail/mesh_cgal.hpp"

namespace coremorph::detail {

/// What a face of a part's boundary is.
enum class PartFace : signed char { Skin = 0, Inner = 1, Contact = 2 };

struct SolidPart {
  bool absorbed = false;   ///< a part of A∖B; else of B∖A
  std::vector<Tri> faces;  ///< the closed boundary, outward of the part (indices into SolidParts::points)
  std::vector<PartFace> kind;  ///< per face
  std::vector<int> source;     ///< per face: the face of the corefined input it is (A's for absorbed skin, …)
  double volume = 0;           ///< enclosed by faces
};

struct SolidParts {
  std::vector<Vec3> points;       ///< A's corefined vertices, then B's that A does not have
  std::vector<int> of_b;          ///< per vertex of the corefined B: its point
  std::vector<double> value;      ///< per point: its boundary value (see above); NaN on no part
  std::vector<SolidPart> parts;
  std::vector<Tri> fixed_faces;   ///< faces of A and B that coincide facing the same way
  std::vector<int> fixed_source;  ///< per fixed face: its face of the corefined A
  double core_volume = 0, union_volume = 0;
};

/// The parts of a corefined pair, with their boundary values but the skins' (1 until
/// measure_skins). Throws InputError if the solids share no volume.
SolidParts solid_parts(const CorefinedPair& cp);

/// Sets the skins' values (see above): the lesser where two parts' skins touch. Writes only
/// `value`, so it may run while the parts' surfaces are meshed.
void measure_skins(SolidParts& parts);

}  // namespace coremorph::detail
