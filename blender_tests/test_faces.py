"""Face composite operators in real Blender."""

import bpy
import numpy as np
import pytest

from coremorph import DEFAULT_TEMPLATE
from coremorph.faces import composite as faces

from coremorph.faces import synthetic
from coremorph.blender import face_objects

from helpers import evaluated_world_vertices, file_digest, select_faces


def face_objects_in_scene(count=3):
    coll = bpy.context.scene.collection
    data = [synthetic.face(seed) for seed in range(count)]
    objs = [face_objects.create_face_object(f"Face{k}", d, coll) for k, d in enumerate(data)]
    return objs, data


def test_composite_object_has_the_average_at_zero_keys_and_each_face_at_one():
    objs, data = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    # Blender keeps float32 coordinates: the expectation is computed from what Blender holds.
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = faces.composite([face_objects.face_data(o, depsgraph) for o in objs])
    keys = comp.data.shape_keys.key_blocks
    assert [k.name for k in keys][:4] == ["Basis", "face: Face0", "face: Face1", "face: Face2"]
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.vertices, atol=1e-5)
    for i in range(3):
        for k in keys[1:]:
            k.value = 0.0
        keys[f"face: Face{i}"].value = 1.0
        np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.remeshed[i], atol=1e-5)
    image = face_objects.face_image(comp)
    assert tuple(image.size) == (256, 256) and image.packed_file is not None
    got = face_objects.image_to_array(image)[..., :3].astype(int)
    assert np.abs(got - expected.texture.astype(int)).max() <= 1


def test_scans_with_holes_composite_in_blender_and_report_their_shares(capsys):
    coll = bpy.context.scene.collection
    data = [synthetic.scan(seed, holes=seed) for seed in range(4)]  # the reference whole, then 1-3 holes
    objs = [face_objects.create_face_object(f"Scan{k}", d, coll) for k, d in enumerate(data)]
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = faces.composite([face_objects.face_data(o, depsgraph) for o in objs])
    assert np.all(expected.in_holes[1:] > 0)
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.vertices, atol=1e-5)
    assert "supermesh share filled in holes: Scan1" in capsys.readouterr().out


def test_whole_heads_composite_through_the_sphere_domain_in_blender():
    coll = bpy.context.scene.collection
    objs = [face_objects.create_face_object(f"Head{k}", synthetic.head(k, subdivisions=3), coll) for k in range(3)]
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = faces.composite([face_objects.face_data(o, depsgraph) for o in objs])
    assert expected.sphere_flipped == [0, 0, 0]
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.vertices, atol=1e-5)
    keys = comp.data.shape_keys.key_blocks
    keys["face: Head2"].value = 1.0
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.remeshed[2], atol=1e-5)


def test_a_correspondence_morph_keeps_the_base_and_ends_on_each_target():
    from coremorph import _native

    coll = bpy.context.scene.collection
    base = face_objects.create_face_object("HeadA", synthetic.head(0, subdivisions=4), coll)
    targets = [face_objects.create_face_object(f"Head{k}", synthetic.head(k, subdivisions=5, strength=2.0), coll) for k in (5, 6)]
    select_faces([base] + targets, base)
    assert bpy.ops.coremorph.morph_similar() == {"FINISHED"}
    obj = bpy.data.objects["HeadA morph"]
    keys = obj.data.shape_keys.key_blocks
    assert [k.name for k in keys] == ["Basis", "morph: Head5", "morph: Head6"]
    np.testing.assert_array_equal(evaluated_world_vertices(obj, 1), evaluated_world_vertices(base, 1))  # key 0: A
    # A's UVs and material are kept
    uv_a, uv_m = np.empty(len(base.data.loops) * 2), np.empty(len(obj.data.loops) * 2)
    base.data.uv_layers.active.data.foreach_get("uv", uv_a)
    obj.data.uv_layers.active.data.foreach_get("uv", uv_m)
    np.testing.assert_array_equal(uv_a, uv_m)
    assert obj.active_material == base.active_material
    base.data.calc_loop_triangles()
    tri = np.array([list(t.vertices) for t in base.data.loop_triangles])
    for target, name in zip(targets, ("morph: Head5", "morph: Head6")):
        keys[name].value = 1.0
        got = evaluated_world_vertices(obj, 1)
        b = np.array([v.co for v in target.data.vertices])
        bt = np.array([list(t.vertices) for t in target.data.polygons])
        size = float(np.linalg.norm(np.ptp(b, axis=0)))
        d1 = np.linalg.norm(_native.closest_points((b, bt), got) - got, axis=1).max()
        d2 = np.linalg.norm(_native.closest_points((got, tri), b) - b, axis=1).max()
        assert max(d1, d2) <= 0.005 * size  # key 1 is B (Hausdorff)
        keys[name].value = 0.5
        assert _native.self_intersecting_pairs((evaluated_world_vertices(obj, 1), tri)) == 0
        keys[name].value = 0.0


