"""Baked growth results exported with Blender's glTF exporter play the same when read back."""

import os
import tempfile

import addon_utils
import bpy
import numpy as np
import pytest
from scipy.spatial import cKDTree

from coremorph.testing import primitives
from coremorph.blender import compat

from helpers import mesh_polygon, select
from test_grow2d import SQUARE, SQUARE_AND_BAR
from test_grow3d import mesh_object

START, END = 1, 25
CHECK_FRAMES = (1, 7, 13, 19, 25)
INPUTS = ("Square", "Bar", "Head", "Horned", "C", "G")
SERIF = "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf"


@pytest.fixture(autouse=True)
def gltf_addon():
    addon_utils.enable("io_scene_gltf2", default_set=True)
    # Blender 3.4's glTF importer calls np.bool, which numpy 1.24 (Debian 12) removed: lend it
    # the builtin it aliased, for the reading side of the round trip only.
    had = "bool" in np.__dict__
    if not had:
        np.bool = bool
    yield
    if not had:
        del np.bool


def visible_world_points(frame):
    """World vertices of every shown mesh at `frame` (evaluated: shape keys, drivers, scale)."""
    scene = bpy.context.scene
    scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    out = []
    for obj in scene.objects:
        if obj.type != "MESH" or obj.hide_get() or obj.hide_render:
            continue
        ev = obj.evaluated_get(depsgraph)
        m = np.array(ev.matrix_world)
        if abs(np.linalg.det(m[:3, :3])) < 1e-12:  # scaled to zero: not shown
            continue
        mesh = ev.to_mesh()
        co = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", co)
        ev.to_mesh_clear()
        out.append(co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3])
    return np.vstack(out) if out else np.zeros((0, 3))


def imported_frame_range():
    """First and last keyed frame over all imported actions."""
    ranges = [a.frame_range for a in bpy.data.actions]
    return min(r[0] for r in ranges), max(r[1] for r in ranges)


def round_trip(path):
    """The shown geometry at CHECK_FRAMES before export and after import into an empty file."""
    before = {f: visible_world_points(f) for f in CHECK_FRAMES}
    assert bpy.ops.coremorph.bake_growth() == {"FINISHED"}
    baked = {f: visible_world_points(f) for f in CHECK_FRAMES}
    for name in [n for n in INPUTS if n in bpy.data.objects]:  # export the result alone (a hidden piece cannot be selected: export all)
        bpy.data.objects.remove(bpy.data.objects[name])
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_animations=True, export_morph=True,
                              export_apply=False, **compat.gltf_one_animation())
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    first, last = imported_frame_range()
    after = {}
    for f in CHECK_FRAMES:
        g = first + (f - START) * (last - first) / (END - START)
        bpy.context.scene.frame_set(int(round(g)))
        after[f] = visible_world_points(int(round(g)))
    return before, baked, after


def assert_same_shapes(expected, got, size):
    for f in CHECK_FRAMES:
        a, b = expected[f], got[f]
        assert len(a) and len(b), f"frame {f}: nothing shown"
        d = max(cKDTree(b).query(a)[0].max(), cKDTree(a).query(b)[0].max())
        assert d <= 0.005 * size, f"frame {f}: {d / size:.2%} of the diagonal apart"


def diagonal(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def grow_2d_and_compare_round_trip(filename):
    """Grows the two selected outlines, and checks that the result plays the same baked and
    after a glTF round trip."""
    assert bpy.ops.coremorph.grow(shape_keys=12) == {"FINISHED"}
    with tempfile.TemporaryDirectory() as tmp:
        before, baked, after = round_trip(os.path.join(tmp, filename))
    size = diagonal(np.vstack(list(before.values())))
    assert_same_shapes(before, baked, size)
    assert_same_shapes(before, after, size)


def test_a_2d_result_plays_the_same_after_a_gltf_round_trip():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(mesh_polygon("Square", SQUARE), mesh_polygon("Bar", SQUARE_AND_BAR))
    grow_2d_and_compare_round_trip("grow2d.glb")


def text_object(body, font):
    curve = bpy.data.curves.new(body, "FONT")
    curve.body, curve.font = body, font
    obj = bpy.data.objects.new(body, curve)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def test_the_demo_glyphs_play_the_same_after_a_gltf_round_trip():
    """The demo's 2D result: a DejaVu Serif C growing into a G (harmonic, the default)."""
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    font = bpy.data.fonts.load(SERIF)
    select(text_object("C", font), text_object("G", font))
    grow_2d_and_compare_round_trip("glyphs.glb")


def test_a_3d_result_shows_one_piece_at_a_time_after_a_gltf_round_trip():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(mesh_object("Head", primitives.uv_sphere(rings=10, segments=20)),
           mesh_object("Horned", primitives.sphere_with_horn(rings=10, segments=20)))
    assert bpy.ops.coremorph.grow(method="perimeter", shape_keys=12) == {"FINISHED"}
    with tempfile.TemporaryDirectory() as tmp:
        before, baked, after = round_trip(os.path.join(tmp, "grow3d.glb"))
    size = diagonal(np.vstack(list(before.values())))
    assert_same_shapes(before, baked, size)
    assert_same_shapes(before, after, size)
