"""The 3D part of the demo, run by scripts/demo.sh in background Blender.

A sphere grows a curved horn: Harmonic growing (the default) in the top row, Perimeter below.
The data is built in. Saves OUT/demo_3d.blend and renders the contact sheet OUT/demo_3d.png.
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
from coremorph.testing import primitives  # noqa: E402


mesh_object, principled = render_sheet.mesh_object, render_sheet.principled


def build_scene():
    scene = render_sheet.fresh_scene(1, 48)
    pairs = [
        ("harmonic", primitives.uv_sphere(rings=32, segments=64), primitives.sphere_with_horn(rings=32, segments=64), (0, 0, 0)),
        ("perimeter", primitives.uv_sphere(rings=32, segments=64), primitives.sphere_with_horn(rings=32, segments=64), (0, 0, -3.6)),
    ]
    mat = principled("Horn", (0.75, 0.42, 0.2))
    for method, a, b, loc in pairs:
        src = mesh_object(f"Sphere_{method}", a, loc)
        tgt = mesh_object(f"Horned_{method}", b, loc)
        tgt.data.materials.append(mat)
        render_sheet.grow(src, tgt, method=method, hide_inputs=True)
    return scene


def light_and_camera(scene):
    render_sheet.sun_and_front_camera(scene, ortho_scale=8.0, location=(0.35, -12, -1.2))


def main():
    args, out = render_sheet.script_args(frames=8)
    scene = build_scene()
    light_and_camera(scene)
    render_sheet.setup_cycles(scene, width=200, height=400, samples=12)
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, "demo_3d.blend"))
    step = (scene.frame_end - scene.frame_start) / (args.frames - 1)
    frames = [round(scene.frame_start + k * step) for k in range(args.frames)]
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, "demo_3d.png"), os.path.join(out, "frames_3d"))


main()
