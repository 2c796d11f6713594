"""Writes growth morphs into Blender: new objects with shape keys, driven by one Growth property.

Shape keys: Basis is the first sampled frame; key i is the frame at time t_i. Each key's value
is driven by the result's `growth` (see growth.py), which is keyed linearly over the frame
range, so that between two keys the shape blends linearly from one sampled frame to the next.

A 3D morph's pieces are children of an empty that holds `growth`; each piece is shown only
during its time interval.
"""

from __future__ import annotations

import concurrent.futures
import contextlib

import numpy as np

import bpy

from . import compat, growth
from . import looks as looks_
from .mesh_data import floats, new_mesh


def _animate(obj, frames3d, times: np.ndarray, holder, rest=None) -> None:
    """Shape keys for frames3d at times (T,), driven by holder's growth: T frames (K,3), as an
    array (T,K,3) or one by one. Basis is the first frame, or `rest` (K,3) when given: then
    every frame gets a key."""
    times = np.asarray(times, float)
    keyed = iter(frames3d)
    if rest is None:
        compat.new_shape_key(obj, "Basis")
        next(keyed)  # the mesh's own positions
        key_times, basis_time = times[1:], times[0]
    else:
        compat.new_shape_key(obj, "Basis").data.foreach_set("co", floats(rest))
        key_times, basis_time = times, None
    names = []
    for k, co in enumerate(keyed, 1):
        kb = compat.new_shape_key(obj, f"grow {k:03d}")
        kb.data.foreach_set("co", floats(co))
        names.append(kb.name)
    key = obj.data.shape_keys
    key.use_relative = True
    growth.drive_frame_keys(key, names, key_times, holder, basis_time)


def bake_polygon_morph(name: str, frames3d: np.ndarray, times: np.ndarray, frame_start: int,
                       frame_end: int, collection, material=None, triangles=None):
    """A new object whose shape keys play frames3d (T,K,3) at times (T,): one n-gon through the
    K vertices of an outline morph, or the fixed (F,3) `triangles` of a region morph (those of
    parts not yet reached have zero area, so each frame shows its region)."""
    mesh = new_mesh(name, frames3d[0], triangles)
    obj = bpy.data.objects.new(name, mesh)
    try:
        if material is not None:
            mesh.materials.append(material)
        growth.add(obj, frame_start, frame_end)
        _animate(obj, frames3d, times, obj)
        collection.objects.link(obj)
    except Exception:
        remove_object(obj)
        raise
    return obj


def _sampled(piece, times: np.ndarray, chunk: int = 4):
    """piece's frames at `times`, one by one. The next `chunk` are sampled on another thread
    while these are written (the native sampler runs without the GIL and calls no bpy), so a
    large growth holds two chunks of frames at once rather than all of them."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        pending = pool.submit(piece.sample, times[:chunk])
        for start in range(0, len(times), chunk):
            frames = pending.result()
            if start + chunk < len(times):
                pending = pool.submit(piece.sample, times[start + chunk:start + 2 * chunk])
            yield from frames


def bake_mesh_morph(name: str, morph, key_count: int, frame_start: int, frame_end: int, collection,
                    looks=(), progress=None, cap_material=None):
    """One object per piece of a 3D morph, with driven shape keys and visibility, parented to
    an empty named `name` that holds their growth. looks[i], if given, is the Looks of piece
    i's input (A, then B): its materials and UVs carry over; a piece of both inputs (harmonic
    growth) takes both, and its fronts cap_material (else B's). Returns the pieces.

    Each piece's Basis is its rest shape, its input (A for piece 0, B for piece 1), so that
    generated texture coordinates come from the whole shape, not a collapsed frame."""
    holder = bpy.data.objects.new(name, None)
    objects, rests = [holder], []
    try:
        growth.add(holder, frame_start, frame_end)
        collection.objects.link(holder)
        for index, piece in enumerate(morph.pieces):
            t0, t1 = piece.visible
            count = max(1, int(round(key_count * (t1 - t0))))
            times = np.linspace(t0, t1, count + 1)
            rest_first = index == 0  # piece 0 rests as A, at its first frame; piece 1 as B, at its last
            rest = piece.at(times[0] if rest_first else times[-1])
            rests.append(rest)
            mesh = new_mesh(f"{name} {index}", rest, piece.faces)
            mesh.polygons.foreach_set("use_smooth", np.ones(len(mesh.polygons), bool))
            if piece.source_inputs is not None:
                if len(looks) == 2 and None not in looks:
                    looks_.apply_growth(mesh, looks[0], looks[1], piece, cap_material)
                elif cap_material is not None:
                    mesh.materials.append(cap_material)
            elif index < len(looks) and looks[index] is not None:
                looks_.apply(mesh, looks[index], piece.faces, piece.source_faces, rest)
            obj = bpy.data.objects.new(f"{name} {index}", mesh)
            objects.append(obj)
            obj.parent = holder  # both at the identity: the piece's world space is unchanged
            _animate(obj, _sampled(piece, times), times, holder, rest=None if rest_first else rest)
            if piece.source_inputs is not None:
                # Harmonic growth: its faces share positions, not vertices; welding each frame (after
                # the shape keys) joins them, drops collapsed faces and lets it shade smooth.
                weld = obj.modifiers.new("Weld", "WELD")
                weld.merge_threshold = 1e-6 * float(np.linalg.norm(np.ptp(rest, axis=0)) or 1.0)
            growth.drive_visibility(obj, t0, t1, holder)
            collection.objects.link(obj)
            if progress:
                progress((index + 1) / len(morph.pieces))
        everything = np.vstack(rests)
        holder.empty_display_size = 0.25 * (float(np.linalg.norm(np.ptp(everything, axis=0))) or 1.0)
    except Exception:
        for obj in reversed(objects):
            remove_object(obj)
        raise
    return objects[1:]


@contextlib.contextmanager
def removed_on_failure(obj):
    """For building a new object: if the block raises, obj (with its mesh, key and actions) and
    every image appended to the yielded list are removed again, so the file is as it was."""
    images = []
    try:
        yield images
    except Exception:
        remove_object(obj)
        for image in images:
            bpy.data.images.remove(image)
        raise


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
