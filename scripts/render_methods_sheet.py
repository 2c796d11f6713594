"""The four growth methods side by side on a crescent, in background Blender:

    blender -b --factory-startup --python scripts/render_methods_sheet.py -- --out docs

A disk (A) grows into a crescent (B) that wraps around it, one row per method (perimeter,
midpoint, projection, harmonic). A and B sit underneath in light grey, so a frame that uncovers
the core shows grey through it and one that leaves A∪B shows blue on white. Writes
OUT/methods_crescent.png (columns: frames from t = 0 to 1).
"""

import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
from pairs2d import crescent, disk  # noqa: E402

METHODS = ("perimeter", "midpoint", "projection", "harmonic")
ROW = 2.9


def flat_mesh(name, outline, y, z, material):
    """A flat n-gon mesh object with the outline, at height z."""
    me = bpy.data.meshes.new(name)
    verts = [(float(x), float(v) + y, z) for x, v in outline]
    me.from_pydata(verts, [], [list(range(len(verts)))])
    me.materials.append(material)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def build_scene(frames):
    scene = render_sheet.fresh_scene(1, frames)
    blue = render_sheet.emission_material("Growth", (0.08, 0.25, 0.75))
    grey = render_sheet.emission_material("Inputs", (0.78, 0.78, 0.78))
    a, b = disk(48, 0.8), crescent()
    for row, method in enumerate(METHODS):
        y = -row * ROW
        flat_mesh(f"A_under_{method}", a, y, -0.02, grey)
        flat_mesh(f"B_under_{method}", b, y, -0.02, grey)
        source = flat_mesh(f"A_{method}", a, y, 0.0, blue)
        target = flat_mesh(f"B_{method}", b, y, 0.0, blue)
        render_sheet.grow(source, target, method=method, hide_inputs=True)
    return scene


def main():
    args, out = render_sheet.script_args(frames=7, frames_help="columns in the sheet")
    scene = build_scene(48)
    render_sheet.white_world(scene)
    render_sheet.top_camera(scene, center=(0.45, -1.5 * ROW), ortho_scale=4 * ROW)
    render_sheet.setup_cycles(scene, width=110, height=400)
    frames = np.round(np.linspace(scene.frame_start, scene.frame_end, args.frames)).astype(int)
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, "methods_crescent.png"),
                                      os.path.join(out, "frames_methods"))


main()
