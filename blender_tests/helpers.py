"""Scene building and reading helpers for the add-on tests."""

import hashlib

import bpy
import numpy as np


def mesh_polygon(name, points, z=0.0, matrix=None):
    """A mesh object holding one n-gon through 2D points at height z."""
    pts = np.asarray(points, float)
    verts = [(x, y, z) for x, y in pts]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], [list(range(len(verts)))])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    if matrix is not None:
        obj.matrix_world = matrix
    return obj


def poly_curve(name, points, cyclic=True):
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "2D"
    spline = curve.splines.new("POLY")
    spline.points.add(len(points) - 1)
    co = np.c_[np.asarray(points, float), np.zeros(len(points)), np.ones(len(points))]
    spline.points.foreach_set("co", co.reshape(-1))
    spline.use_cyclic_u = cyclic
    obj = bpy.data.objects.new(name, curve)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def select(source, target):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    source.select_set(True)
    target.select_set(True)
    bpy.context.view_layer.objects.active = target


def evaluated_world_vertices(obj, frame):
    scene = bpy.context.scene
    scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    ev.to_mesh_clear()
    m = np.array(obj.matrix_world)
    return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]


def file_digest():
    """A digest of the datablocks an operator could touch."""
    h = hashlib.sha256()
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.curves, bpy.data.shape_keys,
                 bpy.data.actions, bpy.data.materials, bpy.data.images, bpy.data.collections):
        for idb in sorted(coll, key=lambda d: d.name):
            h.update(idb.name.encode())
            if isinstance(idb, bpy.types.Mesh):
                co = np.empty(len(idb.vertices) * 3)
                idb.vertices.foreach_get("co", co)
                h.update(co.tobytes())
            if isinstance(idb, bpy.types.Object):
                h.update(np.array(idb.matrix_world).tobytes())
                h.update(bytes([idb.hide_render, idb.hide_get()]))
    return h.hexdigest()
