"""Contact sheets in background Blender: render chosen frames with Cycles, tile them into a PNG."""

import argparse
import math
import os
import sys

import bpy
import numpy as np


def script_args(frames=None, frames_help="frames in the contact sheet", **options):
    """(args, out): the arguments after Blender's "--" (--out, --frames when `frames` is its
    default, and --NAME for each NAME=default of `options`, of the default's type), and --out
    as an absolute folder that exists."""
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="out")
    if frames is not None:
        parser.add_argument("--frames", type=int, default=frames, help=frames_help)
    for name, default in options.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=type(default), default=default)
    args = parser.parse_args(argv)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    return args, out


def setup_cycles(scene, width, height, samples=8):
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.film_transparent = False


def white_world(scene, strength=1.0):
    world = scene.world or bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    bg = world.node_tree.nodes.get("Background")
    bg.inputs[0].default_value = (1, 1, 1, 1)
    bg.inputs[1].default_value = strength
    scene.view_settings.view_transform = "Standard"


def emission_material(name, rgb):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    em = nodes.new("ShaderNodeEmission")
    em.inputs[0].default_value = (*rgb, 1)
    mat.node_tree.links.new(em.outputs[0], out.inputs[0])
    return mat


_registered = False


def fresh_scene(frame_start=1, frame_end=48):
    """An empty file with the add-on registered and the given frame range (again and again
    within one script)."""
    import coremorph

    global _registered
    if _registered:
        coremorph.unregister()
    bpy.ops.wm.read_homefile(use_empty=True)
    coremorph.register()
    _registered = True
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = frame_start, frame_end
    return scene


def grow(source, target, **options):
    """Selects source, then target (active), and runs the Growth Morph with `options`."""
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    source.select_set(True)
    target.select_set(True)
    bpy.context.view_layer.objects.active = target
    if bpy.ops.coremorph.grow(**options) != {"FINISHED"}:
        raise SystemExit(f"growth morph failed: {source.name} → {target.name} with {options}")


def top_camera(scene, center, ortho_scale, height=10.0):
    """An orthographic camera looking down −Z at (center, height)."""
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type = "ORTHO"
    cam.data.ortho_scale = ortho_scale
    cam.location = (center[0], center[1], height)
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def run_operator(objects, active, operator, **options):
    """Selects `objects` with `active` active, runs the operator, and returns the object it
    leaves active (what it made); exits when it fails."""
    for o in bpy.context.view_layer.objects:
        o.select_set(o in objects)
    bpy.context.view_layer.objects.active = active
    if operator(**options) != {"FINISHED"}:
        raise SystemExit(f"{operator.idname()} failed")
    return bpy.context.view_layer.objects.active


def face_portrait_setup(scene):
    """Hides every mesh and empty from renders (faces share one place, so render_objects shows
    one at a time), and lights and frames a face from the front, as the face sheets show it."""
    for o in bpy.data.objects:
        if o.type in {"EMPTY", "MESH"}:
            o.hide_render = True
    white_world(scene, strength=0.35)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(-20), math.radians(15), 0)
    scene.collection.objects.link(sun)
    top_camera(scene, center=(0, -0.5), ortho_scale=19.0, height=60)
    setup_cycles(scene, width=240, height=280, samples=16)


def _render(scene, path):
    """Renders the scene to path and returns its pixels (H, W, 4) float, bottom row first."""
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)


def text_object(body, font, y, material, name):
    """A text object at height y with `material`, linked to the scene."""
    curve = bpy.data.curves.new(name, "FONT")
    curve.body, curve.font = body, font
    obj = bpy.data.objects.new(name, curve)
    obj.location.y = y
    bpy.context.scene.collection.objects.link(obj)
    if material is not None:
        curve.materials.append(material)
    return obj


def save_and_render(scene, out, name, count):
    """Saves OUT/NAME.blend, then renders `count` frames spread evenly over the scene's range
    into the contact sheet OUT/NAME.png (single frames in OUT/frames_NAME)."""
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, f"{name}.blend"))
    step = (scene.frame_end - scene.frame_start) / (count - 1)
    frames = [round(scene.frame_start + k * step) for k in range(count)]
    render_contact_sheet(scene, frames, os.path.join(out, f"{name}.png"), os.path.join(out, f"frames_{name}"))


def render_contact_sheet(scene, frames, path, tmp_dir):
    """Renders each frame and writes them side by side to `path` (PNG)."""
    os.makedirs(tmp_dir, exist_ok=True)
    tiles = []
    for k, frame in enumerate(frames):
        scene.frame_set(int(frame))
        tiles.append(_render(scene, os.path.join(tmp_dir, f"frame_{k:02d}.png")))
    _save_row(tiles, path)


def render_objects(scene, objects, path, tmp_dir):
    """Renders each object alone (the others hidden) and writes them side by side to `path`."""
    os.makedirs(tmp_dir, exist_ok=True)
    tiles = []
    for k, shown in enumerate(objects):
        for o in objects:
            o.hide_render = o is not shown
        tiles.append(_render(scene, os.path.join(tmp_dir, f"object_{k:02d}.png")))
    _save_row(tiles, path)


def _save_row(tiles, path):
    sep = np.zeros((tiles[0].shape[0], 2, 4), np.float32)
    sep[..., 3] = 1
    row = np.concatenate([t if i == 0 else np.concatenate([sep, t], 1) for i, t in enumerate(tiles)], axis=1)
    h, w = row.shape[:2]
    sheet = bpy.data.images.new("contact_sheet", w, h, alpha=True)
    sheet.pixels.foreach_set(row.reshape(-1))
    sheet.filepath_raw = path
    sheet.file_format = "PNG"
    sheet.save()
    bpy.data.images.remove(sheet)


def mesh_object(name, mesh, location):
    v, f = mesh
    data = bpy.data.meshes.new(name)
    data.from_pydata([tuple(p) for p in v], [], [tuple(int(i) for i in t) for t in f])
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj


def principled(name, rgb, roughness=0.45):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1)
    bsdf.inputs["Roughness"].default_value = roughness
    return mat


def sun_and_front_camera(scene, ortho_scale, location):
    """A white world, a sun from the upper left and an orthographic camera looking along +y."""
    white_world(scene, strength=0.6)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = 3.5
    sun.rotation_euler = (math.radians(40), math.radians(-30), math.radians(20))
    scene.collection.objects.link(sun)
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type = "ORTHO"
    cam.data.ortho_scale = ortho_scale
    cam.location = location
    cam.rotation_euler = (math.radians(90), 0, 0)
    scene.collection.objects.link(cam)
    scene.camera = cam


def checker_material(name, light, dark, squares=8, size=64):
    """A material of a size² checker image (squares × squares), sampled without blending."""
    y, x = np.mgrid[:size, :size]
    on = (((x * squares) // size + (y * squares) // size) % 2)[..., None].astype(bool)
    pixels = np.where(on, np.array([*light, 1.0]), np.array([*dark, 1.0])).astype(np.float32)
    image = bpy.data.images.new(name, size, size)
    image.pixels.foreach_set(pixels.reshape(-1))
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tex = mat.node_tree.nodes.new("ShaderNodeTexImage")
    tex.image, tex.interpolation = image, "Closest"
    mat.node_tree.links.new(tex.outputs["Color"], mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"])
    return mat
