"""Renders the closed-head sheets of the README:

- docs/heads_composite.png: three closed heads (one with a thin horn) and the composite of five,
  averaged through the sphere domain;
- docs/correspondence_front.png and _side.png: a head morphing into another (other features,
  the horn, four times the vertices) by Correspondence Morph, at t = 0, ¼, ½, ¾ and 1.

    blender -b --factory-startup --python scripts/render_heads_sheets.py -- --out docs
"""

import math
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
from coremorph.faces import synthetic  # noqa: E402
from coremorph.blender import face_objects  # noqa: E402


def horn(p):
    return p + np.exp(-((p - [3.0, 8.5, 3.0]) ** 2).sum(1) / 1.5)[:, None] * [1.0, 4.0, 0.5]


def composite_sheet(out):
    scene = render_sheet.fresh_scene()
    data = [synthetic.head(k, subdivisions=5, strength=1.5, texture_size=512, moved=horn if k == 2 else None) for k in range(5)]
    heads = [face_objects.create_face_object(f"Head{k}", d, scene.collection) for k, d in enumerate(data)]
    composite = render_sheet.run_operator(heads, heads[0], bpy.ops.coremorph.composite, face_space=False)
    render_sheet.face_portrait_setup(scene)
    render_sheet.top_camera(scene, center=(0, 0.5), ortho_scale=27.0, height=60)
    render_sheet.render_objects(scene, heads[:3] + [composite], os.path.join(out, "heads_composite.png"),
                                os.path.join(out, "frames_heads"))


def morph_sheets(out):
    scene = render_sheet.fresh_scene(frame_start=1, frame_end=5)
    a = face_objects.create_face_object("HeadA", synthetic.head(0, subdivisions=5, texture_size=512), scene.collection)
    b = face_objects.create_face_object("HeadB", synthetic.head(7, subdivisions=6, strength=2.5, texture_size=512, moved=horn),
                                        scene.collection)
    morph = render_sheet.run_operator([a, b], a, bpy.ops.coremorph.morph_similar)
    key = morph.data.shape_keys.key_blocks["morph: HeadB"]
    for frame, t in zip(range(1, 6), (0.0, 0.25, 0.5, 0.75, 1.0)):
        key.value = t
        key.keyframe_insert("value", frame=frame)
    render_sheet.face_portrait_setup(scene)
    morph.hide_render = False
    render_sheet.top_camera(scene, center=(0, 1.0), ortho_scale=29.0, height=60)
    frames = range(1, 6)
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, "correspondence_front.png"), os.path.join(out, "frames_similar"))
    morph.rotation_euler = (0, math.radians(90), 0)  # the side
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, "correspondence_side.png"), os.path.join(out, "frames_similar"))


def main():
    _args, out = render_sheet.script_args()
    composite_sheet(out)
    morph_sheets(out)


main()
