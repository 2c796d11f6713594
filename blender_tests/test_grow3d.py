"""The Growth Morph operator on closed meshes, in real Blender."""

import os

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import coremorph
from coremorph.testing import primitives

from helpers import evaluated_world_vertices, file_digest, select

SHARED = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "shared", "data", "meshes")


def mesh_object(name, mesh, matrix=None):
    v, f = mesh
    data = bpy.data.meshes.new(name)
    data.from_pydata([tuple(p) for p in v], [], [tuple(int(i) for i in t) for t in f])
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    if matrix is not None:
        obj.matrix_world = matrix
    return obj


def world(mesh, matrix):
    m = np.array(matrix)
    return mesh[0] @ m[:3, :3].T + m[:3, 3], mesh[1]


def visible(obj, frame):
    bpy.context.scene.frame_set(frame)
    return not obj.hide_render


@pytest.mark.parametrize("method", ["perimeter", "projection"])
def test_pieces_show_a_at_the_start_and_b_at_the_end_in_world_space(method):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 21
    tf = Matrix.Translation((0.5, -1, 2)) @ Matrix.Rotation(0.7, 4, "Y")
    a_mesh = primitives.uv_sphere(rings=12, segments=24)
    b_mesh = primitives.sphere_with_horn(rings=12, segments=24)
    src = mesh_object("Head", a_mesh, tf)
    tgt = mesh_object("Horned", b_mesh, tf)
    select(src, tgt)
    assert bpy.ops.coremorph.grow(method=method) == {"FINISHED"}
    pieces = sorted((o for o in bpy.data.objects if o.name.startswith("Head→Horned") and o.type == "MESH"), key=lambda o: o.name)
    assert len(pieces) == 2
    morph = coremorph.morph_meshes(world(a_mesh, tf), world(b_mesh, tf), method=method)
    # frame_start: piece 0 shows A exactly; frame_end: piece 1 shows B; the other is hidden
    assert visible(pieces[0], 1) and not visible(pieces[1], 1)
    assert visible(pieces[1], 21) and not visible(pieces[0], 21)
    np.testing.assert_allclose(evaluated_world_vertices(pieces[0], 1), morph.pieces[0].at(0.0), atol=1e-5)
    np.testing.assert_allclose(evaluated_world_vertices(pieces[1], 21), morph.pieces[1].at(1.0), atol=1e-5)
    # the world-space end frames are the inputs' own surfaces
    from coremorph.testing.measure import closest_points

    for pts, mesh in ((evaluated_world_vertices(pieces[0], 1), world(a_mesh, tf)),
                      (evaluated_world_vertices(pieces[1], 21), world(b_mesh, tf))):
        assert np.linalg.norm(closest_points(mesh, pts) - pts, axis=1).max() < 1e-5


def test_every_shape_key_holds_its_frame_as_float32():
    """Each piece's keys are its frames at their times, rounded to float32 as Blender stores
    them, also past the chunks in which frames are sampled while keys are written."""
    from coremorph.blender import bake

    morph = coremorph.morph_meshes(primitives.uv_sphere(rings=12, segments=24),
                                   primitives.sphere_with_horn(rings=12, segments=24), method="harmonic")
    objects = bake.bake_mesh_morph("keys", morph, 10, 1, 11, bpy.context.scene.collection)
    for index, (obj, piece) in enumerate(zip(objects, morph.pieces)):
        t0, t1 = piece.visible
        frames = piece.sample(np.linspace(t0, t1, max(1, int(round(10 * (t1 - t0)))) + 1))
        keyed = frames[1:] if index == 0 else frames  # piece 0's Basis is its first frame
        grow = [kb for kb in obj.data.shape_keys.key_blocks if kb.name.startswith("grow ")]
        assert len(grow) == len(keyed)
        for kb, frame in zip(grow, keyed):
            co = np.empty(3 * len(kb.data), np.float32)
            kb.data.foreach_get("co", co)
            np.testing.assert_array_equal(co, frame.astype(np.float32).reshape(-1))
    assert len(objects[2].data.shape_keys.key_blocks) - 1 > 4  # more keys than one chunk


def test_modifiers_are_applied_before_the_morph():
    a = mesh_object("Cube", primitives.box(divisions=2))
    b = mesh_object("Ball", primitives.uv_sphere(1.2, rings=10, segments=20))
    mod = a.modifiers.new("sub", "SUBSURF")
    mod.levels = 1
    select(a, b)
    assert bpy.ops.coremorph.grow() == {"FINISHED"}
    piece0 = bpy.data.objects["Cube→Ball 0"]
    assert len(piece0.data.vertices) > len(a.data.vertices)  # the subdivided cube, corefined


