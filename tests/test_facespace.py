"""Face space: PCA, regions, traits, caricature and symmetry on built-in faces."""

import numpy as np
import pytest

from coremorph import DEFAULT_TEMPLATE
from coremorph.faces import composite as faces

from coremorph.faces import space as facespace

from coremorph.faces import synthetic


@pytest.fixture(scope="module")
def result():
    inputs = [synthetic.face(s, strength=1.5, subdivisions=2) for s in range(8)]
    return faces.composite(inputs, names=[f"F{s}" for s in range(8)])


def size_of(v):
    return float(np.linalg.norm(v.max(0) - v.min(0)))


def test_all_components_reconstruct_every_training_face(result):
    space = facespace.shape_space(result)
    assert space.components.shape == (7, result.remeshed[0].size)
    for face in result.remeshed:
        back = space.reconstruct(space.project(face)).reshape(-1, 3)
        assert np.abs(back - face).max() <= 1e-6 * size_of(face)


def test_explained_variance_decreases_and_sums_to_one(result):
    for space in (facespace.shape_space(result), facespace.texture_space(result, size=64)):
        assert np.all(np.diff(space.explained) <= 1e-12)
        assert space.explained.sum() == pytest.approx(1.0, abs=1e-9)
        assert np.all(space.stddev >= 0)


def test_too_many_components_are_refused(result):
    with pytest.raises(ValueError, match="allow 1 to 7"):
        facespace.shape_space(result, components=8)


def test_trait_slider_ends_are_the_group_composites(result):
    scores = {"warmth": {f"F{s}": float(s % 5 + 0.1 * s) for s in range(8)}}
    high, low = facespace.trait_groups(scores["warmth"], result.names, k=3)
    assert len(high) == len(low) == 3 and not set(high) & set(low)
    for value, group in ((1.0, high), (-1.0, low)):
        shape, tex = facespace.trait_blend(result, high, low, value)
        g_shape, g_tex = facespace.group_composite(result, group)
        assert np.abs(shape - g_shape).max() <= 1e-6 * size_of(shape)
        assert np.abs(tex.astype(int) - g_tex.astype(int)).max() <= 1
    shape, _ = facespace.trait_blend(result, high, low, 0.0)
    np.testing.assert_allclose(shape, result.vertices, atol=1e-12)


def test_regions_are_zero_outside_and_blend_smoothly():
    # a dense face (45k vertices): the border falloff spans many edges
    inputs = [synthetic.face(s, strength=1.5, subdivisions=10) for s in range(3)]
    r = faces.composite(inputs, texture=False)
    weights = facespace.region_weights(r, falloff=1.0)  # about 35 of this mesh's longest edges
    assert set(weights) == {"eyes", "nose", "mouth", "rest"}
    edges = np.concatenate([r.triangles[:, [0, 1]], r.triangles[:, [1, 2]], r.triangles[:, [2, 0]]])
    displacement = np.tile([0.0, 0.0, 1.0], (len(r.vertices), 1))  # isolates what the mask adds
    features = np.sum([weights[n] for n in ("eyes", "nose", "mouth")], axis=0)
    np.testing.assert_allclose(weights["rest"], 1 - features, atol=1e-12)  # rest: what the features leave
    np.testing.assert_allclose(np.sum(list(weights.values()), axis=0), 1.0, atol=1e-12)  # a partition of unity
    assert ((weights["eyes"] > 0) & (weights["nose"] > 0)).any()  # borders do overlap, and share
    for name in ("eyes", "nose", "mouth"):
        w = weights[name]
        others = np.max([weights[n] for n in weights if n != name], axis=0)
        assert 0 < (w > others).mean() < 1, name  # each region leads somewhere, not everywhere
        masked = w[:, None] * displacement
        assert np.all(masked[w == 0] == 0)
        # the jump the mask adds between neighbours: |Δw| times the displacement there
        added = np.abs(w[edges[:, 0]] - w[edges[:, 1]]) * np.linalg.norm(displacement[edges[:, 0]], axis=1)
        assert added.max() <= 0.05 * np.linalg.norm(masked, axis=1).max(), name


