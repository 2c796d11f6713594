"""The Growth Morph operator on flat shapes, in real Blender."""

import math

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import coremorph
import coremorph.io.glyphs
from coremorph.blender import shapes2d

from helpers import evaluated_world_vertices, file_digest, mesh_polygon, poly_curve, select

SQUARE = [(0, 0), (4, 0), (4, 4), (0, 4)]
SQUARE_AND_BAR = [(0, 0), (4, 0), (4, 1), (9, 1), (9, 3), (4, 3), (4, 4), (0, 4)]


def distance_to_outline(points, outline):
    """Distance of each point (P,3) to a closed polyline (N,3)."""
    a = np.asarray(outline, float)
    d = np.roll(a, -1, axis=0) - a
    len2 = np.maximum((d * d).sum(1), 1e-300)
    u = np.clip(((points[:, None] - a) * d).sum(2) / len2, 0, 1)
    return np.linalg.norm(points[:, None] - (a + u[..., None] * d), axis=2).min(1)


def run_grow(**kw):
    return bpy.ops.coremorph.grow(**kw)


def test_operator_is_registered_in_the_object_menu():
    assert hasattr(bpy.types, "COREMORPH_OT_grow")
    assert hasattr(bpy.types, "COREMORPH_PT_grow")
    assert "coremorph.grow" in {op.bl_idname for op in [bpy.types.COREMORPH_OT_grow]}


def shown_area(obj, frame, points=()):
    """The evaluated object's area at a frame (world space), and whether each world point (P,3)
    lies in one of its non-degenerate triangles, edges included (a point on the edge between two
    shown triangles is shown)."""
    co = evaluated_world_vertices(obj, frame)
    tri = np.array([p.vertices[:] for p in obj.data.polygons])
    a, b, c = co[tri[:, 0]], co[tri[:, 1]], co[tri[:, 2]]
    normal = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(normal, axis=1)
    shown = area > 1e-12
    a, b, c, normal = a[shown], b[shown], c[shown], normal[shown]
    inside = []
    for p in np.asarray(points, float).reshape(-1, 3):
        sides = [np.einsum("ij,ij->i", np.cross(q1 - p, q2 - p), normal) for q1, q2 in ((a, b), (b, c), (c, a))]
        inside.append(bool(np.any((sides[0] >= 0) & (sides[1] >= 0) & (sides[2] >= 0))))
    return float(area.sum()), inside


def filled_area(obj):
    """Area of a flat object's own filled faces (text, filled curve, mesh), world space."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    area = sum(p.area for p in mesh.polygons) * abs(np.linalg.det(np.array(obj.matrix_world)[:3, :3])) ** (2 / 3)
    ev.to_mesh_clear()
    return area


def test_auto_grows_regions_harmonically():
    src = mesh_polygon("Square", SQUARE)
    tgt = mesh_polygon("Bar", SQUARE_AND_BAR)
    select(src, tgt)
    assert bpy.context.scene.coremorph_grow.method == "auto"
    assert run_grow() == {"FINISHED"}
    result = bpy.context.active_object
    assert result["coremorph_method"] == "harmonic"
    scene = bpy.context.scene
    assert shown_area(result, scene.frame_start)[0] == pytest.approx(16.0, rel=1e-9)
    assert shown_area(result, scene.frame_end)[0] == pytest.approx(26.0, rel=1e-9)
    mid = shown_area(result, (scene.frame_start + scene.frame_end) // 2)[0]
    assert 16.0 < mid < 26.0


def text_object(name, body, matrix=None):
    font = bpy.data.fonts.load("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", check_existing=True)
    curve = bpy.data.curves.new(name, "FONT")
    curve.body, curve.font = body, font
    obj = bpy.data.objects.new(name, curve)
    bpy.context.scene.collection.objects.link(obj)
    if matrix is not None:
        obj.matrix_world = matrix
    return obj


TILT = Matrix.Translation((1, 2, 3)) @ Matrix.Rotation(math.radians(35), 4, "X") @ Matrix.Rotation(0.4, 4, "Z")


@pytest.mark.parametrize("a,b", [("OB", "OD"), ("OCEAN", "OPERA")])
def test_text_grows_into_text_in_a_tilted_plane(a, b):
    """Every letter, hole and island: the ends' areas are the texts' own, and the O's counter,
    a hole of both, is still a hole mid-way while the O's ring is shown."""
    from coremorph.growth import outline

    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 21
    src, tgt = text_object(a, a, TILT), text_object(b, b, TILT)
    loops = shapes2d.world_outlines(src, bpy.context.evaluated_depsgraph_get())
    select(src, tgt)
    assert run_grow() == {"FINISHED"}, a
    result = bpy.context.active_object
    assert shown_area(result, 1)[0] == pytest.approx(filled_area(src), rel=1e-3)
    assert shown_area(result, 21)[0] == pytest.approx(filled_area(tgt), rel=1e-3)
    # The O (first in both words): its outer contour starts leftmost, its counter lies inside it.
    plane = outline.fit_plane(np.vstack(loops))
    flat = [plane.to_2d(l) for l in loops]
    outer = min(range(len(flat)), key=lambda k: flat[k][:, 0].min())
    counter = next(k for k in range(len(flat)) if k != outer and outline.point_in_polygon(flat[k][0], flat[outer]))
    centre = flat[counter].mean(0)
    left = 0.5 * (flat[outer][flat[outer][:, 0].argmin()] + flat[counter][flat[counter][:, 0].argmin()])
    _, (in_hole, on_ring) = shown_area(result, 11, plane.to_3d(np.array([centre, left])))
    assert not in_hole and on_ring


