"""Renders docs/holes_composite.png: three scans with holes (eyes, nostrils, hairline, a notch
at the jaw), the composite of seven such scans, and the composite of the same faces whole.

    blender -b --factory-startup --python scripts/render_holes_sheet.py -- --out docs
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
from coremorph.faces import synthetic  # noqa: E402
from coremorph.blender import face_objects  # noqa: E402


def composite_of(scene, data, prefix):
    objs = [face_objects.create_face_object(f"{prefix}{k}", d, scene.collection) for k, d in enumerate(data)]
    return objs, render_sheet.run_operator(objs, objs[0], bpy.ops.coremorph.composite, face_space=False)


def main():
    _args, out = render_sheet.script_args()
    scene = render_sheet.fresh_scene()
    options = dict(strength=1.5, subdivisions=3, texture_size=512)
    scans, holed = composite_of(scene, [synthetic.scan(k, holes=k, **options) for k in range(7)], "Scan")
    _, whole = composite_of(scene, [synthetic.face(k, **options) for k in range(7)], "Face")
    render_sheet.face_portrait_setup(scene)
    render_sheet.render_objects(scene, [scans[2], scans[4], scans[6], holed, whole],
                                os.path.join(out, "holes_composite.png"), os.path.join(out, "frames_holes"))


main()
