"""Face composite operators in real Blender."""

import bpy
import numpy as np
import pytest

from coremorph import faces, synthetic
from coremorph.blender import face_objects

from helpers import evaluated_world_vertices, file_digest


def face_objects_in_scene(count=3):
    coll = bpy.context.scene.collection
    data = [synthetic.face(seed) for seed in range(count)]
    objs = [face_objects.create_face_object(f"Face{k}", d, coll) for k, d in enumerate(data)]
    return objs, data


def select_faces(objs, active):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active


def test_composite_object_has_the_average_at_zero_keys_and_each_face_at_one():
    objs, data = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite() == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    # Blender keeps float32 coordinates: the expectation is computed from what Blender holds.
    depsgraph = bpy.context.evaluated_depsgraph_get()
    expected = faces.composite([face_objects.face_data(o, depsgraph) for o in objs])
    keys = comp.data.shape_keys.key_blocks
    assert [k.name for k in keys] == ["Basis", "face: Face0", "face: Face1", "face: Face2"]
    np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.vertices, atol=1e-5)
    for i in range(3):
        for k in keys[1:]:
            k.value = 0.0
        keys[i + 1].value = 1.0
        np.testing.assert_allclose(evaluated_world_vertices(comp, 1), expected.remeshed[i], atol=1e-5)
    image = face_objects.face_image(comp)
    assert tuple(image.size) == (256, 256) and image.packed_file is not None
    got = face_objects.image_to_array(image)[..., :3].astype(int)
    assert np.abs(got - expected.texture.astype(int)).max() <= 1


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
    assert len(marks) == len(faces.DEFAULT_TEMPLATE.landmarks)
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