def curve_with_hole(name, outer, inner):
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions, curve.fill_mode = "2D", "BOTH"
    for pts in (outer, inner):
        sp = curve.splines.new("POLY")
        sp.points.add(len(pts) - 1)
        sp.points.foreach_set("co", np.c_[np.array(pts, float), np.zeros(len(pts)), np.ones(len(pts))].reshape(-1))
        sp.use_cyclic_u = True
    obj = bpy.data.objects.new(name, curve)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def test_a_curve_with_a_hole_closes_into_a_square():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 11
    ring = curve_with_hole("Ring", [(0, 0), (6, 0), (6, 6), (0, 6)], [(2, 2), (4, 2), (4, 4), (2, 4)])
    square = mesh_polygon("Full", [(0, 0), (6, 0), (6, 6), (0, 6)])
    assert filled_area(ring) == pytest.approx(32.0)
    select(ring, square)
    assert run_grow() == {"FINISHED"}
    result = bpy.context.active_object
    assert shown_area(result, 1)[0] == pytest.approx(32.0, rel=1e-9)
    assert shown_area(result, 11)[0] == pytest.approx(36.0, rel=1e-9)
    area, (centre, rim) = shown_area(result, 6, [(3, 3, 0), (1, 1, 0)])
    assert area == pytest.approx(34.0, rel=1e-6)  # even area: half the hole is filled
    assert not centre and rim  # the hole closes from its rim: its centre is the last to fill


def test_a_flat_mesh_ring_and_a_second_piece_grow_whole():
    """A mesh whose faces leave a hole, plus a separate square: both pieces and the hole count."""
    mesh = bpy.data.meshes.new("Ring")
    outer = [(-1, -1, 0), (5, -1, 0), (5, 5, 0), (-1, 5, 0)]
    inner = [(1, 1, 0), (3, 1, 0), (3, 3, 0), (1, 3, 0)]
    island = [(7, 0, 0), (8, 0, 0), (8, 1, 0), (7, 1, 0)]
    faces = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7), (8, 9, 10, 11)]
    mesh.from_pydata(outer + inner + island, [], faces)
    ring = bpy.data.objects.new("Ring", mesh)
    bpy.context.scene.collection.objects.link(ring)
    square = mesh_polygon("Square", SQUARE)
    select(square, ring)
    assert run_grow() == {"FINISHED"}
    result = bpy.context.active_object
    scene = bpy.context.scene
    assert shown_area(result, scene.frame_start)[0] == pytest.approx(16.0, rel=1e-9)
    area, (hole, island_centre) = shown_area(result, scene.frame_end, [(2, 2, 0), (7.5, 0.5, 0)])
    assert area == pytest.approx(36 - 4 + 1, rel=1e-9) and not hole and island_centre


@pytest.mark.parametrize("method", ["perimeter", "midpoint", "projection"])
def test_evaluated_ends_match_the_morph(method):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 25
    src = mesh_polygon("Square", SQUARE)
    tgt = mesh_polygon("Bar", SQUARE_AND_BAR)
    select(src, tgt)
    assert run_grow(method=method) == {"FINISHED"}
    result = bpy.context.active_object
    assert result.name == "Square→Bar"
    morph = coremorph.morph_polygons(np.array(SQUARE, float), np.array(SQUARE_AND_BAR, float), method=method)
    start = evaluated_world_vertices(result, 1)
    end = evaluated_world_vertices(result, 25)
    assert start.shape == (morph.vertex_count, 3)
    np.testing.assert_allclose(start[:, :2], morph.at(0.0), atol=1e-5)
    np.testing.assert_allclose(end[:, :2], morph.at(1.0), atol=1e-5)
    np.testing.assert_allclose(start[:, 2], 0.0, atol=1e-9)
    # In between, playback follows the sampled paths (one key per frame by default).
    mid = evaluated_world_vertices(result, 13)
    np.testing.assert_allclose(mid[:, :2], morph.at(0.5), atol=1e-5)
    assert len(result.data.shape_keys.key_blocks) == 25  # Basis + 24 keys


