"""Flat shapes from Blender objects: curves, text and meshes, as regions or polygons in a common plane."""

from __future__ import annotations

from typing import List, Tuple

import numpy as np

from ..growth import outline

SHAPE_TYPES = {"MESH", "CURVE", "FONT"}


def world_outlines(obj, depsgraph) -> List[np.ndarray]:
    """Closed outlines of an object's evaluated geometry, in world space: list of (N,3)."""
    if obj.type not in SHAPE_TYPES:
        raise ValueError(f"{obj.name}: a {obj.type.lower()} object is not a flat shape "
                         "(use a curve, a text or a mesh)")
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        if mesh is None or len(mesh.vertices) == 0:
            raise ValueError(f"{obj.name} has no geometry")
        co = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", co)
        co = co.reshape(-1, 3)
        if len(mesh.polygons):
            n_loops, n_faces = len(mesh.loops), len(mesh.polygons)
            loop_verts = np.empty(n_loops, np.int64)
            mesh.loops.foreach_get("vertex_index", loop_verts)
            start = np.empty(n_faces, np.int64)
            total = np.empty(n_faces, np.int64)
            mesh.polygons.foreach_get("loop_start", start)
            mesh.polygons.foreach_get("loop_total", total)
            edges = outline.boundary_edges(start, total, loop_verts)
        else:
            edges = np.empty(len(mesh.edges) * 2, np.int64)
            mesh.edges.foreach_get("vertices", edges)
        loops, _ = outline.closed_loops(edges.reshape(-1, 2))
    finally:
        evaluated.to_mesh_clear()
    m = np.array(obj.matrix_world)
    world = co @ m[:3, :3].T + m[:3, 3]
    return [world[l] for l in loops]


def _common_plane(source, target, depsgraph):
    """Both objects' closed outlines in world space, and the plane they share."""
    loops = {o.name: world_outlines(o, depsgraph) for o in (source, target)}
    for name, ls in loops.items():
        if not ls:
            raise ValueError(f"{name} has no closed outline (close the curve, or fill the mesh)")
    points = np.vstack([l for ls in loops.values() for l in ls])
    plane = outline.fit_plane(points)
    size = float(np.linalg.norm(points.max(0) - points.min(0))) or 1.0
    tol = 1e-5 * size
    for name, ls in loops.items():
        off = float(plane.distances(np.vstack(ls)).max())
        if off > tol:
            raise ValueError(f"inputs are not coplanar: {name} lies up to {off:.4g} off the common plane")
    return loops, plane


def common_plane_regions(source, target, depsgraph) -> Tuple[List[np.ndarray], List[np.ndarray], outline.Plane]:
    """Source and target as regions in their common plane (every closed outline: letters,
    holes, islands, filled even-odd as Blender fills curves and text), plus that plane."""
    loops, plane = _common_plane(source, target, depsgraph)
    return [plane.to_2d(l) for l in loops[source.name]], [plane.to_2d(l) for l in loops[target.name]], plane


def common_plane_polygons(source, target, depsgraph) -> Tuple[np.ndarray, np.ndarray, outline.Plane, List[str]]:
    """Source and target as 2D polygons in their common plane, plus that plane and warnings."""
    loops, plane = _common_plane(source, target, depsgraph)
    warnings = []
    polys = []
    for obj in (source, target):
        poly, warning = outline.select_outline([plane.to_2d(l) for l in loops[obj.name]], obj.name)
        if warning:
            warnings.append(warning)
        polys.append(poly)
    return polys[0], polys[1], plane, warnings
