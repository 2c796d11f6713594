"""Face composites on faces with known ground truth (derived from the canonical face)."""

import json
import os

import numpy as np
import pytest

from coremorph import DEFAULT_TEMPLATE, FaceTemplate, _native

from coremorph.faces import composite as faces

from coremorph.faces import synthetic

TEMPLATE = DEFAULT_TEMPLATE


def size_of(v):
    return float(np.linalg.norm(v.max(0) - v.min(0)))


def base_face(subdivisions=2):
    return synthetic.face(0, strength=0.0, subdivisions=subdivisions, vary_uvs=False)


def displaced(base, field):
    out = dict(base)
    out["vertices"] = base["vertices"] + field
    idx = {n: i for n, i in synthetic.LANDMARK_VERTICES.items()}
    out["landmarks"] = {n: out["vertices"][i] for n, i in idx.items()}
    return out


def smooth_field(v, seed, amplitude):
    """A smooth depth displacement (along the landmarks' view direction) that vanishes at the
    landmarks, so that alignment and warping leave the faces in place and the expected
    composite is known exactly: base + mean field."""
    rng = np.random.default_rng(seed)
    lm = v[list(synthetic.LANDMARK_VERTICES.values())]
    _, _, vt = np.linalg.svd(lm - lm.mean(0))
    n = vt[-1] * np.sign(vt[-1][2])
    s = size_of(v)
    k = rng.normal(size=3) * 3 / s
    wave = np.sin(v @ k + rng.uniform(0, 2 * np.pi))
    fade = np.prod([1 - np.exp(-((v - p) ** 2).sum(1) / (0.04 * s) ** 2) for p in lm], axis=0)
    return (amplitude * s * wave * fade)[:, None] * n


def test_identical_faces_give_that_face():
    f = synthetic.face(3)
    r = faces.composite([f, f, f, f])
    assert np.abs(r.vertices - f["vertices"]).max() <= 1e-9 * size_of(f["vertices"])
    assert np.abs(r.texture.astype(int) - f["image"].astype(int)).max() <= 1


def test_known_displacements_average_to_the_mean_displacement():
    base = base_face()
    fields = [smooth_field(base["vertices"], s, 0.02) for s in range(5)]
    inputs = [displaced(base, d) for d in fields]
    r = faces.composite(inputs, texture=False)
    expected = base["vertices"] + np.mean(fields, axis=0)
    err = np.linalg.norm(r.vertices - expected, axis=1)
    assert err.max() <= 0.01 * size_of(base["vertices"]), err.max()


