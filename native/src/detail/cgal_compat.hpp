// The CGAL calls whose types differ between the CGAL versions coremorph builds with (5.5 in
// Debian 12, 6.0 in Debian 13, 6.2 in sid), kept in this one header.
#pragma once

#include <CGAL/version.h>

#if CGAL_VERSION_NR >= 1060000000
#include <optional>
#else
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

}  // namespace coremorph::detail
