"""The Growth property of morph results: one value that drives shape keys and visibility."""

import bpy
import numpy as np
import pytest

import coremorph
from coremorph.testing import primitives
from coremorph.blender import compat, growth, solids

from helpers import evaluated_world_vertices, mesh_polygon, select
from test_grow2d import SQUARE, SQUARE_AND_BAR
from test_grow3d import mesh_object

START, END = 1, 25


def evaluated_at_growth(obj, holder, value):
    """World vertices with the growth animation off and growth set to `value`."""
    action = holder.animation_data.action
    holder.animation_data.action = None
    try:
        holder[growth.PROPERTY] = value
        holder.update_tag()  # a custom property set from Python tags nothing by itself
        return evaluated_world_vertices(obj, START)
    finally:
        holder.animation_data.action = action


def grow_2d(**kw):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(mesh_polygon("Square", SQUARE), mesh_polygon("Bar", SQUARE_AND_BAR))
    assert bpy.ops.coremorph.grow(**kw) == {"FINISHED"}
    return bpy.context.active_object


def grow_3d():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = START, END
    select(mesh_object("Head", primitives.uv_sphere(rings=10, segments=20)),
           mesh_object("Horned", primitives.sphere_with_horn(rings=10, segments=20)))
    assert bpy.ops.coremorph.grow(method="perimeter") == {"FINISHED"}
    holder = bpy.context.active_object
    return holder, sorted(holder.children, key=lambda o: o.name)


def test_a_2d_result_has_a_growth_slider_keyed_over_the_frame_range():
    obj = grow_2d()
    assert growth.holder_of(obj) is obj
    ui = obj.id_properties_ui(growth.PROPERTY).as_dict()
    assert (ui["min"], ui["max"]) == (0.0, 1.0)
    fc = compat.find_fcurve(obj.animation_data.action, obj, growth.PATH)
    assert [tuple(k.co) for k in fc.keyframe_points] == [(START, 0.0), (END, 1.0)]
    key = obj.data.shape_keys
    assert key.animation_data.action is None  # values are driven, not keyed
    assert len(key.animation_data.drivers) == len(key.key_blocks) - 1


