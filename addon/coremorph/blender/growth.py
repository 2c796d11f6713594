"""One Growth property per morph result: it drives the frames' shape keys and the pieces' visibility.

The result's holder (the 2D object, or the empty that parents the pieces of a 3D morph) has a
custom property `growth` in [0, 1], keyed linearly over the frame range. Frame shape key i (at
morph time t_i) is driven from it through the driver F-curve's own keyframes, a hat
0 → 1 → 0 over t_{i-1}, t_i, t_{i+1} (at DRIVER_SCALE · t): played back it is the same
piecewise-linear blend as keying the values over scene frames, and one F-curve on `growth`
retimes the whole morph. Neighbouring keys' values sum to 1, so the Basis cancels out: it can be a rest shape.

A piece of a 3D morph is shown only while growth is in its interval [t0, t1]: its hide flags
and its scale (0 outside, so that exporters which drop hide flags agree) are driven by simple
expressions, which Blender evaluates without Python, so they play with auto-run scripts off.

A custom property, not a property the add-on registers, so that results keep playing in a
Blender without coremorph. `bake()` replaces the drivers by keyframes on every scene frame,
for exporters that ignore drivers (glTF, USD, Alembic).
"""

from __future__ import annotations

import numpy as np

from . import compat, drivers
from .mesh_data import floats

PROPERTY = "growth"
PATH = f'["{PROPERTY}"]'
BAKED = "coremorph_growth_baked"
INTERVAL = "coremorph_visible"  # (t0, t1) of a piece, on the piece
# The frame keys' drivers read growth × DRIVER_SCALE: Blender (4.3 and later) merges F-curve
# keys less than 0.01 apart whenever a curve updates, and a morph puts hundreds of keys in
# growth 0..1.
DRIVER_SCALE = 1000.0


def add(holder, frame_start: float, frame_end: float) -> None:
    """Gives `holder` the growth property, keyed linearly 0 → 1 over the frame range."""
    holder[PROPERTY] = 0.0
    compat.set_property_range(holder, PROPERTY, 0.0, 1.0,
                              "How far the growth morph has come: 0 is the source, 1 the target")
    fc = compat.ensure_fcurve(holder, PATH, action_name=f"{holder.name}Growth")
    _set_keys(fc, [(frame_start, 0.0), (frame_end, 1.0)], "LINEAR")


def holder_of(obj):
    """The object whose growth drives `obj` (itself, or its parent for a 3D piece), or None."""
    for candidate in (obj, getattr(obj, "parent", None)):
        if candidate is not None and PROPERTY in candidate.keys():
            return candidate
    return None


def drive_frame_keys(key, names, key_times, holder, basis_time=None) -> None:
    """Drives key_blocks[names[i]].value by growth: a hat that is 1 at key_times[i] and 0 at its
    neighbours (basis_time, the Basis's own time, is the first key's left neighbour; without
    it the first key holds 1 to the left, and the Basis is only a rest shape)."""
    n = len(names)
    for i, name in enumerate(names):
        fc = drivers.drive(key, f'key_blocks["{name}"].value', holder, PATH,
                           expression=f"{PROPERTY} * {DRIVER_SCALE:g}", name=PROPERTY)
        left = key_times[i - 1] if i > 0 else basis_time
        pts = ([(left, 0.0)] if left is not None else []) + [(key_times[i], 1.0)]
        if i + 1 < n:
            pts.append((key_times[i + 1], 0.0))
        pts = [(DRIVER_SCALE * t, v) for t, v in pts]
        _set_keys(fc, pts, "LINEAR")


def drive_visibility(obj, t0: float, t1: float, holder) -> None:
    """Shows obj (hide flags, and scale 1 or 0) while t0 ≤ growth ≤ t1."""
    obj[INTERVAL] = [t0, t1]
    if (t0, t1) == (0.0, 1.0):
        return
    outside = f"{PROPERTY} < {t0!r} or {PROPERTY} > {t1!r}"
    for path in ("hide_viewport", "hide_render"):
        drivers.drive(obj, path, holder, PATH, expression=outside, name=PROPERTY)
    for axis in range(3):
        drivers.drive(obj, "scale", holder, PATH, expression=f"0.0 if {outside} else 1.0", index=axis, name=PROPERTY)


def bake(holder, objects, frame_start: int, frame_end: int) -> None:
    """Replaces the growth drivers of `objects` (the holder's result) by keyframes on every frame
    of the range, widened to the growth F-curve's own keys.

    The values come from the growth F-curve as it is now, so a retimed morph bakes retimed.
    """
    growth_fc = _growth_fcurve(holder)
    if growth_fc is not None and growth_fc.keyframe_points:
        first, last = growth_fc.range()
        frame_start, frame_end = min(frame_start, int(np.floor(first))), max(frame_end, int(np.ceil(last)))
    frames = np.arange(frame_start, frame_end + 1, dtype=float)
    growth = np.array([growth_fc.evaluate(f) if growth_fc else holder[PROPERTY] for f in frames])
    for obj in objects:
        key = obj.data.shape_keys if obj.type == "MESH" else None
        if key is not None and key.animation_data:
            for fc in list(key.animation_data.drivers):
                values = [fc.evaluate(DRIVER_SCALE * g) for g in growth]
                path = fc.data_path
                key.animation_data.drivers.remove(fc)
                _set_keys(compat.ensure_fcurve(key, path, action_name=f"{key.name}Action"),
                          list(zip(frames, values)), "LINEAR")
        t0, t1 = obj.get(INTERVAL, (0.0, 1.0))
        if obj.animation_data is None or not obj.animation_data.drivers:
            continue
        for fc in list(obj.animation_data.drivers):
            obj.animation_data.drivers.remove(fc)
        shown = (growth >= t0) & (growth <= t1)
        changes = [0] + [k for k in range(1, len(frames)) if shown[k] != shown[k - 1]]
        for path, on, off, count in (("hide_viewport", 0.0, 1.0, 1), ("hide_render", 0.0, 1.0, 1),
                                     ("scale", 1.0, 0.0, 3)):
            for axis in range(count):
                fc = compat.ensure_fcurve(obj, path, action_name=f"{obj.name}Visibility", index=axis)
                _set_keys(fc, [(frames[k], on if shown[k] else off) for k in changes], "CONSTANT")
    holder[BAKED] = True


def _growth_fcurve(holder):
    ad = holder.animation_data
    if ad is None or ad.action is None:
        return None
    return compat.find_fcurve(ad.action, holder, PATH)


def _set_keys(fc, points, interpolation: str) -> None:
    while fc.keyframe_points:
        fc.keyframe_points.remove(fc.keyframe_points[0], fast=True)
    fc.extrapolation = "CONSTANT"  # before the keys: setting it updates (and merges) them
    fc.keyframe_points.add(len(points))
    fc.keyframe_points.foreach_set("co", floats(points))
    for kp in fc.keyframe_points:  # a few per curve, or one per frame when baked
        kp.interpolation = interpolation
    fc.update()