def test_a_correspondence_morph_of_an_open_mesh_is_refused_and_changes_nothing():
    coll = bpy.context.scene.collection
    base = face_objects.create_face_object("HeadA", synthetic.head(0, subdivisions=3), coll)
    face = face_objects.create_face_object("Face", synthetic.face(1), coll)
    select_faces([base, face], base)
    before = file_digest()
    with pytest.raises(RuntimeError, match="Face is not closed"):
        bpy.ops.coremorph.morph_similar()
    assert file_digest() == before


def test_inputs_from_blender_match_the_plain_python_data():
    objs, data = face_objects_in_scene(1)
    d = face_objects.face_data(objs[0], bpy.context.evaluated_depsgraph_get())
    np.testing.assert_allclose(d["vertices"], data[0]["vertices"], atol=1e-6)
    np.testing.assert_allclose(d["uvs"], data[0]["uvs"][data[0]["triangles"]], atol=1e-6)
    assert np.abs(d["image"][..., :3].astype(int) - data[0]["image"].astype(int)).max() <= 1
    assert sorted(d["landmarks"]) == sorted(data[0]["landmarks"])


def test_add_landmarks_creates_the_missing_ones_on_the_surface():
    objs, data = face_objects_in_scene(1)
    for child in list(objs[0].children):
        if face_objects.landmark_name(child) in ("nose_tip", "mouth_l"):
            bpy.data.objects.remove(child)
    bpy.context.view_layer.objects.active = objs[0]
    assert bpy.ops.coremorph.add_landmarks() == {"FINISHED"}
    marks = face_objects.landmark_empties(objs[0])
    assert len(marks) == len(DEFAULT_TEMPLATE.landmarks)
    true_tip = data[0]["landmarks"]["nose_tip"]
    assert np.linalg.norm(np.array(marks["nose_tip"].matrix_world.translation) - true_tip) < 1.5  # cm, an estimate


def test_a_missing_landmark_is_named_and_leaves_the_file_unchanged():
    objs, _ = face_objects_in_scene(2)
    for child in list(objs[1].children):
        if face_objects.landmark_name(child) == "mouth_r":
            bpy.data.objects.remove(child)
    select_faces(objs, objs[0])
    before = file_digest()
    with pytest.raises(RuntimeError, match="Face1: landmark 'mouth_r' is missing"):
        bpy.ops.coremorph.composite()
    assert file_digest() == before


def render_sheet_module():
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
    import render_sheet

    return render_sheet


def scene_with_camera(size=48):
    scene = bpy.context.scene
    render_sheet_module().top_camera(scene, center=(0, -0.5), ortho_scale=19.0, height=60)
    world = bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs[1].default_value = 1.0
    scene.view_settings.view_transform = "Standard"  # the same colours in 3.x (Filmic) and 4.x+ (AgX)
    scene.render.engine = "CYCLES"
    # Enough samples that a colour change of 0.01 stands above the sampling noise (at 4,
    # Cycles 3.4's sparkles alone passed a 0.02 bar, and 4.x samples differently).
    scene.cycles.samples = 32
    scene.cycles.use_denoising = False
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    return scene


def render_pixels(scene, path):
    return render_sheet_module()._render(scene, path)


