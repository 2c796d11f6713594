"""Face templates: the built-in iBUG 68-point layout, .pts files, and face space on any template."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import coremorph
from coremorph.faces import composite as faces
from coremorph.faces import space as facespace
from coremorph.faces import synthetic
from coremorph.faces.templates import IBUG68_TEMPLATE, FaceTemplate, resolve
from coremorph.io.landmarks import read_landmarks, read_pts, write_pts

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def size_of(points):
    return float(np.linalg.norm(points.max(0) - points.min(0)))


def test_the_ibug68_points_sit_where_the_layout_says_on_the_canonical_face():
    lm = synthetic.canonical_landmarks("ibug68")
    assert list(lm) == [f"p{k:02d}" for k in range(68)] == list(IBUG68_TEMPLATE.landmarks)
    p = np.array([lm[f"p{k:02d}"] for k in range(68)])
    size = size_of(p)
    # The canonical face is symmetric about x = 0: mirror pairs are mirror images, the midline
    # lies on the plane, and the subject's left (the larger index of a pair) is at x > 0.
    for left, right in IBUG68_TEMPLATE.mirror_pairs:
        assert np.abs(lm[left] * [-1, 1, 1] - lm[right]).max() < 1e-9 * size, (left, right)
        assert lm[left][0] > 0 > lm[right][0]
    assert max(abs(lm[n][0]) for n in IBUG68_TEMPLATE.midline) < 1e-9 * size
    assert np.all(np.diff(p[0:17, 0]) > 0)  # the jaw runs from the right ear to the left
    assert p[8, 1] == p[:17, 1].min()  # p08 is the chin
    for upper, lower in ((37, 41), (38, 40), (43, 47), (44, 46), (51, 57), (62, 66)):
        assert p[upper, 1] > p[lower, 1], (upper, lower)  # upper lids and lips first
    assert p[27, 1] > p[28, 1] > p[29, 1] > p[30, 1]  # the bridge runs down to the tip


def test_templates_resolve_by_name_object_or_json_file(tmp_path):
    assert resolve(None) is coremorph.DEFAULT_TEMPLATE and resolve("ibug68") is IBUG68_TEMPLATE
    doc = {"landmarks": ["a", "b", "c"], "segments": [["a", "b"], ["b", "c"]], "mirror_pairs": [["a", "c"]]}
    path = tmp_path / "t.json"
    path.write_text(json.dumps(doc))
    t = resolve(str(path))
    assert t.mirror_pairs == (("a", "c"),) and t.regions == ()
    with pytest.raises(ValueError, match="unknown template 'ibug69'"):
        resolve("ibug69")
    with pytest.raises(ValueError, match="mirror pair uses unknown landmark 'z'"):
        FaceTemplate.from_dict(dict(doc, mirror_pairs=[["a", "z"]]))


@pytest.fixture(scope="module")
def ibug_result():
    inputs = [synthetic.face(s, strength=1.5, template="ibug68") for s in range(4)]
    supermesh = synthetic.face(99, strength=0.0, vary_uvs=False, template="ibug68")  # symmetric
    return faces.composite(inputs, template="ibug68", supermesh=supermesh, texture=False)


def test_an_ibug68_composite_puts_its_landmarks_at_the_mean(ibug_result):
    r = ibug_result
    assert len(r.landmarks) == 68 and r.template is IBUG68_TEMPLATE
    mean = r.aligned_landmarks.mean(axis=0)
    got = np.array([r.landmarks[n] for n in IBUG68_TEMPLATE.landmarks])
    iod = np.linalg.norm(mean[36] - mean[45])
    off = np.linalg.norm(got - mean, axis=1) / iod
    assert off[17:].max() <= 0.001  # inner points
    assert off[:17].max() <= 0.02  # the jaw line, where the surface turns away from the view


def test_face_space_works_on_the_ibug68_template(ibug_result):
    r = ibug_result
    weights = facespace.region_weights(r)
    assert set(weights) == {"eyes", "nose", "mouth", "rest"}
    for region, landmark in (("eyes", "p37"), ("nose", "p30"), ("mouth", "p51")):
        k = int(np.argmin(np.linalg.norm(r.vertices - r.landmarks[landmark], axis=1)))
        assert weights[region][k] == max(w[k] for w in weights.values()) and weights["rest"][k] == 0.0, region
    idx, _, exact = facespace.mirror_map(r)
    assert exact
    sym, plane = facespace.symmetrize(r, r.remeshed[1], return_plane=True)
    assert np.abs(facespace.reflect(sym, plane)[idx[:, 0]] - sym).max() <= 1e-6 * size_of(sym)
    caricature = facespace.caricature(r, r.remeshed[0], 2.0)
    np.testing.assert_allclose(caricature - r.vertices, 2 * (r.remeshed[0] - r.vertices))


def test_a_template_without_face_space_data_says_what_is_missing():
    bare = FaceTemplate(IBUG68_TEMPLATE.landmarks, IBUG68_TEMPLATE.segments)
    inputs = [synthetic.face(s, template="ibug68") for s in range(3)]
    r = faces.composite(inputs, template=bare, texture=False)
    with pytest.raises(ValueError, match="declares no regions, which region weights needs"):
        facespace.region_weights(r)
    with pytest.raises(ValueError, match="declares no mirror pairs, which symmetry needs"):
        facespace.symmetrize(r)


@pytest.mark.parametrize("columns", [2, 3])
def test_pts_files_round_trip(tmp_path, columns):
    pts = np.random.default_rng(columns).normal(size=(68, columns)) * 100
    path = str(tmp_path / "face.pts")
    write_pts(path, pts)
    np.testing.assert_array_equal(read_pts(path), pts)
    lm = read_landmarks(path)
    assert list(lm) == list(IBUG68_TEMPLATE.landmarks) and lm["p05"].shape == (3,)
    np.testing.assert_array_equal(lm["p05"][:columns], pts[5])


@pytest.mark.parametrize("text, message", [
    ("version: 1\nn_points: 3\n{\n1 2\n3 4\n}\n", "n_points says 3, but 2 points are given"),
    ("version: 1\nn_points: 2\n{\n1 2\n3 x\n}\n", "line 5: coordinates must be numbers"),
    ("version: 1\nn_points: 2\n{\n1 2\n3 4\n", "no '}' closes the points opened on line 3"),
    ("version: 1\nn_points: 2\n1 2\n3 4\n}\n", "line 3: expected 'version:', 'n_points:' or '{'"),
    ("version: 1\n{\n1 2\n}\n", "no 'n_points:' line"),
    ("version: 1\nn_points: 2\n{\n1 2\n3 4 5\n}\n", "line 5: expected 2 or 3 finite coordinates"),
    ("version: 1\nn_points: two\n{\n}\n", "n_points must be a whole number"),
])
def test_bad_pts_files_are_refused_by_line(tmp_path, text, message):
    path = tmp_path / "bad.pts"
    path.write_text(text)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        read_pts(str(path))


def test_the_cli_composites_ibug68_faces_with_pts_sidecars(tmp_path):
    from coremorph.io.textured_obj import write_textured_obj

    paths = []
    for k in range(3):
        f = synthetic.face(k, template="ibug68")
        path = tmp_path / f"face{k}.obj"
        write_textured_obj(str(path), f["vertices"], f["triangles"], f["uvs"][f["triangles"]], f["image"])
        write_pts(str(tmp_path / f"face{k}.pts"), np.array([f["landmarks"][n] for n in IBUG68_TEMPLATE.landmarks]))
        paths.append(str(path))
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon")))
    r = subprocess.run([sys.executable, "-m", "coremorph", "composite", *paths, "--template", "ibug68", "--out", str(out)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert (out / "composite.obj").is_file() and (out / "composite.png").is_file()
    r = subprocess.run([sys.executable, "-m", "coremorph", "composite", *paths, "--out", str(out)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 2 and "--template ibug68" in r.stderr  # the default template finds none of its names