def test_inputs_are_not_modified_and_undo_restores_them():
    src = mesh_polygon("Square", SQUARE)
    tgt = mesh_polygon("Bar", SQUARE_AND_BAR)
    before = [np.array([v.co[:] for v in o.data.vertices]) for o in (src, tgt)]
    select(src, tgt)
    assert run_grow() == {"FINISHED"}
    after = [np.array([v.co[:] for v in o.data.vertices]) for o in (src, tgt)]
    for b, a in zip(before, after):
        np.testing.assert_array_equal(a, b)
    assert src.hide_get() and tgt.hide_get()


def test_shapes_in_a_tilted_plane_keep_world_positions():
    tilt = Matrix.Translation((1, 2, 3)) @ Matrix.Rotation(math.radians(35), 4, "X") @ Matrix.Rotation(0.4, 4, "Z")
    src = mesh_polygon("Square", SQUARE, matrix=tilt)
    tgt = mesh_polygon("Bar", SQUARE_AND_BAR, matrix=tilt)
    select(src, tgt)
    scene = bpy.context.scene
    assert run_grow(shape_keys=6, method="projection") == {"FINISHED"}  # outline vertices: on the outlines
    result = bpy.context.active_object
    start = evaluated_world_vertices(result, scene.frame_start)
    end = evaluated_world_vertices(result, scene.frame_end)
    m = np.array(tilt)

    def world(poly):
        p = np.c_[np.array(poly, float), np.zeros(len(poly))]
        return p @ m[:3, :3].T + m[:3, 3]

    assert distance_to_outline(start, world(SQUARE)).max() < 1e-5
    assert distance_to_outline(end, world(SQUARE_AND_BAR)).max() < 1e-5


