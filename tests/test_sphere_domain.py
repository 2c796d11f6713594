"""Closed meshes through the sphere domain: the sphere map, genus checks, and composites of
whole heads (built-in closed heads, and CGAL's blobby from the shared data)."""

import os

import numpy as np
import pytest

from coremorph import _native, composite_stream

from coremorph.faces import composite as faces

from coremorph.testing import primitives

from coremorph.faces import synthetic

def shared_mesh(data_dir, name):
    return _native.read_mesh(os.path.join(data_dir, "meshes", name))


def size_of(v):
    return float(np.linalg.norm(np.ptp(v, axis=0)))


@pytest.mark.parametrize("mesh", ["head", "blobby", "horned head"])
def test_the_sphere_map_folds_nothing(mesh, shared_data):
    if mesh == "blobby":
        v, f = shared_mesh(shared_data, "blobby.off")
    elif mesh == "head":
        h = synthetic.head(3)
        v, f = h["vertices"], h["triangles"]
    else:  # a thin horn, 6 cm long and about 1 cm wide: where conformal maps squeeze hardest
        h = synthetic.head(3, moved=lambda p: p + np.exp(-((p - [0, 9.5, 2]) ** 2).sum(1) / 0.8)[:, None] * [0, 6.0, 0])
        v, f = h["vertices"], h["triangles"]
    m = _native.sphere_map((v, f))
    assert np.allclose(np.linalg.norm(m["points"], axis=1), 1.0)
    assert m["flipped"] == 0
    assert np.isfinite(m["worst_area_distortion"]) and m["worst_area_distortion"] < 6
    print(f"{mesh}: {len(v)} vertices, worst |ln area ratio| {m['worst_area_distortion']:.2f}, {m['iterations']} steps")


def test_only_closed_genus_zero_meshes_have_a_sphere_map(shared_data):
    v, f = shared_mesh(shared_data, "eight.off")
    with pytest.raises(ValueError, match="genus 2"):
        _native.sphere_map((v, f))
    torus = primitives.torus(1.0, 0.4)
    with pytest.raises(ValueError, match="genus 1"):
        _native.sphere_map(torus)
    v, f = shared_mesh(shared_data, "head.off")  # open at the neck
    with pytest.raises(ValueError, match="not closed"):
        _native.sphere_map((v, f))
    h = synthetic.head(0)
    two = (np.vstack([h["vertices"], h["vertices"] + 30]), np.vstack([h["triangles"], h["triangles"] + len(h["vertices"])]))
    with pytest.raises(ValueError, match="2 separate pieces"):
        _native.sphere_map(two)


def similar(h, scale, angle, shift):
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    move = lambda p: scale * np.asarray(p) @ rot.T + shift  # noqa: E731
    return {**h, "vertices": move(h["vertices"]), "landmarks": {k: move(p) for k, p in h["landmarks"].items()}}


def test_similar_closed_meshes_average_to_the_first():
    h = synthetic.head(2, texture_size=128)
    r = faces.composite([h, similar(h, 1.7, 0.6, [3, -2, 5]), similar(h, 0.5, -1.1, [0, 9, 0])])
    assert r.sphere_flipped == [0, 0, 0]
    assert np.abs(r.vertices - h["vertices"]).max() <= 1e-6 * size_of(h["vertices"])
    # the texture, in the head's own layout, is the head's texture where its UVs reach
    assert np.abs(r.texture.astype(int) - h["image"].astype(int))[8:-8].mean() < 1.0


def mover(shift, centre, width=3.0):
    return lambda v: v + np.exp(-((v - np.asarray(centre)) ** 2).sum(1) / (2 * width ** 2))[:, None] * np.asarray(shift)


def test_heads_with_moved_features_put_the_landmarks_at_their_mean():
    moves = [None, mover([0.8, 0, 0], [3.5, 2.5, 8]), mover([0, 0.9, 0.2], [0, -3.5, 8.5]), mover([-0.6, -0.5, 0.3], [0, 0, 10])]
    heads = [synthetic.head(0, strength=0.0, moved=m, subdivisions=5) for m in moves]
    r = faces.composite(heads, texture=False)
    names = list(r.landmarks)
    mean = r.aligned_landmarks.mean(axis=0)
    iod = np.linalg.norm(mean[names.index("eye_r_outer")] - mean[names.index("eye_l_outer")])
    err = np.linalg.norm(np.array([r.landmarks[n] for n in names]) - mean, axis=1) / iod
    assert err.max() <= 0.01
    # and each remeshed head lies on its input's surface (aligned to the reference's frame)
    for i, head in enumerate(heads):
        sim = _native.similarity(np.array(list(head["landmarks"].values())), r.aligned_landmarks[i])
        moved = head["vertices"] @ sim[:, :3].T + sim[:, 3]
        gap = np.linalg.norm(_native.closest_points((moved, head["triangles"]), r.remeshed[i]) - r.remeshed[i], axis=1)
        assert gap.max() <= 1e-6 * size_of(moved)
    assert np.all(r.coverage == 1) and np.all(r.placed == 1)


