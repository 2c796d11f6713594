"""Runs the add-on's three kinds of work in Blender and checks their results: a 2D growth, a
3D growth and a face composite (face space on), with the Python modules that official
Blender builds lack (scipy and the rest of BLOCKED) made unimportable first.

    blender -b --factory-startup --python scripts/smoke_blender.py -- --addon-dir addon
        the checkout's package, registered by hand (blender_tests/test_no_scipy.py)
    blender -b --python scripts/smoke_blender.py -- --extension bl_ext.user_default.coremorph
        an installed extension (scripts/bare_chroot_test.sh); enabled here if it is not yet

Exits 0 when every check passed; prints one line per check.
"""

import argparse
import importlib
import importlib.abc
import pkgutil
import sys

import bpy
import numpy as np

# Packages that Debian's Blender sees through dist-packages but official builds do not have.
BLOCKED = ("scipy", "fontTools", "cv2", "skimage", "dask", "distributed", "shapely", "sklearn", "PIL", "pytest")


PACKAGE = []  # the add-on package's name, once loaded


class Blocker(importlib.abc.MetaPathFinder):
    """Refuses the BLOCKED packages, as if they were not installed."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r} (blocked: official Blender has no such module)", name=name)
        return None


def check(ok, what):
    print(f"smoke: {'ok  ' if ok else 'FAIL'} {what}")
    if not ok:
        raise SystemExit(1)


def load_package(args):
    """The add-on package, registered (checkout) or enabled (extension)."""
    if args.extension:
        import addon_utils

        if not addon_utils.check(args.extension)[1]:
            bpy.ops.preferences.addon_enable(module=args.extension)
        check(addon_utils.check(args.extension)[1], f"extension {args.extension} is enabled")
        return importlib.import_module(args.extension)
    sys.path.insert(0, args.addon_dir)
    pkg = importlib.import_module("coremorph")
    pkg.register()
    return pkg


def import_every_module(pkg):
    names = [m.name for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".")]
    for name in names:
        importlib.import_module(name)
    check(not any(n.split(".")[0] in BLOCKED for n in sys.modules), f"{len(names)} modules import without {', '.join(BLOCKED[:3])} ...")


def mesh_object(name, vertices, faces):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(map(float, v)) for v in vertices], [], [tuple(map(int, f)) for f in faces])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def select(objs, active):
    bpy.context.view_layer.update()  # objects linked since a file was read show up only then
    names = {o.name for o in objs}
    for o in bpy.context.view_layer.objects:
        o.select_set(o.name in names)
    bpy.context.view_layer.objects.active = active


def evaluated(obj, frame):
    """World vertices (V,3) and triangles of an object at a frame, or None while it is hidden."""
    bpy.context.scene.frame_set(frame)
    if obj.hide_render:
        return None
    solids = importlib.import_module(PACKAGE[0] + ".blender.solids")
    return solids.world_triangles(obj, bpy.context.evaluated_depsgraph_get())


def area(v, t):
    return 0.5 * np.linalg.norm(np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]), axis=1).sum()


def volume(v, t):
    return np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6


def grow_2d(scene):
    square = mesh_object("Square", [(0, 0, 0), (4, 0, 0), (4, 4, 0), (0, 4, 0)], [(0, 1, 2, 3)])
    bar = mesh_object("Bar", [(0, 0, 0), (4, 0, 0), (4, 1, 0), (9, 1, 0), (9, 3, 0), (4, 3, 0), (4, 4, 0), (0, 4, 0)],
                      [tuple(range(8))])
    select([square, bar], bar)
    check(bpy.ops.coremorph.grow() == {"FINISHED"}, "2D growth finished")
    result = bpy.context.active_object
    a0, a1 = area(*evaluated(result, scene.frame_start)), area(*evaluated(result, scene.frame_end))
    mid = area(*evaluated(result, (scene.frame_start + scene.frame_end) // 2))
    check(abs(a0 - 16) < 1e-6 and abs(a1 - 26) < 1e-6 and 16 < mid < 26,
          f"2D growth: area {a0:.6g} at the start (16), {mid:.4g} midway, {a1:.6g} at the end (26)")


def grow_3d(pkg, scene):
    primitives = importlib.import_module(pkg.__name__ + ".testing.primitives")
    a, b = primitives.uv_sphere(rings=12, segments=24), primitives.sphere_with_horn(rings=12, segments=24)
    head, horned = mesh_object("Head", *a), mesh_object("Horned", *b)
    select([head, horned], horned)
    check(bpy.ops.coremorph.grow() == {"FINISHED"}, "3D growth finished")
    pieces = [o for o in bpy.data.objects if o.type == "MESH" and o not in (head, horned)]
    want = (volume(*a), volume(*b))
    for frame, expected in zip((scene.frame_start, scene.frame_end), want):
        shown = [e for e in (evaluated(p, frame) for p in pieces) if e is not None]
        got = sum(volume(*e) for e in shown)
        check(shown and abs(got - expected) < 1e-3 * expected,
              f"3D growth: volume {got:.5g} at frame {frame} ({expected:.5g}, {len(shown)} of {len(pieces)} pieces shown)")


def composite(pkg):
    synthetic = importlib.import_module(pkg.__name__ + ".faces.synthetic")
    face_objects = importlib.import_module(pkg.__name__ + ".blender.face_objects")
    coll = bpy.context.scene.collection
    objs = [face_objects.create_face_object(f"Face{k}", synthetic.face(k), coll) for k in range(3)]
    select(objs, objs[0])
    check(bpy.ops.coremorph.composite() == {"FINISHED"}, "composite finished (face space on)")
    comp = bpy.data.objects["Composite"]
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = pkg.composite([face_objects.face_data(o, depsgraph) for o in objs])
    keys = comp.data.shape_keys.key_blocks
    v, _ = evaluated(comp, bpy.context.scene.frame_current)
    gap = float(np.abs(v - expected.vertices).max())
    names = [k.name for k in keys]
    image = face_objects.face_image(comp)
    check(gap < 1e-5 and "face: Face2" in names and len(names) > 4 and tuple(image.size) == (256, 256),
          f"composite: the average within {gap:.1e}, {len(names)} shape keys, a {tuple(image.size)} texture")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="smoke_blender.py")
    parser.add_argument("--addon-dir", default=None)
    parser.add_argument("--extension", default=None)
    args = parser.parse_args(argv)
    for name in list(sys.modules):
        if name.split(".")[0] in BLOCKED:
            del sys.modules[name]
    sys.meta_path.insert(0, Blocker())
    print(f"smoke: Blender {bpy.app.version_string}, Python {sys.version.split()[0]}, numpy {np.__version__}")
    pkg = load_package(args)
    PACKAGE.append(pkg.__name__)
    import_every_module(pkg)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 21
    grow_2d(scene)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 21
    grow_3d(pkg, scene)
    bpy.ops.wm.read_homefile(use_empty=True)
    composite(pkg)
    print("smoke: all checks passed")


try:
    main()
except SystemExit as stop:
    sys.exit(stop.code)
except Exception:
    import traceback

    traceback.print_exc()
    sys.exit(1)
