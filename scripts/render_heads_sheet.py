"""Renders docs/heads_composite.png: three closed heads (one with a thin horn) and the
composite of five, averaged through the sphere domain.

    blender -b --factory-startup --python scripts/render_heads_sheet.py -- --out docs
"""

import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402
from coremorph import synthetic  # noqa: E402
from coremorph.blender import face_objects  # noqa: E402


def horn(p):
    return p + np.exp(-((p - [3.0, 8.5, 3.0]) ** 2).sum(1) / 1.5)[:, None] * [1.0, 4.0, 0.5]


def main():
    _args, out = render_sheet.script_args()
    scene = render_sheet.fresh_scene()
    data = [synthetic.head(k, subdivisions=5, strength=1.5, texture_size=512, moved=horn if k == 2 else None) for k in range(5)]
    heads = [face_objects.create_face_object(f"Head{k}", d, scene.collection) for k, d in enumerate(data)]
    for o in bpy.context.view_layer.objects:
        o.select_set(o in heads)
    bpy.context.view_layer.objects.active = heads[0]
    if bpy.ops.coremorph.composite(face_space=False) != {"FINISHED"}:
        raise SystemExit("head composite failed")
    composite = bpy.context.view_layer.objects.active
    render_sheet.face_portrait_setup(scene)
    render_sheet.top_camera(scene, center=(0, 0.5), ortho_scale=27.0, height=60)
    render_sheet.render_objects(scene, heads[:3] + [composite], os.path.join(out, "heads_composite.png"),
                                os.path.join(out, "frames_heads"))


main()