@pytest.mark.parametrize("case, message", [
    ("open", "not closed"),
    ("apart", "do not overlap"),
    ("self_intersecting", "self-intersects"),
])
def test_bad_meshes_are_reported_and_leave_the_file_unchanged(case, message):
    if case == "open":
        if not os.path.isdir(SHARED):
            pytest.skip("shared test data not found")
        src = mesh_object("Head", coremorph.read_mesh(os.path.join(SHARED, "head.off")))
        tgt = mesh_object("Ball", primitives.uv_sphere(0.3))
    elif case == "apart":
        src = mesh_object("A", primitives.uv_sphere(1.0))
        tgt = mesh_object("B", primitives.uv_sphere(1.0, center=(5, 0, 0)))
    else:
        v1, f1 = primitives.box()
        v2, f2 = primitives.box((0, 0, 0), (2, 2, 2))
        src = mesh_object("Twin", (np.vstack([v1, v2]), np.vstack([f1, f2 + len(v1)])))
        tgt = mesh_object("Ball", primitives.uv_sphere(1.0))
    select(src, tgt)
    before = file_digest()
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.coremorph.grow()
    assert file_digest() == before


def test_auto_grows_meshes_by_harmonic():
    a = mesh_object("A", primitives.uv_sphere(1.0, rings=12, segments=24))
    b = mesh_object("B", primitives.uv_sphere(1.0, center=(0.8, 0, 0), rings=12, segments=24))
    select(a, b)
    assert bpy.ops.coremorph.grow() == {"FINISHED"}  # method "auto", the panel's default
    pieces = [o for o in bpy.context.selected_objects if "coremorph_method" in o]
    assert pieces and all(o["coremorph_method"] == "harmonic" for o in pieces)


def test_midpoint_is_refused_for_meshes():
    a = mesh_object("A", primitives.uv_sphere(1.0))
    b = mesh_object("B", primitives.uv_sphere(1.0, center=(0.8, 0, 0)))
    select(a, b)
    with pytest.raises(RuntimeError, match="2D only"):
        bpy.ops.coremorph.grow(method="midpoint")


def test_a_cancelled_morph_leaves_the_file_unchanged():
    """Esc in a window cancels the modal operator's job; the job is driven here directly, as the
    background has no event loop. Nothing is baked, and the file is as it was."""
    from types import SimpleNamespace

    from coremorph.blender import solids
    from coremorph.blender.operators_grow import Grow3DJob

    a = mesh_object("A", primitives.uv_sphere(1.0, rings=120, segments=240))
    b = mesh_object("B", primitives.uv_sphere(1.0, center=(0.8, 0.1, 0.0), rings=120, segments=240))
    meshes = solids.solid_inputs(a, b, bpy.context.evaluated_depsgraph_get())
    options = SimpleNamespace(method="perimeter", interpolation="linear", timing="area", spacing=0.0, shape_keys=4,
                              cap_material="")
    before = file_digest()
    job = Grow3DJob(options, a, b, meshes, 1, 24)
    job.job.start()
    job.job.cancel()
    with pytest.raises(coremorph.Cancelled):
        job.finish(bpy.context)
    assert file_digest() == before

    finished = Grow3DJob(options, a, b, meshes, 1, 24)
    finished.job.start()
    objects, morph = finished.finish(bpy.context)
    assert len(objects) == 2 and file_digest() != before


def test_voxel_repair_makes_a_self_intersecting_scan_usable_and_leaves_the_inputs_alone():
    v1, f1 = primitives.box()
    v2, f2 = primitives.box((0, 0, 0), (2, 2, 2))
    src = mesh_object("Twin", (np.vstack([v1, v2]), np.vstack([f1, f2 + len(v1)])))  # two boxes that cut through each other
    tgt = mesh_object("Ball", primitives.uv_sphere(1.0, center=(0.5, 0.5, 0.5)))
    select(src, tgt)
    before = {o.name: np.array([v.co[:] for v in o.data.vertices]) for o in (src, tgt)}
    meshes_before = len(bpy.data.meshes)
    with pytest.raises(RuntimeError, match="self-intersects"):
        bpy.ops.coremorph.grow()
    assert bpy.ops.coremorph.grow(repair_voxel_size=0.1) == {"FINISHED"}
    pieces = [o for o in bpy.data.objects if o.name.startswith("Twin→Ball") and o.type == "MESH"]
    assert len(pieces) == 3  # harmonic growth, the default: A, B and the growth between
    assert len(bpy.data.meshes) == meshes_before + 3  # the pieces; the repair copies are gone
    for o in (src, tgt):
        assert np.array_equal(np.array([v.co[:] for v in o.data.vertices]), before[o.name])
    # The repaired source is the union of the two boxes: at frame 1 the morph spans it.
    first = evaluated_world_vertices(pieces[0], 1)
    assert np.allclose(first.min(0), [-1, -1, -1], atol=0.15) and np.allclose(first.max(0), [2, 2, 2], atol=0.15)


