#pragma once
// Hooks for tests and benchmarks only, apart from the API (bound as _native.testing).
#include "coremorph/types.hpp"

namespace coremorph::testing {

/// Seconds of CGAL's corefine_and_compute_boolean_operations alone on A and B (union,
/// intersection, A−B, B−A): the baseline of the 3D benchmark. A and B: closed, valid meshes.
double boolean_operations_seconds(const TriangleMesh& A, const TriangleMesh& B);

}  // namespace coremorph::testing
