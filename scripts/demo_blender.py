"""The demo, run by scripts/demo.sh in background Blender.

A letter C (DejaVu Serif) grows into a G with each of the four growth methods, one row per
method. Saves OUT/demo_2d.blend and renders a Cycles contact sheet OUT/demo_2d.png.
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402

FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf"
METHODS = ("perimeter", "midpoint", "projection", "harmonic")
ROW = 1.05


def build_scene():
    scene = render_sheet.fresh_scene(1, 48)
    font = bpy.data.fonts.load(FONT)
    blue = render_sheet.emission_material("Growth", (0.08, 0.25, 0.75))
    grey = render_sheet.emission_material("Label", (0.45, 0.45, 0.45))
    for row, method in enumerate(METHODS):
        y = -row * ROW
        source = render_sheet.text_object("C", font, y, None, f"C_{method}")
        target = render_sheet.text_object("G", font, y, blue, f"G_{method}")
        render_sheet.grow(source, target, method=method, hide_inputs=True)
        label = render_sheet.text_object(method, font, y + 0.25, grey, f"label_{method}")
        label.data.size = 0.16
        label.location.x = -0.75
    return scene


def main():
    args, out = render_sheet.script_args(frames=8)

    scene = build_scene()
    render_sheet.white_world(scene)
    render_sheet.top_camera(scene, center=(-0.05, 0.35 - 1.5 * ROW), ortho_scale=4.4)
    render_sheet.setup_cycles(scene, width=180, height=440)
    render_sheet.save_and_render(scene, out, "demo_2d", args.frames)


main()