def test_growth_0_half_1_give_the_frames_start_middle_and_end():
    obj = grow_2d(method="perimeter")
    morph = coremorph.morph_polygons(np.array(SQUARE, float), np.array(SQUARE_AND_BAR, float), method="perimeter")
    for value, frame, t in ((0.0, START, 0.0), (0.5, (START + END) // 2, 0.5), (1.0, END, 1.0)):
        played = evaluated_world_vertices(obj, frame)
        np.testing.assert_allclose(played[:, :2], morph.at(t), atol=1e-5)
        np.testing.assert_allclose(evaluated_at_growth(obj, obj, value), played, atol=1e-5)


def test_an_eased_growth_curve_changes_the_timing_and_nothing_else():
    obj = grow_2d(shape_keys=8)
    fc = compat.find_fcurve(obj.animation_data.action, obj, growth.PATH)
    for kp in fc.keyframe_points:
        kp.interpolation = "BEZIER"
        kp.easing = "EASE_IN_OUT"
    fc.update()
    for frame in (START, 5, 9, 13, 17, 21, END):
        value = fc.evaluate(frame)
        np.testing.assert_allclose(evaluated_world_vertices(obj, frame), evaluated_at_growth(obj, obj, value),
                                   atol=1e-5)
    assert fc.evaluate(5) < (5 - START) / (END - START)  # eased in: slower at the start


def test_the_drivers_are_simple_expressions_or_plain_values():
    holder, pieces = grow_3d()
    for obj in [pieces[0], pieces[0].data.shape_keys]:
        for fc in obj.animation_data.drivers:
            assert fc.driver.is_valid
            if fc.driver.type == "SCRIPTED":
                assert fc.driver.is_simple_expression, fc.driver.expression  # runs with auto-run off


def test_3d_pieces_follow_growth_with_hide_flags_and_scale():
    holder, pieces = grow_3d()
    assert holder.type == "EMPTY" and len(pieces) == 2 and growth.holder_of(pieces[1]) is holder
    assert all(p.type == "MESH" for p in pieces)
    # The operator's inputs are Blender's float32 copies: morph those (Perimeter paths depend on
    # exact positions).
    depsgraph = bpy.context.evaluated_depsgraph_get()
    inputs = [solids.world_triangles(bpy.data.objects[n], depsgraph) for n in ("Head", "Horned")]
    morph = coremorph.morph_meshes(*inputs, method="perimeter")
    action = holder.animation_data.action
    holder.animation_data.action = None
    scene = bpy.context.scene
    for value, shown in ((0.0, 0), (0.25, 0), (0.5, None), (0.75, 1), (1.0, 1)):
        holder[growth.PROPERTY] = value
        holder.update_tag()
        scene.frame_set(START)
        for i, piece in enumerate(pieces):
            expect = shown is None or shown == i
            assert piece.hide_render == (not expect) and piece.hide_viewport == (not expect), (value, i)
            assert tuple(piece.scale) == ((1.0,) * 3 if expect else (0.0,) * 3), (value, i)
        visible = pieces[0] if shown in (0, None) else pieces[1]
        t = value
        np.testing.assert_allclose(evaluated_world_vertices(visible, START), morph.pieces[pieces.index(visible)].at(t),
                                   atol=1e-5)
    holder.animation_data.action = action


def test_baking_replaces_the_drivers_by_keyframes_that_play_the_same():
    holder, pieces = grow_3d()
    fc = compat.find_fcurve(holder.animation_data.action, holder, growth.PATH)
    fc.keyframe_points[1].co.x = 20  # retimed: done by frame 20, held to the end
    fc.update()
    scene = bpy.context.scene
    before = {f: [evaluated_world_vertices(p, f) for p in pieces] + [[p.hide_render for p in pieces]]
              for f in (1, 7, 10, 11, 16, 20, 25)}
    assert bpy.ops.coremorph.bake_growth() == {"FINISHED"}
    assert holder[growth.BAKED]
    for p in pieces:
        assert not p.animation_data.drivers and not p.data.shape_keys.animation_data.drivers
    for f, expected in before.items():
        got = [evaluated_world_vertices(p, f) for p in pieces]
        for a, b in zip(got, expected):
            np.testing.assert_allclose(a, b, atol=1e-5)
        assert [p.hide_render for p in pieces] == expected[-1], f
        assert [p.scale[0] for p in pieces] == [0.0 if h else 1.0 for h in expected[-1]], f
    assert not bpy.types.COREMORPH_OT_bake_growth.poll(bpy.context)  # once only


def test_2d_results_take_the_source_material_or_else_the_target_one():
    red = bpy.data.materials.new("red")
    blue = bpy.data.materials.new("blue")
    src, tgt = mesh_polygon("Square", SQUARE), mesh_polygon("Bar", SQUARE_AND_BAR)
    tgt.data.materials.append(blue)
    select(src, tgt)
    assert bpy.ops.coremorph.grow(shape_keys=4, hide_inputs=False) == {"FINISHED"}
    assert bpy.context.active_object.active_material == blue
    src.data.materials.append(red)
    select(src, tgt)
    assert bpy.ops.coremorph.grow(shape_keys=4, hide_inputs=False) == {"FINISHED"}
    assert bpy.context.active_object.active_material == red


def test_3d_pieces_keep_their_inputs_materials():
    red = bpy.data.materials.new("red")
    blue = bpy.data.materials.new("blue")
    src = mesh_object("Head", primitives.uv_sphere(rings=10, segments=20))
    tgt = mesh_object("Horned", primitives.sphere_with_horn(rings=10, segments=20))
    src.data.materials.append(red)
    tgt.data.materials.append(blue)
    select(src, tgt)
    assert bpy.ops.coremorph.grow(method="perimeter") == {"FINISHED"}
    pieces = sorted(bpy.context.active_object.children, key=lambda o: o.name)
    assert [p.active_material for p in pieces] == [red, blue]


def test_a_3d_input_without_material_borrows_the_other_one():
    blue = bpy.data.materials.new("blue")
    src = mesh_object("Head", primitives.uv_sphere(rings=10, segments=20))
    tgt = mesh_object("Horned", primitives.sphere_with_horn(rings=10, segments=20))
    tgt.data.materials.append(blue)
    select(src, tgt)
    assert bpy.ops.coremorph.grow(method="perimeter") == {"FINISHED"}
    pieces = sorted(bpy.context.active_object.children, key=lambda o: o.name)
    assert [p.active_material for p in pieces] == [blue, blue]


@pytest.mark.parametrize("dimension", [2, 3])
def test_a_result_removed_on_failure_leaves_no_growth_behind(dimension, monkeypatch):
    from coremorph.blender import bake

    def fail(*a, **k):
        raise RuntimeError("bake failed")

    monkeypatch.setattr(bake, "_animate", fail)
    actions, objects = len(bpy.data.actions), len(bpy.data.objects)
    with pytest.raises(RuntimeError):
        grow_2d() if dimension == 2 else grow_3d()
    assert len(bpy.data.objects) == objects + 2 and len(bpy.data.actions) == actions  # the two inputs only