def test_blobby_and_its_deformations_average_smoothly(shared_data):
    v, f = shared_mesh(shared_data, "blobby.off")
    picks = [0, 300, 700, 1100, 1500, 1900]
    names = [f"m{k}" for k in range(len(picks))]

    def deformed(seed):
        d = synthetic._bumps(v, np.random.default_rng(seed), 4, 0.03, 0.3)
        w = v + d
        return {"vertices": w, "triangles": f, "landmarks": {k: w[i] for k, i in zip(names, picks)}}

    from coremorph.faces.templates import FaceTemplate

    template = FaceTemplate(tuple(names), (("m0", "m1"), ("m2", "m3"), ("m4", "m5")))
    inputs = [deformed(s) for s in range(3)]
    r = faces.composite(inputs, template=template, texture=False)
    size = size_of(v)
    aligned = []
    for i, x in enumerate(inputs):
        sim = _native.similarity(np.array([x["landmarks"][n] for n in names]), r.aligned_landmarks[i])
        aligned.append(x["vertices"] @ sim[:, :3].T + sim[:, 3])
        gap = np.linalg.norm(_native.closest_points((aligned[i], f), r.remeshed[i]) - r.remeshed[i], axis=1)
        assert gap.max() <= 1e-9 * size  # every remeshed vertex lies on its input
    # One connectivity, so the true average is known. The sphere correspondence slides where
    # the map squeezes blobby's lobes; the composite's surface stays on the average's.
    truth = np.mean(aligned, axis=0)
    gap = np.linalg.norm(_native.closest_points((truth, f), r.vertices) - r.vertices, axis=1) / size
    assert np.median(gap) <= 0.005 and gap.max() <= 0.05


def test_closed_and_open_faces_do_not_mix_and_closed_ones_do_not_stream():
    head, face = synthetic.head(0), synthetic.face(1)
    with pytest.raises(ValueError, match="open while the reference is closed"):
        faces.composite([head, face])
    with pytest.raises(ValueError, match="does not stream"):
        composite_stream([head, synthetic.head(1)])


def hausdorff(vertices, triangles, other_vertices, other_triangles):
    """Symmetric, over the vertices of each side, as a share of the other's diagonal."""
    d1 = np.linalg.norm(_native.closest_points((other_vertices, other_triangles), vertices) - vertices, axis=1).max()
    d2 = np.linalg.norm(_native.closest_points((vertices, triangles), other_vertices) - other_vertices, axis=1).max()
    return max(d1, d2) / size_of(other_vertices)


@pytest.mark.parametrize("landmarks", [None, False])
def test_a_correspondence_morph_of_two_heads_ends_on_each(landmarks):
    import coremorph

    a = synthetic.head(0, subdivisions=4)
    b = synthetic.head(5, subdivisions=5, strength=2.0)  # other features, four times the vertices
    if landmarks is False:  # and turned and moved: the principal axes must find it
        c, s = np.cos(1.2), np.sin(1.2)
        b = {**b, "vertices": b["vertices"] @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [5, 0, 0]}
    m = coremorph.morph_similar(a, b, landmarks=landmarks)
    assert m.by_landmarks == (landmarks is None) and m.flipped == 0
    assert np.array_equal(m.at(0.0), a["vertices"])  # key 0 is A exactly
    assert hausdorff(m.vertices, m.triangles, b["vertices"], b["triangles"]) <= (0.005 if landmarks is None else 0.008)
    assert _native.self_intersecting_pairs((m.at(0.5), m.triangles)) == 0


def test_blobby_morphs_onto_a_deformed_copy(shared_data):
    import coremorph

    v, f = shared_mesh(shared_data, "blobby.off")
    w = v + synthetic._bumps(v, np.random.default_rng(4), 4, 0.03, 0.3)
    m = coremorph.morph_similar((v, f), (w, f), landmarks=False)
    assert m.flipped == 0
    # 0.57 %: the correspondence slides where the map squeezes blobby's lobes (see README)
    assert hausdorff(m.vertices, m.triangles, w, f) <= 0.01
    assert _native.self_intersecting_pairs((m.at(0.5), f)) == 0


def test_correspondence_morph_inputs_are_checked():
    import coremorph

    h = synthetic.head(0, subdivisions=2)
    with pytest.raises(ValueError, match="genus 1"):
        coremorph.morph_similar(h, primitives.torus(8.0, 3.0), landmarks=False)
    with pytest.raises(ValueError, match="3 on A but 2 on B"):
        coremorph.morph_similar(h, h, landmarks=(np.zeros((3, 3)), np.zeros((2, 3))))
    with pytest.raises(ValueError, match="share 0 landmark names"):
        coremorph.morph_similar(h, {**h, "landmarks": {"x": (0, 0, 0)}})


def test_the_cli_averages_closed_heads(tmp_path):
    import json
    import subprocess
    import sys

    from coremorph.io.face_files import write_face_file

    paths = []
    for k in range(3):
        paths.append(str(tmp_path / f"head{k}.obj"))
        write_face_file(paths[-1], synthetic.head(k, subdivisions=3))
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, PYTHONPATH=os.environ.get("COREMORPH_ADDON_DIR", os.path.join(root, "addon")))
    r = subprocess.run([sys.executable, "-m", "coremorph", "composite", *paths, "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    report = json.loads((tmp_path / "out" / "composite.report.json").read_text())
    assert [f["sphere_flipped"] for f in report["faces"]] == [0, 0, 0]
    assert (tmp_path / "out" / "composite.png").is_file()
