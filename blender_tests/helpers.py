"""Scene building and reading helpers for the add-on tests."""

import hashlib

import bpy
import numpy as np

from coremorph.blender import compat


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
    """A digest of every datablock an operator could touch: objects (transform, visibility),
    meshes (positions), shape keys (every key's positions), actions (every keyframe), images
    (size and pixels), materials (node trees), curves and collections (names, members)."""
    h = hashlib.sha256()
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.curves, bpy.data.shape_keys,
                 bpy.data.actions, bpy.data.materials, bpy.data.images, bpy.data.collections):
        for idb in sorted(coll, key=lambda d: d.name):
            h.update(idb.name.encode())
            if isinstance(idb, bpy.types.Mesh):
                co = np.empty(len(idb.vertices) * 3)
                idb.vertices.foreach_get("co", co)
                h.update(co.tobytes())
            elif isinstance(idb, bpy.types.Object):
                h.update(np.array(idb.matrix_world).tobytes())
                h.update(bytes([idb.hide_render, idb.hide_get()]))
            elif isinstance(idb, bpy.types.Key):
                for kb in idb.key_blocks:
                    co = np.empty(len(kb.data) * 3)
                    kb.data.foreach_get("co", co)
                    h.update(kb.name.encode() + co.tobytes() + np.float64(kb.value).tobytes())
            elif isinstance(idb, bpy.types.Action):
                for fc in compat.action_fcurves(idb):
                    pts = np.empty(len(fc.keyframe_points) * 2)
                    fc.keyframe_points.foreach_get("co", pts)
                    h.update(fc.data_path.encode() + pts.tobytes())
            elif isinstance(idb, bpy.types.Image):
                h.update(np.array(idb.size).tobytes())
                if idb.has_data:
                    px = np.empty(len(idb.pixels), np.float32)
                    idb.pixels.foreach_get(px)
                    h.update(px.tobytes())
            elif isinstance(idb, bpy.types.Material) and idb.node_tree is not None:
                h.update(",".join(sorted(n.name for n in idb.node_tree.nodes)).encode())
            elif isinstance(idb, bpy.types.Collection):
                h.update(",".join(sorted(o.name for o in idb.objects)).encode())
    return h.hexdigest()


def select_faces(objs, active):
    """Only objs selected, active the active object."""
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active
