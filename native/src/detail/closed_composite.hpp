#pragma once
// Composites of closed genus-0 meshes through the sphere domain; composite() hands them here.
#include <vector>

#include "coremorph/face_composite.hpp"

namespace coremorph::detail {

/// Whether a scan has no boundary at all (a closed surface).
bool is_closed(const FaceScan& face);

/// composite() for closed faces: each mapped onto the sphere (sphere_map), the spheres aligned
/// by the landmarks (SphereWarp from the supermesh's to each face's), the supermesh's vertices
/// and texels located on each face there. Segments and the warp constants are not used. Throws
/// InputError as composite() does, and for a face that is open or not of genus 0.
CompositeResult composite_closed(const std::vector<FaceScan>& faces, const FaceScan* supermesh, const CompositeOptions& opt);

}  // namespace coremorph::detail