def test_symmetrize_is_mirror_symmetric_on_a_symmetric_supermesh():
    inputs = [synthetic.face(s, strength=1.5) for s in range(4)]
    template = synthetic.face(99, strength=0.0, vary_uvs=False)  # the canonical face: symmetric
    r = faces.composite(inputs, supermesh=template, texture=False)
    idx, w, exact = facespace.mirror_map(r)
    assert exact
    for shape in (r.vertices, r.remeshed[1]):
        sym, plane = facespace.symmetrize(r, shape, return_plane=True)
        assert np.abs(facespace.reflect(sym, plane)[idx[:, 0]] - sym).max() <= 1e-6 * size_of(sym)
        assert np.abs(sym - shape).max() > 1e-3  # it did change the face


def test_caricature_extrapolates(result):
    face = result.remeshed[2]
    np.testing.assert_allclose(facespace.caricature(result, face, 1.0), face)
    np.testing.assert_allclose(facespace.caricature(result, face, 0.0), result.vertices)
    far = facespace.caricature(result, face, 2.0)
    np.testing.assert_allclose(far - result.vertices, 2 * (face - result.vertices))


def test_score_tables_and_groups_are_checked(tmp_path, result):
    names = result.names
    csv = tmp_path / "s.csv"
    csv.write_text("face,warmth\n" + "\n".join(f"F{s},{s}" for s in range(8)) + "\n")
    assert facespace.read_scores(str(csv), names)["warmth"]["F3"] == 3.0
    for text, message in (
        ("face,warmth\nNobody,1\n", "unknown face 'Nobody'"),
        ("face,warmth,calm\nF0,1\n", "has no 'calm' score"),
        ("face,warmth\nF0,high\n", "is not a number"),
    ):
        csv.write_text(text)
        with pytest.raises(ValueError, match=message):
            facespace.read_scores(str(csv), names)
    scores = {n: float(i) for i, n in enumerate(names)}
    with pytest.raises(ValueError, match="larger than the number"):
        facespace.trait_groups(scores, names, k=9)
    with pytest.raises(ValueError, match="at least 2 faces"):
        facespace.trait_groups(scores, names, k=1)


def test_mirror_plane_needs_left_right_pairs():
    with pytest.raises(ValueError, match="cannot be estimated"):
        facespace.mirror_plane({"eye_l_outer": np.zeros(3), "eye_r_outer": np.zeros(3), "nose_tip": np.ones(3)},
                               DEFAULT_TEMPLATE.mirror_pairs)


def test_warped_textures_and_groups_live_in_the_composite_uv_space_with_a_supermesh():
    # With its own supermesh, each face's warped texture must be in the supermesh's layout,
    # as the composite texture is: their mean is the texture, and a group of one is that face.
    inputs = [synthetic.face(s, strength=1.5) for s in range(3)]
    template = synthetic.face(99, strength=0.0, vary_uvs=False)
    r = faces.composite(inputs, supermesh=template)
    mean = np.mean([t[..., :3].astype(float) for t in r.warped_textures], axis=0)
    assert np.abs(mean - r.texture[..., :3]).mean() < 0.5  # tens of levels in the reference layout
    _, tex = facespace.group_composite(r, [1])
    np.testing.assert_array_equal(tex, r.warped_textures[1][..., :3])


