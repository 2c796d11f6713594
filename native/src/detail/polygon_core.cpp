// CGAL 2D Booleans and simplicity checks. The only translation unit of the 2D morph that
// includes CGAL: it is slow to compile, so nothing else should.
#include "detail/polygon_core.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <iterator>
#include <stdexcept>

#include "coremorph/errors.hpp"

namespace coremorph::detail {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

template <class K>
CGAL::Polygon_2<K> to_cgal(const std::vector<Vec2>& pts) {
  CGAL::Polygon_2<K> poly;
  for (const Vec2& p : pts) poly.push_back(typename K::Point_2(p.x, p.y));
  return poly;
}

// The nearest double to an exact coordinate. CGAL::to_double on a lazy number returns its
// interval's midpoint while the interval is narrower than 1e-5 of its value, which put the
// intersection vertices of near-parallel edges 1e-7 off both inputs.
double nearest_double(const Epeck::FT& v) {
  const auto& approx = v.approx();
  return approx.inf() == approx.sup() ? approx.inf() : CGAL::to_double(v.exact());
}

}  // namespace

void check_simple(const std::vector<Vec2>& polygon, const std::string& which) {
  // Polygon_2::is_simple runs a sweep with exact predicates (Epick's filtered predicates).
  if (!to_cgal<Epick>(polygon).is_simple())
    throw InputError(which + " polygon is not simple: its boundary intersects itself");
}

std::vector<std::vector<Vec2>> intersect(const std::vector<Vec2>& A, const std::vector<Vec2>& B) {
  // Guarded by the caller: A and B are simple, counter-clockwise and have ≥ 3 vertices,
  // which are the preconditions of CGAL's regularized Boolean set operations.
  auto pa = to_cgal<Epeck>(A);
  auto pb = to_cgal<Epeck>(B);
  std::vector<CGAL::Polygon_with_holes_2<Epeck>> out;
  CGAL::intersection(pa, pb, std::back_inserter(out));

  std::vector<std::vector<Vec2>> components;
  for (const auto& pwh : out) {
    // A component of the intersection of two simple polygons is simply connected.
    if (pwh.number_of_holes() != 0)
      throw std::runtime_error("polygon core has a hole; this should not happen for simple inputs");
    std::vector<Vec2> ring;
    ring.reserve(pwh.outer_boundary().size());
    for (const auto& p : pwh.outer_boundary().vertices())
      ring.push_back({nearest_double(p.x()), nearest_double(p.y())});
    components.push_back(std::move(ring));
  }
  return components;
}

}  // namespace coremorph::detail
