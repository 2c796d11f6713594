"""Scans with holes: faces punched the way scanners leave them (eyes, nostrils, hairline, a
notch at the edge), with black texture where the surface is missing."""

import numpy as np
import pytest

from coremorph.faces import composite as faces
from coremorph.faces.stream import composite_stream

from coremorph.faces import synthetic

SEEDS = range(7)  # face 0 clean (the reference), face k with the first k scan holes


def size_of(v):
    return float(np.linalg.norm(v.max(0) - v.min(0)))


@pytest.fixture(scope="module")
def pair():
    clean = [synthetic.face(s, subdivisions=3) for s in SEEDS]
    holed = [synthetic.scan(s, holes=s, noise=0.01 * (s % 2), subdivisions=3) for s in SEEDS]
    noisy_clean = [synthetic.scan(s, holes=0, noise=0.01 * (s % 2), subdivisions=3) for s in SEEDS]
    return faces.composite(noisy_clean), faces.composite(holed), holed


def test_punched_scans_average_like_the_whole_ones(pair):
    whole, punched, holed = pair
    size = size_of(whole.vertices)
    err = np.linalg.norm(punched.vertices - whole.vertices, axis=1) / size
    in_some_hole = punched.coverage < 1 - 1e-9
    assert in_some_hole.sum() > 100  # the holes are real: hundreds of supermesh vertices
    assert err[~in_some_hole].max() <= 0.01
    assert err[in_some_hole].max() <= 0.03
    # the texture: black where the scans have holes, yet the composite keeps its colour
    assert np.abs(punched.texture.astype(float) - whole.texture.astype(float)).mean() <= 3
    # the share of each face that fell into holes is reported: none for the clean reference
    assert punched.in_holes[0] == 0 and np.all(punched.in_holes[1:] > 0.02)
    assert punched.in_holes[5] > punched.in_holes[1]


def test_a_face_shows_the_composite_colour_in_its_holes(pair):
    _, punched, holed = pair
    # where face 2 has no surface its warped texture is not the scanner's black
    fill = punched.warped_textures[2][..., :3].astype(float)
    dark = (fill.mean(axis=2) < 40).mean()
    assert dark < 0.01


def test_nothing_shows_through_a_hole(pair):
    """A hole with a surface behind it (an eye socket, the inside of a nostril): the vertices
    in the hole are filled from its rim, not taken from what lies behind."""
    face = synthetic.face(3, subdivisions=3)
    holed = synthetic.punch_holes(face, [((-2.8, 2.8), 1.2)])
    v, tri = face["vertices"], face["triangles"]
    centre = v[tri].mean(axis=1)[:, :2] - face["landmarks"]["nose_tip"][:2]
    gone = np.hypot(centre[:, 0] + 2.8, centre[:, 1] - 2.8) < 1.2
    back = v.copy()
    back[:, 2] -= 3.0  # 3 cm behind the face
    n = len(holed["vertices"])
    behind = {**holed, "vertices": np.vstack([holed["vertices"], back]),
              "triangles": np.vstack([holed["triangles"], tri[gone] + n]),
              "uvs": np.vstack([holed["uvs"], face["uvs"]])}
    others = [synthetic.face(s, subdivisions=3) for s in (0, 1)]
    with_back = faces.composite(others + [behind], texture=False)
    clean = faces.composite(others + [face], texture=False)
    size = size_of(clean.vertices)
    err = np.linalg.norm(with_back.remeshed[2] - clean.remeshed[2], axis=1) / size
    assert with_back.in_holes[2] > 0.01
    assert err.max() <= 0.03  # the back surface lies 3 cm (≈ 17 % of the size) behind


def test_a_reference_with_holes_keeps_them_and_says_what_no_face_covers():
    inputs = [synthetic.scan(s, holes=2, subdivisions=3) for s in range(3)]
    r = faces.composite(inputs)
    assert len(r.triangles) == len(inputs[0]["triangles"])  # its topology: holes included
    assert r.in_holes.max() > 0 and r.coverage.min() >= 0
    assert np.isfinite(r.vertices).all()


def test_a_stream_of_scans_with_holes_gives_the_in_process_composite(pair):
    _, punched, holed = pair
    streamed = composite_stream(holed, keep=["remeshed", "warped_textures"], groups={"odd": [1, 3, 5]})
    np.testing.assert_allclose(streamed.vertices, punched.vertices, atol=1e-9 * size_of(punched.vertices))
    np.testing.assert_allclose(streamed.in_holes, punched.in_holes)
    np.testing.assert_allclose(streamed.coverage, punched.coverage, atol=1e-12)
    assert np.abs(streamed.texture.astype(int) - punched.texture.astype(int)).max() <= 1
    for a, b in zip(streamed.warped_textures, punched.warped_textures):
        assert np.abs(a.astype(int) - b.astype(int)).max() <= 1
    # a group of holed faces weighs its texels by coverage too: no black where its faces have holes
    shape, tex = streamed.groups["odd"]
    assert (tex[..., :3].astype(float).mean(axis=2) < 40).mean() < 0.01
