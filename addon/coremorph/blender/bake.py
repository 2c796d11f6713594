"""Writes growth morphs into Blender: new objects with shape keys and keyframes.

Shape keys: Basis is the first sampled frame; key i is the frame at time t_i. Key i is keyed
0 → 1 → 0 at the scene frames of t_{i-1}, t_i, t_{i+1} with linear interpolation, so that
between two keys the shape blends linearly from one sampled frame to the next. At the first
frame every key is 0 (the Basis); at the last the last key is 1.

3D pieces are shown only during their time interval: hide_viewport and hide_render are keyed
with constant interpolation.
"""

from __future__ import annotations

import numpy as np

import bpy

from . import compat
from .mesh_data import new_mesh


def scene_frames(frame_start: int, frame_end: int, times) -> np.ndarray:
    """Scene frames of morph times in [0, 1]."""
    return frame_start + (frame_end - frame_start) * np.asarray(times, float)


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


def write_visibility_keys(obj, frame_show: float, frame_hide: float, frame_start: float, frame_end: float) -> None:
    """Shows obj from frame_show to frame_hide (inclusive), hidden elsewhere in the range."""
    for path in ("hide_viewport", "hide_render"):
        fc = compat.ensure_fcurve(obj, path, action_name=f"{obj.name}Visibility")
        pts = []
        if frame_show > frame_start:
            pts += [(frame_start, 1.0), (frame_show, 0.0)]
        else:
            pts += [(frame_start, 0.0)]
        if frame_hide < frame_end:
            pts += [(min(frame_hide + 1, frame_end), 1.0)]
        fc.keyframe_points.add(len(pts))
        fc.keyframe_points.foreach_set("co", np.array(pts, float).reshape(-1))
        for kp in fc.keyframe_points:
            kp.interpolation = "CONSTANT"
        fc.update()


def _animate(obj, frames3d: np.ndarray, frames: np.ndarray) -> None:
    obj.shape_key_add(name="Basis", from_mix=False)
    names = []
    for k, co in enumerate(frames3d[1:], 1):
        kb = obj.shape_key_add(name=f"grow {k:03d}", from_mix=False)
        kb.data.foreach_set("co", np.asarray(co, np.float64).reshape(-1))
        names.append(kb.name)
    key = obj.data.shape_keys
    key.use_relative = True
    write_value_keys(key, names, frames)


def bake_polygon_morph(name: str, frames3d: np.ndarray, times: np.ndarray, frame_start: int,
                       frame_end: int, collection, material=None):
    """A new object whose shape keys play frames3d (T,K,3) at times (T,)."""
    mesh = new_mesh(name, frames3d[0])
    obj = bpy.data.objects.new(name, mesh)
    try:
        if material is not None:
            mesh.materials.append(material)
        _animate(obj, frames3d, scene_frames(frame_start, frame_end, times))
        collection.objects.link(obj)
    except Exception:
        remove_object(obj)
        raise
    return obj


def bake_mesh_morph(name: str, morph, key_count: int, frame_start: int, frame_end: int, collection,
                    material=None, progress=None):
    """One object per piece of a 3D morph, with shape keys, value and visibility keyframes."""
    objects = []
    try:
        for index, piece in enumerate(morph.pieces):
            t0, t1 = piece.visible
            count = max(1, int(round(key_count * (t1 - t0))))
            times = np.linspace(t0, t1, count + 1)
            frames3d = piece.sample(times)
            mesh = new_mesh(f"{name} {index}", frames3d[0], piece.faces)
            mesh.polygons.foreach_set("use_smooth", np.ones(len(mesh.polygons), bool))
            obj = bpy.data.objects.new(f"{name} {index}", mesh)
            objects.append(obj)
            if material is not None:
                mesh.materials.append(material)
            frames = scene_frames(frame_start, frame_end, times)
            _animate(obj, frames3d, frames)
            if (t0, t1) != (0.0, 1.0):
                write_visibility_keys(obj, frames[0], frames[-1], frame_start, frame_end)
            obj["coremorph_visible"] = [t0, t1]
            collection.objects.link(obj)
            if progress:
                progress((index + 1) / len(morph.pieces))
    except Exception:
        for obj in objects:
            remove_object(obj)
        raise
    return objects


def remove_object(obj) -> None:
    """Removes an object this module created, with its mesh, key and actions."""
    mesh = obj.data
    key = mesh.shape_keys if mesh is not None else None
    actions = []
    for holder in (key, obj):
        if holder is not None and holder.animation_data and holder.animation_data.action:
            actions.append(holder.animation_data.action)
    bpy.data.objects.remove(obj)
    if mesh is not None and mesh.users == 0:
        bpy.data.meshes.remove(mesh)
    for action in actions:
        if action.users == 0:
            bpy.data.actions.remove(action)
