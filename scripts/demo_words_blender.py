"""The words demo, run by scripts/demo.sh in background Blender.

Words grow into words by harmonic growth of every outline (letters, holes, dots): one row
per pair, in two fonts. Saves OUT/demo_words.blend and renders a Cycles contact sheet
OUT/demo_words.png.
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402

FONTS = {"sans": "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
         "serif": "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf"}
PAIRS = (("CAT", "DOG", "sans"), ("2025", "2026", "sans"), ("Blend", "Blond", "serif"), ("seed", "tree", "serif"))
ROW = 1.0


def bounds(objects):
    """The (lo, hi) of x and y over every shape key of the result meshes."""
    import numpy as np

    pts = []
    for o in objects:
        for kb in o.data.shape_keys.key_blocks:
            co = np.empty(3 * len(kb.data))
            kb.data.foreach_get("co", co)
            pts.append(co.reshape(-1, 3)[:, :2] + np.array(o.location[:2]))
    pts = np.vstack(pts)
    return pts.min(0), pts.max(0)


def build_scene():
    scene = render_sheet.fresh_scene(1, 48)
    fonts = {k: bpy.data.fonts.load(path) for k, path in FONTS.items()}
    blue = render_sheet.emission_material("Growth", (0.08, 0.25, 0.75))
    for row, (a, b, font) in enumerate(PAIRS):
        y = -row * ROW
        source = render_sheet.text_object(a, fonts[font], y, blue, f"{a}_{row}")
        target = render_sheet.text_object(b, fonts[font], y, blue, f"{b}_{row}")
        render_sheet.grow(source, target, hide_inputs=True)
    return scene


def main():
    args, out = render_sheet.script_args(frames=8)
    scene = build_scene()
    render_sheet.white_world(scene)
    lo, hi = bounds([o for o in scene.objects if o.type == "MESH"])
    width, height = 320, 420
    wide, tall = hi - lo
    # The orthographic scale spans the render's larger side.
    scale = 1.08 * (max(wide, tall * width / height) if width >= height else max(tall, wide * height / width))
    render_sheet.top_camera(scene, center=tuple((lo + hi) / 2), ortho_scale=scale)
    render_sheet.setup_cycles(scene, width=width, height=height)
    render_sheet.save_and_render(scene, out, "demo_words", args.frames)


main()
