"""The face-composite part of the demo, run by scripts/demo.sh in background Blender.

Six built-in faces (the canonical face with varied features, UV layouts and textures) are
averaged into a Composite object. Saves OUT/demo_composite.blend and renders the front views
of four inputs and the composite (last) to OUT/demo_composite.png.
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


def main():
    _args, out = render_sheet.script_args()

    scene = render_sheet.fresh_scene()
    faces = [face_objects.create_face_object(f"Face{k}", synthetic.face(k, strength=1.5, subdivisions=3, texture_size=512),
                                             scene.collection) for k in range(6)]
    for o in bpy.context.view_layer.objects:
        o.select_set(o in faces)
    bpy.context.view_layer.objects.active = faces[0]
    if bpy.ops.coremorph.composite() != {"FINISHED"}:
        raise SystemExit("face composite failed")
    composite = bpy.data.objects["Composite"]
    render_sheet.face_portrait_setup(scene)
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, "demo_composite.blend"))
    render_sheet.render_objects(scene, faces[:4] + [composite], os.path.join(out, "demo_composite.png"),
                                os.path.join(out, "frames_composite"))


main()
