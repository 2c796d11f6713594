"""Closed triangle meshes from Blender objects (evaluated, in world space)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import looks as looks_


class Solid(NamedTuple):
    """A morph input: its world-space triangles, and the looks that its pieces carry over."""

    vertices: np.ndarray  # (V,3)
    triangles: np.ndarray  # (F,3)
    looks: looks_.Looks

    @property
    def mesh(self):
        return self.vertices, self.triangles


def evaluated_solid(obj, depsgraph):
    """The evaluated object as a Solid, or None if it is not a mesh with faces."""
    if obj.type != "MESH":
        return None
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        if mesh is None or not len(mesh.polygons):
            return None
        mesh.calc_loop_triangles()
        co = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", co)
        tris = np.empty(len(mesh.loop_triangles) * 3, np.int64)
        mesh.loop_triangles.foreach_get("vertices", tris)
        m = np.array(obj.matrix_world)
        world = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
        tris = tris.reshape(-1, 3)
        return Solid(world, tris, looks_.read(obj, mesh, world, tris))
    finally:
        evaluated.to_mesh_clear()


def world_triangles(obj, depsgraph):
    """(vertices (V,3) world space, triangles (F,3)) of the evaluated object, or None if it is
    not a mesh with faces."""
    solid = evaluated_solid(obj, depsgraph)
    return solid.mesh if solid is not None else None


def solid_inputs(source, target, depsgraph):
    """Both inputs as Solids when both are meshes and one of them is a solid (not flat), else
    None: then they are flat shapes for the 2D morph. Closedness is checked natively."""
    from ..growth import outline

    meshes = [evaluated_solid(o, depsgraph) for o in (source, target)]
    if any(m is None for m in meshes):
        return None

    def flat(points):
        size = float(np.linalg.norm(points.max(0) - points.min(0))) or 1.0
        return outline.fit_plane(points).distances(points).max() <= 1e-5 * size

    if all(flat(m[0]) for m in meshes):
        return None
    return meshes


def voxel_remeshed(solid: Solid, voxel_size, depsgraph_owner) -> Solid:
    """The repair path for self-intersecting (or open, or non-manifold) inputs: Blender's voxel
    remesh of a temporary copy, whose surface is closed, manifold and free of self-intersections.
    It keeps the input's materials, all on the first slot, and no UVs. The temporary datablocks
    are removed again, whatever happens; the inputs are never touched."""
    import bpy

    v, f = solid.mesh
    data = bpy.data.meshes.new("coremorph repair")
    obj = None
    try:
        data.from_pydata(v.tolist(), [], f.tolist())
        obj = bpy.data.objects.new("coremorph repair", data)
        depsgraph_owner.scene.collection.objects.link(obj)
        mod = obj.modifiers.new("repair", "REMESH")
        mod.mode, mod.voxel_size, mod.adaptivity = "VOXEL", float(voxel_size), 0.0
        depsgraph = depsgraph_owner.evaluated_depsgraph_get()
        depsgraph.update()
        out = world_triangles(obj, depsgraph)
    finally:
        if obj is not None:
            bpy.data.objects.remove(obj)
        bpy.data.meshes.remove(data)
    if out is None or not len(out[1]):
        raise ValueError(f"voxel repair at size {voxel_size} left nothing: use a smaller voxel size")
    return Solid(out[0], out[1], looks_.plain(out[0], out[1], solid.looks.materials))