def test_face_space_keys_groups_traits_and_live_texture(tmp_path):
    objs, _ = face_objects_in_scene(4)
    csv = tmp_path / "scores.csv"
    csv.write_text("face,warmth\nFace0,1\nFace1,5\nFace2,2\nFace3,7\n")
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite(scores_csv=str(csv), trait_k=2) == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    keys = comp.data.shape_keys.key_blocks
    depsgraph = bpy.context.evaluated_depsgraph_get()
    result = faces.composite([face_objects.face_data(o, depsgraph) for o in objs], names=[o.name for o in objs])
    size = float(np.linalg.norm(result.vertices.max(0) - result.vertices.min(0)))
    # PCA keys span ±3σ; the explained variance decreases
    assert [keys[f"PC{k}"].slider_min for k in (1, 2, 3)] == [-3.0] * 3
    explained = list(comp["coremorph_explained_variance"])
    assert explained == sorted(explained, reverse=True) and abs(sum(explained) - 1) < 1e-9
    # the trait slider: +1 is the high group, −1 the low group (Face3, Face1 / Face0, Face2)
    from coremorph.faces import space as facespace

    high, low = facespace.trait_groups({"Face0": 1, "Face1": 5, "Face2": 2, "Face3": 7}, result.names, k=2)
    for value, group in ((1.0, high), (-1.0, low)):
        keys["trait: warmth"].value = value
        got = evaluated_world_vertices(comp, 1)
        want, _ = facespace.group_composite(result, group)
        assert np.abs(got - want).max() <= 1e-5 * size + 1e-5
    keys["trait: warmth"].value = 0.0
    # a region key leaves every vertex of weight 0 where it is
    keys["face: Face1 [nose]"].value = 1.0
    moved = evaluated_world_vertices(comp, 1) - result.vertices
    group = comp.vertex_groups["nose"].index
    weight = np.array([next((g.weight for g in v.groups if g.group == group), 0.0) for v in comp.data.vertices])
    assert np.abs(moved[weight == 0]).max() <= 1e-5
    assert np.abs(moved[weight == weight.max()]).max() > 1e-3  # its core (shared where regions overlap)
    keys["face: Face1 [nose]"].value = 0.0
    # the material follows the face keys. The key's geometry is pinned by an empty vertex
    # group, so any change in the render comes from the driven texture mix alone.
    comp.vertex_groups.new(name="pinned")
    keys["face: Face3"].vertex_group = "pinned"
    for o in objs:
        o.hide_render = True
    scene = scene_with_camera()
    at_zero = render_pixels(scene, str(tmp_path / "zero.png"))
    keys["face: Face3"].value = 1.0
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), result.vertices, atol=1e-5)
    at_one = render_pixels(scene, str(tmp_path / "one.png"))
    assert np.abs(at_one - at_zero)[..., :3].mean() > 0.002
    keys["face: Face3"].value = 0.0
    again = render_pixels(scene, str(tmp_path / "again.png"))
    assert np.abs(again - at_zero)[..., :3].mean() < 0.5 * np.abs(at_one - at_zero)[..., :3].mean()


def test_region_keys_carry_texture_masked_like_the_shape_and_rebuild_the_face(tmp_path):
    objs, _ = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    keys = comp.data.shape_keys.key_blocks
    regions = ["eyes", "nose", "mouth", "rest"]
    for o in objs:
        o.hide_render = True
    scene = scene_with_camera(96)
    zero = render_pixels(scene, str(tmp_path / "zero.png"))
    rest_shape = evaluated_world_vertices(comp, 1)
    # every region key of a face at 1 is that face, in shape and in colour
    keys["face: Face2"].value = 1.0
    face_shape = evaluated_world_vertices(comp, 1)
    face = render_pixels(scene, str(tmp_path / "face.png"))
    keys["face: Face2"].value = 0.0
    for r in regions:
        keys[f"face: Face2 [{r}]"].value = 1.0
    size = float(np.ptp(face_shape, axis=0).max())
    assert np.abs(evaluated_world_vertices(comp, 1) - face_shape).max() <= 1e-4 * size
    by_regions = render_pixels(scene, str(tmp_path / "regions.png"))
    change = np.abs(face - zero)[..., :3].mean()
    assert change > 0.002 and np.abs(by_regions - face)[..., :3].mean() < 0.05 * change
    for r in regions:
        keys[f"face: Face2 [{r}]"].value = 0.0
    # one region's key, its geometry pinned: the colour changes, and only inside that region
    comp.vertex_groups.new(name="pinned")
    for name in ("face: Face2", "face: Face2 [eyes]"):
        keys[name].vertex_group = "pinned"
    keys["face: Face2"].value = 1.0
    face_colour = np.abs(render_pixels(scene, str(tmp_path / "face_colour.png")) - zero)[..., :3].max(axis=2)
    keys["face: Face2"].value = 0.0
    keys["face: Face2 [eyes]"].value = 1.0
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), rest_shape, atol=1e-5)  # pinned: colour alone
    eyes_colour = np.abs(render_pixels(scene, str(tmp_path / "eyes_colour.png")) - zero)[..., :3].max(axis=2)
    assert (eyes_colour > 0.01).sum() > 20  # the eyes take the face's colour
    assert (eyes_colour > 0.01).sum() < 0.5 * (face_colour > 0.01).sum()  # the rest does not
    # no colour where the face has none to give (but for a pixel or two of sampling noise)
    assert (face_colour[eyes_colour > 0.01] > 0.0025).mean() > 0.98


