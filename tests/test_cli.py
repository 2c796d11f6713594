"""`python3 -m coremorph grow2d` end to end, as a subprocess."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from pairs2d import rect
from polygon_metrics import hausdorff

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_cli(*args):
    env = dict(os.environ, PYTHONPATH=os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon")))
    return subprocess.run([sys.executable, "-m", "coremorph", *args], capture_output=True, text=True, env=env)


SQUARE = rect(0, 0, 4, 4)
BAR = np.array([[0, 0], [4, 0], [4, 1], [9, 1], [9, 3], [4, 3], [4, 4], [0, 4]], float)


@pytest.fixture
def inputs(tmp_path):
    src = tmp_path / "square.json"
    src.write_text(json.dumps({"points": SQUARE.tolist()}))
    tgt = tmp_path / "bar.txt"
    tgt.write_text("# x y per line\n" + "\n".join(f"{x},{y}" for x, y in BAR) + "\n")
    return src, tgt


@pytest.mark.parametrize("method", ["perimeter", "midpoint", "projection", "harmonic --outline"])
def test_grow2d_writes_frames_from_source_to_target(tmp_path, inputs, method):
    src, tgt = inputs
    out, svg = tmp_path / "morph.json", tmp_path / "strip.svg"
    r = run_cli("grow2d", str(src), str(tgt), "--method", *method.split(), "--frames", "5", "--out", str(out),
                "--svg", str(svg))
    method = method.split()[0]
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["method"] == method and doc["times"] == [0.0, 0.25, 0.5, 0.75, 1.0]
    frames = np.array(doc["frames"])
    assert frames.shape[0] == 5 and frames.shape[2] == 2
    assert hausdorff(frames[0], SQUARE) < 1e-9 and hausdorff(frames[-1], BAR) < 1e-9
    assert svg.read_text().count("<path") >= 5


def mesh_area(frame) -> float:
    v, t = np.array(frame["vertices"]), np.array(frame["triangles"], int).reshape(-1, 3)
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return float(0.5 * np.cross(b - a, c - a).sum())


def test_grow2d_grows_regions_harmonically_by_default(tmp_path, inputs):
    src, tgt = inputs
    out = tmp_path / "morph.json"
    assert run_cli("grow2d", str(src), str(tgt), "--frames", "3", "--out", str(out)).returncode == 0
    doc = json.loads(out.read_text())
    assert doc["method"] == "harmonic" and doc["format"] == "mesh" and len(doc["frames"]) == 3
    assert abs(mesh_area(doc["frames"][0]) - 16) < 1e-9 and abs(mesh_area(doc["frames"][-1]) - 26) < 1e-9


def test_grow2d_regions_with_holes_from_json_and_svg(tmp_path):
    """An annulus (JSON contours) closes into a disk with two holes (SVG, even-odd), and the
    words of a glyph file work the same way."""
    from coremorph.io.glyphs import text_contours

    ring = tmp_path / "ring.json"
    ring.write_text(json.dumps({"contours": [rect(0, 0, 6, 4).tolist(), rect(1, 1, 5, 3).tolist()]}))
    svg = tmp_path / "holes.svg"
    svg.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path fill-rule="evenodd" '
                   'd="M0 0 H6 V-4 H0 Z M1 -1 H2 V-3 H1 Z M4 -1 H5 V-3 H4 Z"/></svg>')
    out, strip = tmp_path / "o.json", tmp_path / "o.svg"
    r = run_cli("grow2d", str(ring), str(svg), "--frames", "5", "--out", str(out), "--svg", str(strip))
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert abs(mesh_area(doc["frames"][0]) - 16) < 1e-9 and abs(mesh_area(doc["frames"][-1]) - 20) < 1e-9
    assert doc["info"]["grown_parts"] == 1 and doc["info"]["absorbed_parts"] == 0  # the ring lies in the slab
    assert strip.read_text().count('fill="#3a7bd5"') == 5
    words = [tmp_path / "cat.json", tmp_path / "dog.json"]
    for path, word in zip(words, ("CAT", "DOG")):
        path.write_text(json.dumps({"contours": [c.tolist() for c in text_contours(word)]}))
    assert run_cli("grow2d", *map(str, words), "--frames", "4", "--out", str(out)).returncode == 0
    assert len(json.loads(out.read_text())["frames"]) == 4


def test_grow2d_reads_svg_paths_with_curves(tmp_path):
    svg = tmp_path / "blob.svg"
    svg.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M 1 -1 C 3 -1 3 -3 1 -3 q -2 0 -2 1 z"/></svg>')
    src = tmp_path / "sq.json"
    src.write_text(json.dumps(rect(0, 0, 2, 2).tolist()))
    out = tmp_path / "o.json"
    r = run_cli("grow2d", str(src), str(svg), "--frames", "3", "--out", str(out), "--interpolation", "spline", "--spacing", "0.2")
    assert r.returncode == 0, r.stderr
    assert len(json.loads(out.read_text())["frames"]) == 3


def test_grow2d_repairs_crossing_contours_with_a_warning(tmp_path, inputs):
    src, _ = inputs
    crossing = tmp_path / "crossing.json"
    crossing.write_text(json.dumps({"contours": [rect(0, 0, 4, 4).tolist(), rect(2, 2, 6, 6).tolist()]}))
    out = tmp_path / "o.json"
    r = run_cli("grow2d", str(src), str(crossing), "--frames", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "warning: target contours 0 and 1 cross or touch: target is filled by the nonzero rule" in r.stderr
    assert abs(mesh_area(json.loads(out.read_text())["frames"][-1]) - 28) < 1e-9  # the union


@pytest.mark.parametrize("make, message, method", [
    (lambda p: p.write_text("{not json"), "invalid JSON", "harmonic"),
    (lambda p: p.write_text('{"pts": []}'), 'no "points" key', "harmonic"),
    (lambda p: p.write_text("1 2 3\n"), "expected 'x y'", "harmonic"),
    (lambda p: p.write_text(json.dumps({"contours": [[[0, 0], [1, 1], [2, 2]]]})), "contour 0 has zero area", "harmonic"),
    (lambda p: p.write_text(json.dumps([[10, 10], [11, 10], [11, 11]])), "do not overlap", "perimeter"),
    (lambda p: p.write_text(json.dumps([[0, 0], [2, 2], [2, 0], [0, 2]])), "not simple", "perimeter"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, inputs, make, message, method):
    src, _ = inputs
    bad = tmp_path / "bad.txt"
    make(bad)
    r = run_cli("grow2d", str(src), str(bad), "--method", method, "--out", str(tmp_path / "o.json"))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], r.stderr
    assert not (tmp_path / "o.json").exists()


def test_missing_file_and_bad_frames(tmp_path, inputs):
    src, tgt = inputs
    r = run_cli("grow2d", str(src), str(tmp_path / "nope.json"), "--out", str(tmp_path / "o.json"))
    assert r.returncode == 2 and "no such file" in r.stderr
    r = run_cli("grow2d", str(src), str(tgt), "--frames", "1", "--out", str(tmp_path / "o.json"))
    assert r.returncode == 2 and "--frames must be at least 2" in r.stderr


def test_help_lists_grow2d():
    r = run_cli("--help")
    assert r.returncode == 0 and "grow2d" in r.stdout


def test_grow3d_writes_obj_frames_and_a_manifest(tmp_path):
    from coremorph.testing import primitives
    from coremorph.io.meshes import write_obj

    a, b = primitives.uv_sphere(1.0, rings=10, segments=20), primitives.uv_sphere(0.8, center=(1.0, 0, 0), rings=10, segments=20)
    write_obj(str(tmp_path / "a.obj"), *a)
    write_obj(str(tmp_path / "b.obj"), *b)
    out = tmp_path / "frames"
    r = run_cli("grow3d", str(tmp_path / "a.obj"), str(tmp_path / "b.obj"), "--frames", "4", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "grow3d: 100%" in r.stderr
    assert sorted(p.name for p in out.iterdir()) == [f"frame_{k:04d}.obj" for k in range(4)] + ["morph.json"]
    doc = json.loads((out / "morph.json").read_text())
    # harmonic growth, the default: A, B, and the growth between
    assert [p["visible"] for p in doc["pieces"]] == [[0.0, 1e-6], [1.0 - 1e-6, 1.0], [1e-6, 1.0 - 1e-6]]
    first = np.array([list(map(float, l.split()[1:])) for l in (out / "frame_0000.obj").read_text().splitlines() if l.startswith("v ")])
    assert len(first) >= len(a[0])


def test_grow3d_bad_mesh_exits_2_with_one_line(tmp_path, shared_data):
    r = run_cli("grow3d", os.path.join(shared_data, "meshes", "head.off"), os.path.join(shared_data, "meshes", "eight.off"),
                "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "not closed" in lines[0], r.stderr


def _write_face(tmp_path, name, f):
    from coremorph.io.face_files import write_face_file

    path = tmp_path / f"{name}.obj"
    write_face_file(str(path), f)
    return path


def test_composite_writes_mesh_texture_and_remeshed_faces(tmp_path):
    from coremorph.faces import synthetic
    from coremorph.io.textured_obj import read_textured_obj

    paths = [_write_face(tmp_path, f"face{k}", synthetic.face(k)) for k in range(3)]
    out = tmp_path / "out"
    r = run_cli("composite", *map(str, paths), "--out", str(out), "--weights", "1,1,2")
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in out.iterdir())
    assert {"composite.obj", "composite.mtl", "composite.png", "remeshed_00.obj", "remeshed_02.obj"} <= set(names)
    comp = read_textured_obj(str(out / "composite.obj"))
    assert comp["image"].shape == (256, 256, 3) and comp["corner_uvs"].shape == (len(comp["triangles"]), 3, 2)


def test_composite_bad_input_exits_2_with_one_line(tmp_path):
    from coremorph.faces import synthetic

    good = _write_face(tmp_path, "good", synthetic.face(1))
    lonely = _write_face(tmp_path, "lonely", synthetic.face(2))
    (tmp_path / "lonely.landmarks.json").write_text('{"landmarks": {"nose_tip": [0, 0, 1], "nose_tip": [0, 0, 2]}}')
    for args, message in (
        ([str(good)], "at least 2 faces"),
        ([str(good), str(lonely)], "duplicate landmark name 'nose_tip'"),
    ):
        r = run_cli("composite", *args, "--out", str(tmp_path / "o"))
        assert r.returncode == 2
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and message in lines[0], r.stderr
    (tmp_path / "lonely.landmarks.json").write_text("{corrupt")
    r = run_cli("composite", str(good), str(lonely), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "corrupt landmark JSON" in r.stderr


def test_facespace_pca_traits_and_symmetrize(tmp_path):
    from coremorph.faces import synthetic

    paths = [_write_face(tmp_path, f"f{k}", synthetic.face(k)) for k in range(5)]
    out = tmp_path / "fs"
    r = run_cli("facespace", "pca", *map(str, paths), "--components", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "PC1:" in r.stderr and (out / "pc02_minus3sd.obj").exists()
    doc = json.loads((out / "pca.json").read_text())
    assert len(doc["explained_variance_ratio"]) == 2
    scores = tmp_path / "s.csv"
    scores.write_text("face,warmth\n" + "".join(f"f{k},{k}\n" for k in range(5)))
    r = run_cli("facespace", "traits", *map(str, paths), "--scores", str(scores), "--k", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "traits.json").read_text())["warmth"] == {"high": ["f4", "f3"], "low": ["f0", "f1"]}
    assert (out / "warmth_high.png").exists()
    r = run_cli("facespace", "symmetrize", *map(str, paths), "--out", str(out))
    assert r.returncode == 0 and (out / "composite_symmetric.obj").exists()
    r = run_cli("facespace", "pca", *map(str, paths), "--components", "5", "--out", str(out))
    assert r.returncode == 2 and "allow 1 to 4" in r.stderr
    scores.write_text("face,warmth\nstranger,1\n")
    r = run_cli("facespace", "traits", *map(str, paths), "--scores", str(scores), "--out", str(out))
    assert r.returncode == 2 and "unknown face 'stranger'" in r.stderr


def test_composite_streams_on_local_workers_and_skips_a_corrupt_face(tmp_path):
    from coremorph.faces import synthetic
    from coremorph.io.textured_obj import read_textured_obj

    paths = [_write_face(tmp_path, f"face{k}", synthetic.face(k)) for k in range(4)]
    r = run_cli("composite", *map(str, paths), "--out", str(tmp_path / "whole"))
    assert r.returncode == 0, r.stderr
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nf 1 2 3\n")
    r = run_cli("composite", *map(str, paths), str(broken), "--workers", "2", "--out", str(tmp_path / "streamed"))
    assert r.returncode == 0, r.stderr
    assert "skipped broken:" in r.stderr and "composite of 4 faces" in r.stderr
    assert not any(p.name.startswith("remeshed") for p in (tmp_path / "streamed").iterdir())
    whole = read_textured_obj(str(tmp_path / "whole" / "composite.obj"))
    streamed = read_textured_obj(str(tmp_path / "streamed" / "composite.obj"))
    assert np.abs(whole["vertices"] - streamed["vertices"]).max() < 1e-6
    assert np.abs(whole["image"].astype(int) - streamed["image"]).max() <= 1
    r = run_cli("composite", *map(str, paths), str(broken), "--stream", "--strict", "--out", str(tmp_path / "s"))
    assert r.returncode == 2 and "broken" in r.stderr
    r = run_cli("composite", *map(str, paths[:2]), "--stream", "--keep-remeshed", "--out", str(tmp_path / "k"))
    assert r.returncode == 0 and (tmp_path / "k" / "remeshed_01.obj").exists()


def test_facespace_streams_pca_and_trait_groups_in_one_pass(tmp_path):
    from coremorph.faces import synthetic
    from coremorph.io.textured_obj import read_textured_obj

    paths = [_write_face(tmp_path, f"f{k}", synthetic.face(k)) for k in range(5)]
    scores = tmp_path / "s.csv"
    scores.write_text("face,warmth\n" + "".join(f"f{k},{k}\n" for k in range(5)))
    for mode, extra in (("whole", []), ("streamed", ["--stream"])):
        out = tmp_path / mode
        r = run_cli("facespace", "pca", *map(str, paths), "--components", "3", "--out", str(out), *extra)
        assert r.returncode == 0, r.stderr
        r = run_cli("facespace", "traits", *map(str, paths), "--scores", str(scores), "--k", "2", "--out", str(out), *extra)
        assert r.returncode == 0, r.stderr
    pca = [json.loads((tmp_path / m / "pca.json").read_text()) for m in ("whole", "streamed")]
    assert np.allclose(pca[0]["explained_variance_ratio"], pca[1]["explained_variance_ratio"], atol=1e-6)
    for name in ("warmth_high", "warmth_low"):
        a, b = (read_textured_obj(str(tmp_path / m / f"{name}.obj")) for m in ("whole", "streamed"))
        assert np.abs(a["vertices"] - b["vertices"]).max() < 1e-6
        assert np.abs(a["image"].astype(int) - b["image"]).max() <= 1
    # A face that fails is skipped, and the groups say so.
    (tmp_path / "f4.obj").write_text("v 0 0 0\n")
    r = run_cli("facespace", "traits", *map(str, paths), "--scores", str(scores), "--k", "2", "--out",
                str(tmp_path / "skipped"), "--stream")
    assert r.returncode == 0 and "skipped f4:" in r.stderr, r.stderr
    assert json.loads((tmp_path / "skipped" / "traits.json").read_text())["warmth"] == {"high": ["f3"], "low": ["f0", "f1"]}
