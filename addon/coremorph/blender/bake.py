"""Writes a growth morph into Blender: a new object with shape keys and value keyframes.

Shape keys: Basis is frame(0); key i ("grow 0.25" …) is the frame at t_i = i/N. Key i is
keyed 0 → 1 → 0 at the frames of t_{i-1}, t_i, t_{i+1} with linear interpolation, so that
between two keys the shape blends linearly from one sampled frame to the next. At the start
frame every key is 0 (the source); at the end frame the last key is 1 (the target).
"""

from __future__ import annotations

import numpy as np

import bpy

from . import compat


def _new_polygon_mesh(name: str, co: np.ndarray):
    mesh = bpy.data.meshes.new(name)
    k = len(co)
    mesh.vertices.add(k)
    mesh.vertices.foreach_set("co", co.reshape(-1))
    mesh.loops.add(k)
    mesh.loops.foreach_set("vertex_index", np.arange(k, dtype=np.int32))
    mesh.polygons.add(1)
    mesh.polygons.foreach_set("loop_start", np.array([0], np.int32))
    mesh.polygons.foreach_set("loop_total", np.array([k], np.int32))
    mesh.update(calc_edges=True)
    return mesh


def key_frames(frame_start: int, frame_end: int, count: int) -> np.ndarray:
    """Scene frames of t_0 … t_N for N = count shape keys."""
    return frame_start + (frame_end - frame_start) * np.linspace(0.0, 1.0, count + 1)


def write_value_keys(key, names, frames) -> None:
    """Keys key_blocks[names[i]].value as a 0→1→0 hat over frames[i], frames[i+1], frames[i+2]."""
    n = len(names)
    for i, name in enumerate(names):
        fc = compat.ensure_fcurve(key, f'key_blocks["{name}"].value', action_name=f"{key.name}Action")
        pts = [(frames[i], 0.0), (frames[i + 1], 1.0)]
        if i + 1 < n:
            pts.append((frames[i + 2], 0.0))
        fc.keyframe_points.add(len(pts))
        fc.keyframe_points.foreach_set("co", np.array(pts, float).reshape(-1))
        for kp in fc.keyframe_points:  # at most three per key: not a per-vertex loop
            kp.interpolation = "LINEAR"
        fc.extrapolation = "CONSTANT"
        fc.update()


def bake_polygon_morph(name: str, frames3d: np.ndarray, times: np.ndarray, frame_start: int,
                       frame_end: int, collection, material=None):
    """A new object whose shape keys play frames3d (T,K,3) at times (T,), T = keys + 1."""
    mesh = _new_polygon_mesh(name, frames3d[0])
    obj = bpy.data.objects.new(name, mesh)
    try:
        if material is not None:
            mesh.materials.append(material)
        obj.shape_key_add(name="Basis", from_mix=False)
        names = []
        for t, co in zip(times[1:], frames3d[1:]):
            kb = obj.shape_key_add(name=f"grow {t:.3f}", from_mix=False)
            kb.data.foreach_set("co", co.reshape(-1))
            names.append(kb.name)
        key = mesh.shape_keys
        key.use_relative = True
        write_value_keys(key, names, key_frames(frame_start, frame_end, len(names)))
        collection.objects.link(obj)
    except Exception:
        remove_object(obj)
        raise
    return obj


def remove_object(obj) -> None:
    """Removes an object this module created, with its mesh, key and action."""
    mesh = obj.data
    key = mesh.shape_keys if mesh is not None else None
    action = key.animation_data.action if key is not None and key.animation_data else None
    bpy.data.objects.remove(obj)
    if mesh is not None and mesh.users == 0:
        bpy.data.meshes.remove(mesh)
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)