def test_text_objects_grow_into_each_other():
    font = bpy.data.fonts.load("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
    objs = []
    for ch in "LE":
        curve = bpy.data.curves.new(ch, "FONT")
        curve.body = ch
        curve.font = font
        obj = bpy.data.objects.new(ch, curve)
        bpy.context.scene.collection.objects.link(obj)
        objs.append(obj)
    objs[1].location.x = 0.05
    depsgraph = bpy.context.evaluated_depsgraph_get()
    outlines = [shapes2d.world_outlines(o, depsgraph) for o in objs]
    assert [len(o) for o in outlines] == [1, 1]
    select(*objs)
    assert run_grow(method="projection") == {"FINISHED"}
    result = bpy.context.active_object
    scene = bpy.context.scene
    for frame, (outline,) in ((scene.frame_start, outlines[0]), (scene.frame_end, outlines[1])):  # outline methods
        got = evaluated_world_vertices(result, frame)
        assert distance_to_outline(got, outline).max() < 1e-5
        assert distance_to_outline(outline, got).max() < 1e-5


def test_curve_with_several_splines_uses_the_largest_and_warns():
    curve = bpy.data.curves.new("Two", "CURVE")
    curve.dimensions = "2D"
    for pts in (SQUARE_AND_BAR, [(20, 20), (21, 20), (21, 21)]):
        sp = curve.splines.new("POLY")
        sp.points.add(len(pts) - 1)
        sp.points.foreach_set("co", np.c_[np.array(pts, float), np.zeros(len(pts)), np.ones(len(pts))].reshape(-1))
        sp.use_cyclic_u = True
    tgt = bpy.data.objects.new("Two", curve)
    bpy.context.scene.collection.objects.link(tgt)
    src = poly_curve("Square", SQUARE)
    select(src, tgt)
    assert run_grow(method="projection", hide_inputs=False) == {"FINISHED"}
    end = evaluated_world_vertices(bpy.context.active_object, bpy.context.scene.frame_end)
    assert end[:, 0].max() == pytest.approx(9.0, abs=1e-5)
    # Harmonic growth takes every spline: the small triangle grows from a seed.
    select(src, tgt)
    assert run_grow() == {"FINISHED"}
    assert shown_area(bpy.context.active_object, bpy.context.scene.frame_end)[0] == pytest.approx(26.5, rel=1e-9)


@pytest.mark.parametrize("case, message, method", [
    ("apart", "do not overlap", "projection"),
    ("not_coplanar", "not coplanar", "auto"),
    ("camera", "not a flat shape", "auto"),
    ("hole", "holes", "projection"),
    ("self_intersecting", "not simple", "projection"),
    ("zero_area", "zero area", "auto"),
])
def test_bad_input_is_reported_and_leaves_the_file_unchanged(case, message, method):
    src = mesh_polygon("Square", SQUARE)
    if case == "apart":
        tgt = mesh_polygon("Far", [(10, 10), (12, 10), (12, 12), (10, 12)])
    elif case == "not_coplanar":
        tgt = mesh_polygon("High", SQUARE_AND_BAR, z=0.5)
    elif case == "camera":
        tgt = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
        bpy.context.scene.collection.objects.link(tgt)
    elif case == "hole":
        mesh = bpy.data.meshes.new("Ring")
        outer = [(-1, -1, 0), (5, -1, 0), (5, 5, 0), (-1, 5, 0)]
        inner = [(1, 1, 0), (3, 1, 0), (3, 3, 0), (1, 3, 0)]
        faces = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
        mesh.from_pydata(outer + inner, [], faces)
        tgt = bpy.data.objects.new("Ring", mesh)
        bpy.context.scene.collection.objects.link(tgt)
    elif case == "zero_area":
        tgt = poly_curve("Line", [(0, 0), (1, 1), (2, 2)])
    else:
        tgt = mesh_polygon("Bow", [(0, 0), (4, 4), (4, 0), (0, 4)])
    select(src, tgt)
    before = file_digest()
    with pytest.raises(RuntimeError, match=message):
        run_grow(method=method)
    assert file_digest() == before


def test_operator_supports_redo():
    # Blender's redo panel undoes and re-executes the operator, which replaces the result;
    # that needs both flags (the undo stack itself is unavailable in background mode).
    assert {"REGISTER", "UNDO"} <= set(bpy.types.COREMORPH_OT_grow.bl_options)


def test_the_panel_settings_reach_the_operator():
    # invoke() (menu, F3) and the panel button copy these options; in background mode Blender
    # never invokes, so the copy is checked directly, against both property sets.
    from coremorph.blender import properties

    group = {p.identifier for p in properties.COREMORPH_PG_grow.bl_rna.properties}
    operator = {p.identifier for p in bpy.ops.coremorph.grow.get_rna_type().properties}
    assert set(properties.GROW_OPTIONS) <= group and set(properties.GROW_OPTIONS) <= operator
    assert "name" not in properties.GROW_OPTIONS  # PropertyGroup's own property, not an option
    settings = bpy.context.scene.coremorph_grow
    settings.method, settings.shape_keys, settings.hide_inputs = "projection", 3, False
    target = type("Options", (), {})()
    properties.copy_grow_options(settings, target)
    assert (target.method, target.shape_keys, target.hide_inputs) == ("projection", 3, False)

    class Unset:
        def __init__(self, explicit):
            self.explicit = explicit

        def is_property_set(self, name):
            return name in self.explicit

    target.method = "midpoint"
    properties.copy_grow_options(settings, target, only_unset=Unset({"method"}))
    assert target.method == "midpoint" and target.shape_keys == 3


def test_panels_draw_without_errors():
    from coremorph.blender import panels

    class Layout:  # records what draw() asks for, as the UI would
        def __init__(self):
            self.calls = []

        def __getattr__(self, name):
            def call(*a, **k):
                self.calls.append(name)
                return self if name in ("column", "row", "box") else type("Op", (), {})()
            return call

    src = mesh_polygon("Square", SQUARE)
    bpy.context.view_layer.objects.active = src
    for cls in (panels.COREMORPH_PT_grow, panels.COREMORPH_PT_faces):
        holder = type("P", (), {"layout": Layout()})()
        cls.draw(holder, bpy.context)
        assert "operator" in holder.layout.calls
    assert not panels.COREMORPH_PT_growth.poll(bpy.context)  # not a morph result
    select(src, mesh_polygon("Bar", SQUARE_AND_BAR))
    assert run_grow(shape_keys=4) == {"FINISHED"}
    assert panels.COREMORPH_PT_growth.poll(bpy.context)
    holder = type("P", (), {"layout": Layout()})()
    panels.COREMORPH_PT_growth.draw(holder, bpy.context)
    assert holder.layout.calls.count("prop") == 1 and "operator" in holder.layout.calls
