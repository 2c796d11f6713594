#pragma once
// Remeshing of face composites (report §7.2.1): the supermesh's vertices located on a warped
// scan in the common image plane, and lifted onto the scan's own surface.
#include <array>
#include <vector>

#include "coremorph/face_composite.hpp"

namespace coremorph::detail {

/// A point on a triangle mesh: triangle index (-1: none) and barycentric coordinates.
using Hit = MeshPoint;

/// For each query point (queries: #Q×2 with depths #Q), the triangle of (pts2d, tris) holding
/// it whose depth is nearest the query's own: where the projected surface folds (the sides of
/// a face), that picks the right layer. Expected O(1) per query (a uniform grid).
std::vector<Hit> locate_all(const std::vector<Vec2>& queries, const std::vector<double>& query_depth,
                            const std::vector<Vec2>& pts2d, const std::vector<double>& depth, const std::vector<Tri>& tris);

/// The closest point of the triangles (pts2d, tris) to q, as a hit; `distance` gets its
/// distance. Brute force, for the few queries locate_all misses (points on a mesh's border).
Hit nearest_triangle(Vec2 q, const std::vector<Vec2>& pts2d, const std::vector<Tri>& tris, double& distance);

/// The point of the hit triangle of (v, tris) at its barycentric coordinates.
Vec3 lift(const Hit& h, const std::vector<Vec3>& v, const std::vector<Tri>& tris);

/// The supermesh (super2d, super_depth: warped into the image plane; super3d: aligned; its
/// vertex adjacency) remeshed onto one scan (scan2d, scan_depth: warped; scan3d: aligned):
/// #S×3 positions. holes: the scan's hole loops in the image plane. A vertex inside one never
/// takes a position from the scan (what shows through a hole lies behind it): its offset from
/// the supermesh is the biharmonic extension of its placed neighbours' offsets. Vertices off
/// the scan take the mean offset of their placed neighbours, wave by wave. placed_share: the
/// share located on the scan itself; in_holes_share: the share inside its holes; on_scan gets
/// 1 for each vertex located on the scan. Throws InputError when no vertex lands on the scan.
std::vector<Vec3> remesh(const std::vector<Vec2>& super2d, const std::vector<double>& super_depth,
                         const std::vector<Vec3>& super3d, const std::vector<std::vector<int>>& super_adj,
                         const std::vector<Vec2>& scan2d, const std::vector<double>& scan_depth, const FaceScan& scan,
                         const std::vector<Vec3>& scan3d, const std::vector<std::vector<Vec2>>& holes, double& placed_share,
                         double& in_holes_share, std::vector<char>& on_scan);

}  // namespace coremorph::detail
