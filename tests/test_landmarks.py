"""Automatic landmarks: the Node detector on photographs whose true landmarks are known (the
built-in faces, painted and rendered), the `landmarks` CLI, composite2d without landmark
files, and detection on textured meshes. The detector is installed by scripts/setup.sh."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from coremorph import _native

from coremorph.faces.landmarks import detect as landmark_detect
from coremorph.faces.landmarks import photos as photo_landmarks

from coremorph.faces.landmarks import mesh as mesh_landmarks

from coremorph.faces import photos as photo_composite

from coremorph.faces import rendered as rendered_faces
from coremorph.io.landmarks import read_pts, write_pts

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_cli(*args, env=None):
    env = dict(os.environ, PYTHONPATH=os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon")), **(env or {}))
    return subprocess.run([sys.executable, "-m", "coremorph", *args], capture_output=True, text=True, env=env)


@pytest.fixture(scope="module")
def photos():
    return rendered_faces.test_photos(15, size=320)


@pytest.fixture(scope="module")
def detected(photos):
    return landmark_detect.detect_landmarks([p.image for p in photos])


def test_rendered_faces_are_found_with_a_small_point_error(photos, detected):
    found = [d for d in detected if d]
    assert len(found) >= 0.95 * len(photos)
    errors = np.concatenate([rendered_faces.point_errors(d[0].points, p.points) for p, d in zip(photos, detected) if d])
    assert np.median(errors) <= 9.0
    assert all(0.5 <= d[0].confidence <= 1.0 for d in found)


def test_a_composite_from_detected_landmarks_is_as_sharp_as_from_true_ones(photos, detected):
    images = [p.image for p in photos]
    true = photo_composite.composite_images(images, [p.points for p in photos])
    # as composite2d does: the detected points registered to the composite of the others
    marks = photo_landmarks.registered(images, [d[0].points for d in detected], range(len(images)))
    auto = photo_composite.composite_images(images, marks)
    sharpness = rendered_faces.hull_sharpness
    assert sharpness(auto.image, auto.landmarks) >= 0.95 * sharpness(true.image, true.landmarks)
    # and inside the true composite's hull too, so that a smaller hull cannot pass for sharpness
    assert sharpness(auto.image, true.landmarks) >= 0.92 * sharpness(true.image, true.landmarks)
    errors = np.concatenate([rendered_faces.point_errors(m, p.points) for m, p in zip(marks, photos)])
    assert np.median(errors) <= 9.0


def test_faces_that_fill_the_frame_are_found_by_the_fallbacks(photos):
    crops, truths = [], []
    for p in photos[:6]:
        (x0, y0), (x1, y1) = p.points.min(0).astype(int) + 4, p.points.max(0).astype(int) - 4
        crops.append(np.ascontiguousarray(p.image[y0:y1, x0:x1]))
        truths.append(p.points - (x0, y0))
    with landmark_detect.Detector() as d:
        faces = [d.detect(c) for c in crops]
    assert all(faces)
    assert any(f[0].source != "detector" for f in faces)
    errors = np.concatenate([rendered_faces.point_errors(f[0].points, t) for f, t in zip(faces, truths)])
    assert np.median(errors) <= 12.0


def test_an_image_without_a_face_gets_none():
    blank = np.full((240, 320, 3), 128, np.uint8)
    assert landmark_detect.detect_landmarks([blank]) == [[]]


def test_the_cli_writes_pts_and_confidences_and_names_images_without_a_face(tmp_path, photos):
    two = np.hstack([photos[0].image, photos[1].image])  # two faces side by side
    _native.write_image(str(tmp_path / "two.png"), two)
    _native.write_image(str(tmp_path / "blank.png"), np.full((200, 200, 3), 90, np.uint8))
    out = tmp_path / "out"
    r = run_cli("landmarks", str(tmp_path / "two.png"), str(tmp_path / "blank.png"), "--out", str(out), "--all")
    assert r.returncode == 1, r.stderr
    assert "blank.png: no face found" in r.stderr
    assert sorted(os.listdir(out)) == ["landmarks.json", "two_0.pts", "two_1.pts"]
    report = json.loads((out / "landmarks.json").read_text())["images"]
    assert [f["file"] for f in report[str(tmp_path / "two.png")]] == ["two_0.pts", "two_1.pts"]
    assert all(0.5 <= f["confidence"] <= 1 for f in report[str(tmp_path / "two.png")])
    assert report[str(tmp_path / "blank.png")] == []
    # both faces, each near its truth (the second face is 320 px to the right)
    got = sorted((read_pts(str(out / f"two_{k}.pts")) for k in range(2)), key=lambda p: p[:, 0].mean())
    for pts, truth in zip(got, (photos[0].points, photos[1].points + (320, 0))):
        assert np.median(rendered_faces.point_errors(pts, truth)) <= 12.0
    # one face per image by default, exit 0 when all have one; existing files are kept
    (out / "two.pts").write_text("hand-made")
    r = run_cli("landmarks", str(tmp_path / "two.png"), "--out", str(out))
    assert r.returncode == 0 and "kept the existing" in r.stderr
    assert (out / "two.pts").read_text() == "hand-made"


def test_composite2d_detects_only_what_has_no_file_and_never_writes_beside_images(tmp_path, photos):
    for k, p in enumerate(photos[:3]):
        _native.write_image(str(tmp_path / f"f{k}.png"), p.image)
    write_pts(str(tmp_path / "f0.pts"), photos[0].points)
    hand = (tmp_path / "f0.pts").read_bytes()
    images = [str(tmp_path / f"f{k}.png") for k in range(3)]
    r = run_cli("composite2d", *images, "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    assert "detected landmarks" in r.stderr and "f1.png" in r.stderr and "f0.png (" not in r.stderr
    assert sorted(os.listdir(tmp_path / "out" / "detected")) == ["f1.pts", "f2.pts"]
    assert (tmp_path / "f0.pts").read_bytes() == hand and not (tmp_path / "f1.pts").exists()
    r = run_cli("composite2d", *images, "--out", str(tmp_path / "auto"), "--landmarks", "auto")
    assert r.returncode == 0 and "f0.png (" in r.stderr
    detected0 = read_pts(str(tmp_path / "auto" / "detected" / "f0.pts"))
    assert np.median(rendered_faces.point_errors(detected0, photos[0].points)) <= 12.0


def test_without_the_npm_packages_the_error_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setenv("COREMORPH_NODE_MODULES", str(tmp_path))
    with pytest.raises(landmark_detect.DetectorUnavailable, match="run scripts/setup.sh"):
        landmark_detect.detect_landmarks([np.zeros((64, 64, 3), np.uint8)])
    _native.write_image(str(tmp_path / "a.png"), np.zeros((64, 64, 3), np.uint8))
    r = run_cli("landmarks", str(tmp_path / "a.png"), "--out", str(tmp_path), env={"COREMORPH_NODE_MODULES": str(tmp_path)})
    assert r.returncode == 2 and "npm packages of tools/landmarks" in r.stderr and "Traceback" not in r.stderr


def test_mesh_landmarks_are_lifted_onto_the_surface_whatever_the_facing():
    face = rendered_faces.painted_face(3)
    turn = mesh_landmarks.facing_rotation("-y").T  # the face now looks along -y, up +z
    verts = face["vertices"] @ turn.T
    truth = {k: turn @ v for k, v in face["landmarks"].items()}
    found = mesh_landmarks.detect_mesh_landmarks(verts, face["triangles"], face["uvs"], face["image"])
    assert found.facing == "-y"
    assert np.median(mesh_landmarks.landmark_error(found.landmarks, truth)) < 0.12
    assert set(found.missed) <= set(found.landmarks)


def test_lift_hits_the_surface_and_reports_rays_that_miss():
    from coremorph.faces import render as face_render

    verts = np.array([[-1, -1, 0.5], [1, -1, 0.5], [1, 1, 0.5], [-1, 1, 0.5]], float)
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    view = face_render.framing(verts, np.eye(3), 100, 100, fill=0.5)
    pixels = view.project(np.array([[0.25, -0.5, 0.5], [3.0, 0.0, 0.5]]))[:, :2]
    points, missed = mesh_landmarks.lift(verts, tris, view, pixels)
    np.testing.assert_allclose(points[0], [0.25, -0.5, 0.5], atol=1e-9)
    assert missed == [1]
    np.testing.assert_allclose(points[1][:1], [1.0])


def test_a_node_that_is_not_there_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("COREMORPH_NODE", str(tmp_path / "no-node"))
    with pytest.raises(landmark_detect.DetectorUnavailable, match="need Node.js"):
        landmark_detect.Detector()