def test_differences_past_the_live_texture_budget_are_reported(monkeypatch):
    from coremorph.blender import face_space_keys
    from coremorph.blender.operators_faces import build_composite_object

    objs, _ = face_objects_in_scene(3)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    result = faces.composite([face_objects.face_data(o, depsgraph) for o in objs], names=[o.name for o in objs])
    comp = build_composite_object("Composite", result, result.names, bpy.context.scene.collection)
    monkeypatch.setattr(face_space_keys, "MAX_LIVE_TEXTURES", 2)
    report = face_space_keys.build_face_space(comp, result)
    assert report["textures_left_out"] == ["face: Face2"]
    images = [n for n in comp.active_material.node_tree.nodes if n.type == "TEX_IMAGE"]
    assert len(images) == 3  # the composite's and two differences


def test_stimulus_rendering_writes_views_and_a_manifest(tmp_path):
    import json
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
    import render_stimuli

    objs, _ = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    manifest = render_stimuli.render_stimuli(comp, str(tmp_path), ["front", "profile"], 32, 2, {"PC1": 1.5})
    assert [v["name"] for v in manifest["views"]] == ["front", "profile"]
    for v in manifest["views"]:
        assert (tmp_path / v["file"]).stat().st_size > 0
    saved = json.loads((tmp_path / "manifest.json").read_text())
    assert saved["shape_keys"]["PC1"] == 1.5 and saved["lights"] and saved["camera"]["type"] == "ORTHO"


def test_any_face_key_can_be_symmetrized_exactly_on_a_symmetric_supermesh():
    from coremorph.blender import face_space_keys as face_space

    objs, _ = face_objects_in_scene(3)
    template = synthetic.face(99, strength=0.0, vary_uvs=False)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    data = [face_objects.face_data(o, depsgraph) for o in objs]
    result = faces.composite(data, supermesh=template, names=[o.name for o in objs])
    from coremorph.blender.operators_faces import build_composite_object

    comp = build_composite_object("Composite", result, result.names, bpy.context.scene.collection)
    face_space.build_face_space(comp, result, regions=False, live_texture=False)
    kb = face_space.symmetrize_key(comp, "face: Face1")
    assert kb.name == "face: Face1 symmetric" and comp["coremorph_mirror_exact"]
    co = np.empty(len(comp.data.vertices) * 3)
    kb.data.foreach_get("co", co)
    sym = co.reshape(-1, 3)
    from coremorph.faces import space as facespace

    idx, _, _ = facespace.mirror_map(result)
    marks = {n: sym[i] for n, i in comp["coremorph_landmark_vertices"].items()}
    plane = facespace.mirror_plane(marks, result.template.mirror_pairs)
    size = float(np.ptp(sym, axis=0).max())
    # float32 storage: symmetric to within a few single-precision steps
    assert np.abs(facespace.reflect(sym, plane)[idx[:, 0]] - sym).max() <= 1e-5 * size
    with pytest.raises(ValueError, match="no shape key"):
        face_space.symmetrize_key(comp, "face: Nobody")


