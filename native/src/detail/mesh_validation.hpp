#pragma once
// Checks of a triangle soup that guard the CGAL calls of the 3D morph (see mesh_cgal.cpp for
// which check guards which call), and its one safe repair before them.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "coremorph/mesh_morph.hpp"

namespace coremorph::detail {

/// "1 edge", "3 edges", "2 duplicate vertices".
std::string counted(std::size_t n, const char* what);

/// Non-empty, finite coordinates within the supported range, indices in range, no degenerate
/// (zero-area) faces; in that order. Throws InputError naming `which`.
void check_soup(const TriangleMesh& m, const std::string& which);

/// (boundary edges, edges shared by more than two faces).
std::pair<std::size_t, std::size_t> edge_defects(const TriangleMesh& m);

/// Closed and edge-manifold, or InputError naming `which` with the counts.
void check_topology(const TriangleMesh& m, const std::string& which);

/// Edges walked twice in one direction: their two faces disagree on orientation.
std::size_t misoriented_edges(const TriangleMesh& m);

/// Vertices whose faces form more than one fan (a closed, edge-manifold soup is assumed).
std::size_t nonmanifold_vertices(const TriangleMesh& m);

/// Shells (connected components) of a closed soup.
std::size_t shell_count(const TriangleMesh& m);

/// Vertices with bit-identical coordinates become one and unused ones are dropped; returns
/// how many were merged away.
std::size_t weld_identical_vertices(TriangleMesh& m);

/// The soup checks before CGAL meets a mesh: check_soup, then an open soup whose vertices
/// repeat (STL style) welded (noted in `repairs`), then check_topology. Throws InputError
/// naming `which`.
TriangleMesh checked_soup(const TriangleMesh& input, const std::string& which, std::vector<std::string>& repairs);

}  // namespace coremorph::detail