def random_similarity(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q * rng.uniform(0.2, 10.0), rng.normal(size=3) * 50


def test_rotated_scaled_and_shifted_scans_give_the_same_composite():
    inputs = [synthetic.face(s, subdivisions=2) for s in range(4)]
    plain = faces.composite(inputs, texture=False)
    rng = np.random.default_rng(7)
    moved = [inputs[0]]
    for f in inputs[1:]:
        m, t = random_similarity(rng)
        g = dict(f)
        g["vertices"] = f["vertices"] @ m.T + t
        g["landmarks"] = {n: p @ m.T + t for n, p in f["landmarks"].items()}
        moved.append(g)
    r = faces.composite(moved, texture=False)
    assert np.abs(r.vertices - plain.vertices).max() <= 1e-3 * size_of(plain.vertices)


def test_composite_landmarks_sit_at_the_mean_of_the_aligned_landmarks():
    inputs = [synthetic.face(s, subdivisions=2) for s in range(5)]
    r = faces.composite(inputs, texture=False)
    mean = r.aligned_landmarks.mean(axis=0)
    got = np.array([r.landmarks[n] for n in TEMPLATE.landmarks])
    iod = np.linalg.norm(mean[TEMPLATE.landmarks.index("eye_l_outer")] - mean[TEMPLATE.landmarks.index("eye_r_outer")])
    assert np.linalg.norm(got - mean, axis=1).max() <= 0.01 * iod


def landmark_pixels(face_dict):
    """Pixel positions (x, y) of the landmark vertices, through the face's UVs."""
    h, w = face_dict["image"].shape[:2]
    uv = np.array([face_dict["uvs"][synthetic.LANDMARK_VERTICES[n]] for n in TEMPLATE.landmarks])
    return np.c_[uv[:, 0] * w - 0.5, (1 - uv[:, 1]) * h - 0.5]


def test_warped_feature_points_land_on_the_reference_within_a_pixel():
    inputs = [synthetic.face(s, texture_size=512) for s in range(3)]
    for f in inputs:  # one bright dot per landmark, on a black image
        img = np.zeros_like(f["image"])
        yy, xx = np.mgrid[0:512, 0:512]
        for k, (x, y) in enumerate(landmark_pixels(f)):
            img[..., 0] = np.maximum(img[..., 0], (255 * np.exp(-((xx - x) ** 2 + (yy - y) ** 2) / 4.0)).astype(np.uint8))
        f["image"] = img
    r = faces.composite(inputs)
    ref_px = landmark_pixels(inputs[0])
    for i in (1, 2):
        out = r.warped_textures[i][..., 0].astype(float)
        for x, y in ref_px:
            x0, y0 = int(round(x)), int(round(y))
            win = out[y0 - 6:y0 + 7, x0 - 6:x0 + 7]
            wy, wx = np.mgrid[y0 - 6:y0 + 7, x0 - 6:x0 + 7]
            cx, cy = (win * wx).sum() / win.sum(), (win * wy).sum() / win.sum()
            assert np.hypot(cx - x, cy - y) <= 1.0, (i, x, y, cx, cy)


def test_images_of_other_sizes_are_resampled_to_the_reference():
    import coremorph

    inputs = [synthetic.face(0, texture_size=256), synthetic.face(1, texture_size=512), synthetic.face(2, texture_size=128)]
    r = coremorph.composite(inputs)
    assert r.texture.shape == (256, 256, 3)
    assert all(t.shape == (256, 256, 3) for t in r.warped_textures)
    # the brows of every warped image sit where the reference's are: dark there in all of them
    brow = landmark_pixels(inputs[0])[TEMPLATE.landmarks.index("brow_l_inner")]
    x, y = int(round(brow[0])), int(round(brow[1]))
    for t in r.warped_textures:
        assert t[y - 2:y + 3, x - 2:x + 3].mean() < 0.75 * t.mean()


def test_weights_and_a_template_supermesh():
    inputs = [synthetic.face(s, subdivisions=2) for s in range(3)]
    r = faces.composite(inputs, weights=[1, 0, 0], texture=False)
    np.testing.assert_allclose(r.vertices, inputs[0]["vertices"], atol=1e-9)
    template_face = synthetic.face(9, strength=0.0, vary_uvs=False)  # the 468-vertex canonical face
    r2 = faces.composite(inputs, supermesh=template_face)
    assert r2.vertices.shape == template_face["vertices"].shape and r2.texture.shape == inputs[0]["image"].shape
    assert r2.texture.mean() > 50  # the texture was carried into the template's UV layout


@pytest.mark.parametrize("mutate, message", [
    (lambda f: {**f, "landmarks": {k: v for k, v in f["landmarks"].items() if k != "nose_tip"}}, "landmark 'nose_tip' is missing"),
    (lambda f: {**f, "landmarks": {**f["landmarks"], "nose_tip": f["landmarks"]["nose_tip"] + [0, 0, 9]}}, "from the surface"),
    (lambda f: {k: v for k, v in f.items() if k != "uvs"}, "has no UVs"),
    (lambda f: {k: v for k, v in f.items() if k != "image"}, "has no image"),
    (lambda f: {**f, "landmarks": {**f["landmarks"], "mouth_l": f["landmarks"]["mouth_r"]}}, "zero length"),
    (lambda f: {**f, "landmarks": {**f["landmarks"], "nose_tip": [1, 2]}}, "three finite numbers"),
])
def test_bad_faces_are_named(mutate, message):
    good = synthetic.face(1)
    with pytest.raises(ValueError, match=message):
        faces.composite([good, mutate(synthetic.face(2))])


def test_too_few_faces_and_bad_weights():
    f = synthetic.face(1)
    with pytest.raises(ValueError, match="at least 2 faces"):
        faces.composite([f])
    with pytest.raises(ValueError, match="weights"):
        faces.composite([f, f], weights=[1, -1])
    with pytest.raises(ValueError, match="reference"):
        faces.composite([f, f], reference=2)


def test_templates_from_json_are_checked():
    t = FaceTemplate.from_dict({"landmarks": ["a", "b", "c"], "segments": [["a", "b"]]})
    assert t.segment_indices() == [(0, 1)]
    with pytest.raises(ValueError, match="unknown landmark 'z'"):
        FaceTemplate.from_dict({"landmarks": ["a", "b"], "segments": [["a", "z"]]})
    with pytest.raises(ValueError, match="duplicate landmark name 'a'"):
        FaceTemplate.from_dict({"landmarks": ["a", "a"], "segments": [["a", "a"]]})
    with pytest.raises(ValueError, match="template must be"):
        FaceTemplate.from_dict({"points": []})


@pytest.mark.parametrize("source, target, message", [
    (np.zeros((4, 3)), np.zeros((3, 3)), "as many points"),
    (np.eye(2, 3), np.eye(2, 3), "at least 3 points"),
    ([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], np.eye(3), "not finite"),
])
def test_similarity_refuses_points_it_cannot_fit(source, target, message):
    with pytest.raises(ValueError, match=message):
        faces.similarity(source, target)


def test_the_texture_size_can_be_chosen():
    inputs = [synthetic.face(s, texture_size=256) for s in range(3)]
    small = faces.composite(inputs, texture_size=128)
    wide = faces.composite(inputs, texture_size=(320, 192))
    full = faces.composite(inputs)
    assert small.texture.shape == (128, 128, 3) and wide.texture.shape == (192, 320, 3)
    np.testing.assert_array_equal(small.vertices, full.vertices)  # the mesh does not depend on it
    # the same picture at half the size: close to the full-size composite downsampled
    half = full.texture.reshape(128, 2, 128, 2, 3).mean(axis=(1, 3))
    assert np.abs(small.texture.astype(float) - half).mean() < 4.0
    for bad in (8, 9000, (100, "x"), 12.5):
        with pytest.raises(ValueError, match="texture_size"):
            faces.composite(inputs, texture_size=bad)
