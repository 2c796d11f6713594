"""Renders comparable face stimuli in background Blender: fixed camera, lights and background.

    blender -b --factory-startup --python scripts/render_stimuli.py -- --out DIR
        [--blend FILE.blend --object Composite] [--key "trait: warmth=1" ...]
        [--views front,left30,right30,profile] [--size 512] [--samples 32]
        [--label NAME] [--manifest PATH]

Without --blend it builds a composite from the built-in faces. Each view turns the camera
about the face's up axis through its centre; the face's front is its mean surface normal.
Writes DIR/LABEL_VIEW.png for each view (LABEL: the object's name by default) and a manifest
with every parameter (DIR/manifest.json by default). This file runs as Blender's script
itself, so that coremorph.faces.stimuli can start one background Blender per stimulus.
"""

import argparse
import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Matrix, Vector

if __name__ != "__main__":  # imported with the package, whatever its name (bl_ext.….coremorph as an extension)
    from ..faces.stimuli import VIEWS  # the views' one owner, importable without bpy
else:  # run as Blender's script: the directory that holds the package
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    from coremorph.faces.stimuli import VIEWS

BACKGROUND = (0.5, 0.5, 0.5)
LIGHTS = [  # (name, energy, elevation°, azimuth° from the front)
    ("key", 3.0, 35.0, 30.0),
    ("fill", 1.0, 10.0, -50.0),
]


def built_in_composite():
    import coremorph
    from coremorph.faces import synthetic
    from coremorph.blender import face_objects

    bpy.ops.wm.read_homefile(use_empty=True)
    coremorph.register()
    faces = [face_objects.create_face_object(f"Face{k}", synthetic.face(k, strength=1.5, subdivisions=3, texture_size=512),
                                             bpy.context.scene.collection) for k in range(6)]
    bpy.context.view_layer.update()  # newly linked objects join the view layer on an update
    for o in bpy.context.view_layer.objects:
        o.select_set(o in faces)
    bpy.context.view_layer.objects.active = faces[0]
    if bpy.ops.coremorph.composite() != {"FINISHED"}:
        raise SystemExit("face composite failed")
    return bpy.data.objects["Composite"]


def face_frame(obj):
    """(centre, front, up, height) of the evaluated object in world space."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    mesh.calc_loop_triangles()
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    tri = np.empty(len(mesh.loop_triangles) * 3, np.int64)
    mesh.loop_triangles.foreach_get("vertices", tri)
    ev.to_mesh_clear()
    m = np.array(obj.matrix_world)
    v = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    t = tri.reshape(-1, 3)
    front = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]).sum(0)
    front /= np.linalg.norm(front)
    up = np.array([0.0, 0.0, 1.0]) if abs(front[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    up = up - (up @ front) * front
    up /= np.linalg.norm(up)
    centre = (v.min(0) + v.max(0)) / 2
    height = float(np.ptp(v @ up))
    return centre, front, up, height


def look_at(obj, eye, target, up):
    f = (Vector(target) - Vector(eye)).normalized()
    r = f.cross(Vector(up)).normalized()
    u = r.cross(f)
    obj.matrix_world = Matrix(((r.x, u.x, -f.x, eye[0]), (r.y, u.y, -f.y, eye[1]), (r.z, u.z, -f.z, eye[2]), (0, 0, 0, 1)))


def rotate(vec, axis, degrees):
    return np.array(Matrix.Rotation(math.radians(degrees), 3, Vector(axis)) @ Vector(vec))


def render_stimuli(obj, out, views, size, samples, key_values, label=None, manifest_path=None):
    scene = bpy.context.scene
    for other in scene.objects:
        if other.type in {"MESH", "EMPTY"} and other is not obj:
            other.hide_render = True
    obj.hide_render = False
    keys = obj.data.shape_keys.key_blocks if obj.data.shape_keys else {}
    for name, value in key_values.items():
        if name not in keys:
            raise SystemExit(f"{obj.name} has no shape key {name!r}")
        keys[name].value = value
    centre, front, up, height = face_frame(obj)
    distance = 6.0 * height
    world = bpy.data.worlds.new("Stimulus world")
    scene.world = world
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs[0].default_value = (*BACKGROUND, 1)
    bg.inputs[1].default_value = 1.0
    scene.view_settings.view_transform = "Standard"
    for name, energy, elevation, azimuth in LIGHTS:
        light = bpy.data.objects.new(f"stimulus {name}", bpy.data.lights.new(name, "SUN"))
        light.data.energy = energy
        direction = rotate(rotate(front, np.cross(up, front), -elevation), up, azimuth)
        look_at(light, centre + direction * distance, centre, up)
        scene.collection.objects.link(light)
    cam = bpy.data.objects.new("stimulus camera", bpy.data.cameras.new("stimulus camera"))
    cam.data.type = "ORTHO"
    cam.data.ortho_scale = 1.3 * height
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.seed = 0
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.image_settings.file_format = "PNG"
    os.makedirs(out, exist_ok=True)
    manifest = {
        "object": obj.name,
        "shape_keys": {kb.name: kb.value for kb in keys[1:]} if keys else {},
        "resolution": [size, size], "samples": samples, "engine": "CYCLES", "seed": 0,
        "background": list(BACKGROUND),
        "camera": {"type": "ORTHO", "ortho_scale": cam.data.ortho_scale, "distance": distance,
                   "target": [float(x) for x in centre], "up": [float(x) for x in up]},
        "lights": [{"name": n, "type": "SUN", "energy": e, "elevation_deg": el, "azimuth_deg": az}
                   for n, e, el, az in LIGHTS],
        "views": [],
    }
    for view in views:
        if view not in VIEWS:
            raise SystemExit(f"unknown view {view!r} (known: {', '.join(VIEWS)})")
        yaw = VIEWS[view]
        eye = centre + rotate(front, up, yaw) * distance
        look_at(cam, eye, centre, up)
        path = os.path.join(out, f"{label or obj.name}_{view}.png")
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True)
        manifest["views"].append({"name": view, "yaw_deg": yaw, "file": os.path.basename(path),
                                  "eye": [float(x) for x in eye]})
    with open(manifest_path or os.path.join(out, "manifest.json"), "w", encoding="utf-8") as fh:
        json.dump(manifest, fh, indent=1)
    return manifest


def main(argv):
    parser = argparse.ArgumentParser(prog="render_stimuli")
    parser.add_argument("--out", required=True)
    parser.add_argument("--blend")
    parser.add_argument("--object", default="Composite")
    parser.add_argument("--key", action="append", default=[], help='"NAME=VALUE", e.g. "trait: warmth=1"')
    parser.add_argument("--views", default="front,left30,right30,profile")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--samples", type=int, default=32)
    parser.add_argument("--label", default=None, help="file names LABEL_VIEW.png (default: the object's name)")
    parser.add_argument("--manifest", default=None, help="where the manifest goes (default DIR/manifest.json)")
    args = parser.parse_args(argv)
    if args.blend:
        bpy.ops.wm.open_mainfile(filepath=args.blend)
        obj = bpy.data.objects.get(args.object)
        if obj is None or obj.type != "MESH":
            raise SystemExit(f"{args.blend} has no mesh object {args.object!r}")
    else:
        obj = built_in_composite()
    values = {}
    for item in args.key:
        name, _, value = item.rpartition("=")
        values[name] = float(value)
    return render_stimuli(obj, os.path.abspath(args.out), args.views.split(","), args.size, args.samples, values,
                          args.label, args.manifest)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