def test_weight_operators_normalise_reset_and_report():
    objs, _ = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite(face_space=False) == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    keys = comp.data.shape_keys.key_blocks
    keys["face: Face0"].value, keys["face: Face1"].value = 0.6, 0.9
    assert bpy.ops.coremorph.normalise_weights() == {"FINISHED"}
    assert abs(keys["face: Face0"].value + keys["face: Face1"].value - 1.0) < 1e-6
    assert bpy.ops.coremorph.reset_weights() == {"FINISHED"}
    assert all(kb.value == 0 for kb in keys[1:])
    with pytest.raises(RuntimeError, match="no face key has a positive value"):
        bpy.ops.coremorph.normalise_weights()
    with pytest.raises(RuntimeError, match="no mirror map"):
        bpy.ops.coremorph.symmetrize_key()


def test_ibug68_faces_with_a_supermesh_object_and_redo_with_new_warp_constants():
    coll = bpy.context.scene.collection
    objs = [face_objects.create_face_object(f"Face{k}", synthetic.face(k, template="ibug68"), coll) for k in range(3)]
    super_data = synthetic.face(99, strength=0.0, vary_uvs=False, template="ibug68")
    face_objects.create_face_object("Super", super_data, coll)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite(template="ibug68", supermesh="Super", texture_size=64) == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    assert tuple(face_objects.face_image(comp).size) == (64, 64)
    assert len(comp.data.vertices) == len(super_data["vertices"])
    assert {g.name for g in comp.vertex_groups} >= {"eyes", "nose", "mouth", "rest"}
    assert len(comp["coremorph_landmark_vertices"]) == 68
    first = evaluated_world_vertices(comp, 1)
    # Redo re-runs the operator with the new options (its undo step is not there in background).
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite(template="ibug68", supermesh="Super", warp_b=0.5, face_space=False) == {"FINISHED"}
    again = evaluated_world_vertices(bpy.data.objects["Composite.001"], 1)
    assert np.abs(again - first).max() > 1e-4  # the warp constants reach the composite
    select_faces(objs, objs[0])
    with pytest.raises(RuntimeError, match="no object named 'Nobody'"):
        bpy.ops.coremorph.composite(template="ibug68", supermesh="Nobody")


def test_add_landmarks_places_the_68_ibug_points():
    obj = face_objects.create_face_object("Bare", dict(synthetic.face(0), landmarks={}), bpy.context.scene.collection)
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.coremorph.add_landmarks(template="ibug68") == {"FINISHED"}
    assert sorted(face_objects.landmark_empties(obj)) == [f"p{k:02d}" for k in range(68)]


def test_all_region_keys_of_one_face_give_that_face():
    objs, data = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    keys = comp.data.shape_keys.key_blocks
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = faces.composite([face_objects.face_data(o, depsgraph) for o in objs])
    for k in keys[1:]:
        k.value = 0.0
    for region in ("eyes", "nose", "mouth", "rest"):
        keys[f"face: Face1 [{region}]"].value = 1.0
    size = float(np.ptp(expected.vertices, axis=0).max())
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.remeshed[1], atol=1e-5 * size)


def test_photo_composite_makes_a_textured_plane_from_image_files(tmp_path):
    from coremorph import _native
    from coremorph.faces import photos as photo_composite
    from coremorph.io.landmarks import write_pts

    names = []
    for k in range(3):
        image, marks = synthetic.photo(k, 128)
        _native.write_image(str(tmp_path / f"photo{k}.png"), image)
        write_pts(str(tmp_path / f"photo{k}.pts"), marks)
        names.append(f"photo{k}.png")
    before = len(bpy.data.objects)
    assert bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=[{"name": n} for n in names]) == {"FINISHED"}
    obj = bpy.context.active_object
    assert obj.name == "Photo Composite" and len(bpy.data.objects) == before + 1
    expected = photo_composite.composite_images([str(tmp_path / n) for n in names],
                                                [str(tmp_path / f"photo{k}.pts") for k in range(3)])
    got = face_objects.image_to_array(face_objects.face_image(obj))[..., :3].astype(int)
    assert np.abs(got - expected.image.astype(int)).max() <= 1
    (tmp_path / "photo2.pts").unlink()
    files = [{"name": n} for n in names]
    # by default an image without a file goes to the detector, which finds no face in this one
    with pytest.raises(RuntimeError, match="no face found in photo2.png"):
        bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=files)
    with pytest.raises(RuntimeError, match="photo2.png: no landmarks beside it"):
        bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=files, landmarks="FILES")
    assert len(bpy.data.objects) == before + 1  # a failure adds nothing