def _evaluated_world_mesh(obj, frame):
    """(vertices, triangles) of the object as shown at `frame`, in world space."""
    bpy.context.scene.frame_set(frame)
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = ev.to_mesh()
    mesh.calc_loop_triangles()
    v = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", v)
    t = np.empty(3 * len(mesh.loop_triangles), dtype=np.int64)
    mesh.loop_triangles.foreach_get("vertices", t)
    m = np.array(obj.matrix_world)
    v = v.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    ev.to_mesh_clear()
    return v, t.reshape(-1, 3)


def _voxel_suzanne():
    """Suzanne with a voxel Remesh modifier, as Blender's Remesh makes a closed mesh of it."""
    bpy.ops.mesh.primitive_monkey_add(size=2.0)
    monkey = bpy.context.active_object
    remesh = monkey.modifiers.new("Remesh", "REMESH")
    remesh.mode, remesh.voxel_size = "VOXEL", 0.06
    return monkey


def _metaball_blob():
    """Three metaball elements converted to a mesh, as an artist makes a blob."""
    data = bpy.data.metaballs.new("Blob")
    data.resolution = 0.08
    for co, radius in (((0, 0, 0), 0.8), ((0.7, 0.2, 0.1), 0.6), ((-0.4, 0.5, -0.2), 0.5)):
        element = data.elements.new()
        element.co, element.radius = co, radius
    blob = bpy.data.objects.new("Blob", data)
    bpy.context.scene.collection.objects.link(blob)
    bpy.context.view_layer.objects.active = blob
    for o in bpy.context.selected_objects:
        o.select_set(False)
    blob.select_set(True)
    bpy.ops.object.convert(target="MESH")
    return bpy.context.active_object


@pytest.mark.parametrize("make_source", [_voxel_suzanne, _metaball_blob], ids=["voxel Suzanne", "metaballs"])
def test_harmonic_renders_a_closed_shape_at_the_middle_frame(make_source):
    """A closed mesh as Blender makes them grows into a ball: at the middle frame the one shown
    piece is the growth between, and it encloses the core."""
    from coremorph.testing import measure

    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 21
    source = make_source()
    ball = mesh_object("Ball", primitives.uv_sphere(0.75, center=(0.3, -0.2, 0.1), rings=16, segments=32))
    a = _evaluated_world_mesh(source, 1)
    b = _evaluated_world_mesh(ball, 1)
    select(source, ball)
    assert bpy.ops.coremorph.grow(method="harmonic") == {"FINISHED"}
    pieces = sorted((o for o in bpy.data.objects if o.name.startswith(f"{source.name}→Ball") and o.type == "MESH"),
                    key=lambda o: o.name)
    assert len(pieces) == 3 and all(o["coremorph_method"] == "harmonic" for o in pieces)
    assert visible(pieces[0], 1) and not visible(pieces[2], 1)
    assert visible(pieces[1], 21) and not visible(pieces[2], 21)
    shown = [o for o in pieces if visible(o, 11)]
    assert shown == [pieces[2]]
    v, f = _evaluated_world_mesh(pieces[2], 11)
    rng = np.random.default_rng(0)
    lo, hi = np.minimum(a[0].min(0), b[0].min(0)), np.maximum(a[0].max(0), b[0].max(0))
    q = lo + (hi - lo) * rng.random((20000, 3))
    core = q[measure.points_inside(a, q) & measure.points_inside(b, q)][:400]
    assert len(core) > 100
    assert np.mean(measure.winding_numbers(v, f, core) > 0.5) == 1.0
    far = np.array([[hi[0] + 10.0, 0.0, 0.0]])
    assert abs(measure.winding_numbers(v, f, far)[0]) < 1e-6
