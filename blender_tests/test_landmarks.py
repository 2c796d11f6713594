"""Detected landmarks in real Blender: scans without landmarks to a Face Composite, and photo
composites from photographs without landmark files. They run the Node detector, which
scripts/setup.sh installs."""

import math

import bpy
import numpy as np
import pytest
from mathutils import Matrix

from coremorph.faces import composite as face_composite

from coremorph.faces.landmarks import mesh as mesh_landmarks

from coremorph.faces import rendered as rendered_faces

from coremorph.faces import synthetic
from coremorph.blender import face_objects
from coremorph.io.landmarks import write_pts

from helpers import select_faces


def painted_scan(seed, holes=0):
    """A painted built-in face with scanner holes (eyes excepted: the detector needs them)."""
    face = rendered_faces.painted_face(seed)
    if holes:
        face = synthetic.punch_holes({**face, "landmarks": {**face["landmarks"], "nose_tip": face["landmarks"]["p30"]}},
                                     synthetic.SCAN_HOLES[2:2 + holes])
        face["landmarks"] = {k: v for k, v in face["landmarks"].items() if k != "nose_tip"}
    return face


def scan_object(name, face):
    """The face without its landmarks, turned to face Blender's front (-Y, up +Z)."""
    obj = face_objects.create_face_object(name, {**face, "landmarks": {}}, bpy.context.scene.collection)
    obj.matrix_world = Matrix.Rotation(math.radians(90), 4, "X")
    return obj


def world(obj, points):
    m = np.array(obj.matrix_world)
    return {k: m[:3, :3] @ np.asarray(v) + m[:3, 3] for k, v in points.items()}


def test_scans_without_landmarks_get_detected_ones_and_composite_end_to_end():
    data = [painted_scan(seed, holes=seed) for seed in range(3)]
    objs = [scan_object(f"Scan{k}", d) for k, d in enumerate(data)]
    for k, (obj, face) in enumerate(zip(objs, data)):
        select_faces([obj], obj)
        # The default facing (auto: a render and a detection per axis) once; the others are told.
        assert bpy.ops.coremorph.detect_landmarks(**({} if k == 0 else {"facing": "-y"})) == {"FINISHED"}
        got = {n: np.array(e.matrix_world.translation) for n, e in face_objects.landmark_empties(obj).items()}
        assert sorted(got) == [f"p{k:02d}" for k in range(68)]
        error = mesh_landmarks.landmark_error(got, world(obj, face["landmarks"]))
        assert np.median(error) < 0.12, f"{obj.name}: median error {np.median(error):.3f} of the eye distance"
    select_faces(objs, objs[0])
    assert bpy.ops.coremorph.composite(template="ibug68", face_space=False) == {"FINISHED"}
    comp = bpy.data.objects["Composite"]
    assert [k.name for k in comp.data.shape_keys.key_blocks] == ["Basis", "face: Scan0", "face: Scan1", "face: Scan2"]
    # the same composite from the true landmarks: the detected one lies close to it
    depsgraph = bpy.context.evaluated_depsgraph_get()
    truth = []
    for obj, face in zip(objs, data):
        d = face_objects.face_data(obj, depsgraph)
        d["landmarks"] = world(obj, face["landmarks"])
        truth.append(d)
    expected = face_composite.composite(truth, template="ibug68")
    got = face_objects.face_data(comp, depsgraph, need_image=False)["vertices"]
    eyes = np.linalg.norm(np.mean([truth[0]["landmarks"][f"p{k}"] for k in range(36, 42)], axis=0)
                          - np.mean([truth[0]["landmarks"][f"p{k}"] for k in range(42, 48)], axis=0))
    offset = np.linalg.norm(got - expected.vertices, axis=1)
    assert np.median(offset) < 0.1 * eyes, f"composite moved by {np.median(offset) / eyes:.3f} eye distances"


def test_detect_landmarks_keeps_hand_placed_empties_unless_told():
    face = painted_scan(0)
    obj = scan_object("Scan", face)
    hand = bpy.data.objects.new("p30", None)
    hand[face_objects.LANDMARK_PROP] = "p30"
    bpy.context.scene.collection.objects.link(hand)
    hand.parent = obj
    hand.matrix_world.translation = (0.0, -50.0, 0.0)
    select_faces([obj], obj)
    assert bpy.ops.coremorph.detect_landmarks(facing="-y") == {"FINISHED"}
    np.testing.assert_allclose(hand.matrix_world.translation, (0.0, -50.0, 0.0), atol=1e-4)
    assert len(face_objects.landmark_empties(obj)) == 68
    assert bpy.ops.coremorph.detect_landmarks(facing="-y", replace=True) == {"FINISHED"}
    assert np.linalg.norm(np.array(hand.matrix_world.translation) - (0.0, -50.0, 0.0)) > 10


def test_detect_landmarks_without_node_packages_reports_and_changes_nothing(monkeypatch, tmp_path):
    obj = scan_object("Scan", painted_scan(0))
    monkeypatch.setenv("COREMORPH_NODE_MODULES", str(tmp_path))
    select_faces([obj], obj)
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="need the npm packages of tools/landmarks"):
        bpy.ops.coremorph.detect_landmarks()
    assert len(bpy.data.objects) == before


def test_a_mesh_that_shows_no_face_is_refused():
    face = painted_scan(0)
    face["image"] = np.full_like(face["image"], 150)
    obj = scan_object("Blank", face)
    select_faces([obj], obj)
    with pytest.raises(RuntimeError, match="no face found on the mesh seen from -y"):
        bpy.ops.coremorph.detect_landmarks(facing="-y")
    assert not face_objects.landmark_empties(obj)


def test_photo_composite_detects_landmarks_of_photographs_without_files(tmp_path, capsys):
    from coremorph import _native

    photos = rendered_faces.test_photos(3, size=256)
    files = []
    for k, photo in enumerate(photos):
        files.append(tmp_path / f"face{k}.png")
        _native.write_image(str(files[-1]), photo.image)
    write_pts(str(tmp_path / "face0.pts"), photos[0].points)  # one hand-made file
    hand = (tmp_path / "face0.pts").read_bytes()
    result = bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=[{"name": f.name} for f in files])
    assert result == {"FINISHED"}
    out = capsys.readouterr().out
    assert "detected landmarks for: face1.png" in out and "face0.png (" not in out
    assert (tmp_path / "face0.pts").read_bytes() == hand
    assert not (tmp_path / "face1.pts").exists()
    with pytest.raises(RuntimeError, match="face1.png: no landmarks beside it"):
        bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=[{"name": f.name} for f in files],
                                           landmarks="FILES")


def test_photo_composite_without_opencv_reports_that_detected_points_are_not_registered(tmp_path, capsys, monkeypatch):
    from coremorph import _native
    from coremorph.faces.landmarks import register as landmark_register

    files = []
    for k, photo in enumerate(rendered_faces.test_photos(3, size=256)):
        files.append(tmp_path / f"face{k}.png")
        _native.write_image(str(files[-1]), photo.image)
    monkeypatch.setattr(landmark_register, "available", lambda: False)  # as in official Blender builds
    result = bpy.ops.coremorph.composite_photos(directory=str(tmp_path), files=[{"name": f.name} for f in files])
    assert result == {"FINISHED"}
    assert "detected landmarks are not registered to the other faces" in capsys.readouterr().out
