"""Contact sheet of 3D growth, one row per method: a ball grows into a five-fingered blob
(marching-cubes metaballs) and CGAL's knot grows into itself turned 25°, t = 0 … 1 from left to
right. Run in background Blender; writes OUT/growth3d.png.

    blender -b --factory-startup --python scripts/render_growth3d_sheet.py -- --out docs
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
import solids3d  # noqa: E402

METHODS = ("perimeter", "projection", "harmonic")


def build_scene():
    scene = render_sheet.fresh_scene(1, 48)
    pairs = [("hand", *solids3d.built_pairs()["ball → five-fingered blob (metaballs)"])]
    if os.path.exists(solids3d.CGAL_DATA):
        pairs.append(("knot", *solids3d.cgal_pairs()["knot → knot turned 25° (CGAL knot1.off)"]))
    mat_a, mat_b = render_sheet.principled("A", (0.25, 0.45, 0.8)), render_sheet.principled("B", (0.8, 0.45, 0.2))
    row = 0
    for name, a, b in pairs:
        for method in METHODS:
            loc = (0, 0, -3.0 * row)
            src = render_sheet.mesh_object(f"{name}_{method}_A", a, loc)
            tgt = render_sheet.mesh_object(f"{name}_{method}_B", b, loc)
            src.data.materials.append(mat_a)
            tgt.data.materials.append(mat_b)
            render_sheet.grow(src, tgt, method=method, hide_inputs=True)
            row += 1
    return scene, row


def light_and_camera(scene, rows):
    render_sheet.sun_and_front_camera(scene, ortho_scale=3.0 * rows, location=(0.0, -12, -1.5 * (rows - 1)))


def main():
    args, out = render_sheet.script_args(frames=5)
    scene, rows = build_scene()
    light_and_camera(scene, rows)
    render_sheet.setup_cycles(scene, width=160, height=160 * rows // 1, samples=8)
    step = (scene.frame_end - scene.frame_start) / (args.frames - 1)
    frames = [round(scene.frame_start + k * step) for k in range(args.frames)]
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, "growth3d.png"), os.path.join(out, "frames_growth3d"))


main()
