// The CGAL calls whose types differ between the CGAL versions coremorph builds with (5.5 in
// Debian 12, 6.0 in Debian 13, 6.2 in sid), kept in this one header.
#pragma once

#include <CGAL/version.h>

#if CGAL_VERSION_NR >= 1060000000
#include <CGAL/AABB_traits_3.h>
#include <CGAL/AABB_triangle_primitive_3.h>
#include <optional>
#else
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <boost/optional.hpp>
#endif

namespace coremorph::detail {

/// The optional type of CGAL's named outputs, such as the four output slots of
/// corefine_and_compute_boolean_operations: boost::optional up to CGAL 5, std::optional from 6.
#if CGAL_VERSION_NR >= 1060000000
template <class T>
using CgalOptional = std::optional<T>;
#else
template <class T>
using CgalOptional = boost::optional<T>;
#endif

/// AABB tree traits and triangle primitives: CGAL 6 names them with _3 and deprecates the
/// old headers.
#if CGAL_VERSION_NR >= 1060000000
template <class K, class Primitive>
using AabbTraits = CGAL::AABB_traits_3<K, Primitive>;
template <class K, class Iterator>
using AabbTrianglePrimitive = CGAL::AABB_triangle_primitive_3<K, Iterator>;
#else
template <class K, class Primitive>
using AabbTraits = CGAL::AABB_traits<K, Primitive>;
template <class K, class Iterator>
using AabbTrianglePrimitive = CGAL::AABB_triangle_primitive<K, Iterator>;
#endif

/// A Constrained_triangulation_plus_2 `Base` that lets a derived class reach its constraint
/// hierarchy (protected): a data member up to CGAL 6.0, a member function from 6.1.
template <class Base>
class CtpWithHierarchy : public Base {
 protected:
  auto& constraint_hierarchy() {
#if CGAL_VERSION_NR >= 1060100000
    return this->hierarchy();
#else
    return this->hierarchy;
#endif
  }
};

}  // namespace coremorph::detail