def test_uv_fields_interpolate_vertex_values_and_leave_the_outside_empty():
    from coremorph import _native

    tri = np.array([[0, 1, 2]])
    uvs = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]])
    values = np.array([[0.0, 1.0], [1.0, 1.0], [0.0, 3.0]])  # u, and 1 + 2v: linear on the triangle
    f = _native.vertex_field_in_uv(tri, uvs, values, width=16, height=8)
    assert f.shape == (8, 16, 2) and f.dtype == np.float32
    ys, xs = np.nonzero(~np.isnan(f[..., 0]))
    u, v = (xs + 0.5) / 16, 1 - (ys + 0.5) / 8  # texel centres, top row first
    assert np.all(u + v <= 1 + 1e-9) and len(xs) > 30
    np.testing.assert_allclose(f[ys, xs, 0], u, atol=1e-6)
    np.testing.assert_allclose(f[ys, xs, 1], 1 + 2 * v, atol=1e-6)
    assert np.isnan(f[0, 15, 0])  # the top-right corner lies outside
    with pytest.raises(ValueError, match="refers to vertex 3"):
        _native.vertex_field_in_uv(np.array([[0, 1, 3]]), uvs, values, width=16, height=8)
    with pytest.raises(ValueError, match="size"):
        _native.vertex_field_in_uv(tri, uvs, values, width=0, height=8)
    with pytest.raises(ValueError, match="not finite"):
        _native.vertex_field_in_uv(tri, np.full((1, 3, 2), np.nan), values, width=16, height=8)


@pytest.fixture(scope="module")
def textured():
    inputs = [synthetic.face(s, strength=1.5, subdivisions=3) for s in range(4)]
    return faces.composite(inputs, names=[f"F{s}" for s in range(4)])


def test_region_masks_follow_the_vertex_weights_and_sum_to_one_at_every_texel(textured):
    r = textured
    masks = facespace.region_masks(r)
    weights = facespace.region_weights(r)
    assert set(masks) == set(weights)
    h, w = r.texture.shape[:2]
    np.testing.assert_allclose(np.sum(list(masks.values()), axis=0), 1.0, atol=1e-5)
    # at each vertex's UV the mask is that vertex's weight (up to a texel of interpolation)
    corner = r.uvs.reshape(-1, 2)
    vid = r.triangles.reshape(-1)
    x = np.clip(np.rint(corner[:, 0] * w - 0.5), 0, w - 1).astype(int)
    y = np.clip(np.rint((1 - corner[:, 1]) * h - 0.5), 0, h - 1).astype(int)
    for name in masks:
        err = np.abs(masks[name][y, x] - weights[name][vid])
        assert np.median(err) < 0.02, name
    assert (masks["eyes"] > 0.99).any() and (masks["eyes"] == 0).any()


def test_region_blends_move_shape_and_texture_by_region_and_rebuild_a_face(textured):
    r = textured
    regions = list(facespace.region_weights(r))
    v, tex = facespace.region_blend(r, {"F2": {n: 1.0 for n in regions}})
    size = size_of(r.vertices)
    assert np.abs(v - r.remeshed[2]).max() <= 1e-9 * size  # every region at 1: the face itself
    assert np.abs(tex.astype(int) - r.warped_textures[2][..., :3].astype(int)).max() <= 1
    v, tex = facespace.region_blend(r, {2: {"nose": 1.0}})
    weights = facespace.region_weights(r)["nose"]
    masks = facespace.region_masks(r)["nose"]
    assert np.abs(v - r.vertices)[weights == 0].max() == 0
    assert np.abs(v - r.vertices)[weights > 0.5 * weights.max()].max() > 1e-3 * size  # shared where regions overlap
    diff = np.abs(tex.astype(int) - r.texture[..., :3].astype(int)).max(axis=2)
    assert diff[masks == 0].max() == 0  # no colour leaks out of the nose
    assert diff[masks > 0.5 * masks.max()].mean() > 1  # and the nose takes the face's colour
    with pytest.raises(ValueError, match="unknown region 'ears'"):
        facespace.region_blend(r, {2: {"ears": 1.0}})
    with pytest.raises(ValueError, match="no face named 'G1'"):
        facespace.region_blend(r, {"G1": {"nose": 1.0}})
