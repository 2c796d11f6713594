"""docs/textured_growth.png: a 3D growth morph of two checker-textured UV spheres, in Cycles.

    blender -b --factory-startup --python scripts/render_textured_sheet.py -- --out docs

Piece 0 shows A's texture and piece 1 B's, through UVs carried across corefinement's split
faces: a seam or smear in the checkers would show a wrong UV.
"""

import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
sys.path.insert(0, HERE)

import render_sheet  # noqa: E402


def uv_sphere(name, location, material):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=1.0, location=location)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.materials.append(material)
    return obj


def main():
    _, out = render_sheet.script_args()
    scene = render_sheet.fresh_scene(1, 25)
    a = uv_sphere("A", (0, 0, 0), render_sheet.checker_material("A checker", (0.8, 0.1, 0.1), (0.9, 0.9, 0.9)))
    b = uv_sphere("B", (0.9, 0, 0.2), render_sheet.checker_material("B checker", (0.1, 0.1, 0.8), (0.9, 0.9, 0.2)))
    render_sheet.grow(a, b, method="perimeter", shape_keys=12, hide_inputs=True)
    render_sheet.setup_cycles(scene, width=240, height=180, samples=8)
    scene.render.film_transparent = True
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.location, cam.rotation_euler = (0.45, -5.5, 1.5), (1.3, 0, 0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.rotation_euler = (0.7, 0.2, 0.5)
    scene.collection.objects.link(sun)
    render_sheet.render_contact_sheet(scene, [1, 7, 13, 19, 25], os.path.join(out, "textured_growth.png"),
                                      os.path.join(out, "frames_textured"))


main()
