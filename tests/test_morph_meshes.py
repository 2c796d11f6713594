"""The 3D growth morph through the Python API: exact ends, in-between figures, bad input."""

import json
import os

import numpy as np
import pytest

import coremorph
from coremorph.testing import measure
from coremorph.testing import primitives
from pairs3d import built_pairs, shared_pair

METHODS = ("perimeter", "projection")
OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "out")


@pytest.fixture(scope="module")
def pairs(request):
    p = built_pairs()
    data = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "shared", "data")
    if os.path.isdir(data):
        p["blobby→eight"] = shared_pair(data)
    return p


PAIR_NAMES = sorted(built_pairs()) + ["blobby→eight"]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", PAIR_NAMES)
def test_frame_0_is_a_and_frame_1_is_b(pairs, name, method):
    if name not in pairs:
        pytest.skip("shared test data not found")
    a, b = pairs[name]
    morph = coremorph.morph_meshes(a, b, method=method)
    diag = measure.bbox_diagonal(a, b)
    assert measure.hausdorff(morph.surface_at(0.0), a, samples=8000) <= 1e-6 * diag
    assert measure.hausdorff(morph.surface_at(1.0), b, samples=8000) <= 1e-6 * diag


def test_in_between_figures_are_reported(pairs):
    rows = {}
    for method in METHODS:
        for name, (a, b) in sorted(pairs.items()):
            morph = coremorph.morph_meshes(a, b, method=method)
            tol = 0.005 * measure.bbox_diagonal(a, b)
            outside, crossings = [], []
            for t in (0.25, 0.5, 0.75):
                v, f = morph.surface_at(t)
                outside.append(measure.share_outside_union(v, a, b, tol))
                crossings.append(sum(measure.self_intersecting_pairs(p.at(t), p.faces) for p in morph.visible_pieces(t)))
            rows[f"{method} | {name}"] = {"max_share_outside": max(outside), "self_intersecting_pairs": crossings}
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "metrics_3d.json"), "w") as fh:
        json.dump(rows, fh, indent=1)
    print("\nmethod | pair                                   share > 0.5% outside A∪B   self-intersecting pairs at t=¼,½,¾")
    for key, r in rows.items():
        print(f"{key:<48} {r['max_share_outside']:>8.2%}   {r['self_intersecting_pairs']}")
    for r in rows.values():
        assert 0.0 <= r["max_share_outside"] <= 1.0


def test_pieces_swap_halfway_and_meet_at_the_chains():
    a, b = built_pairs()["sphere→sphere with horn"]
    morph = coremorph.morph_meshes(a, b, method="perimeter")
    assert [p.visible for p in morph.pieces] == [(0.0, 0.5), (0.5, 1.0)]
    assert [len(morph.visible_pieces(t)) for t in (0.0, 0.3, 0.5, 0.7, 1.0)] == [1, 1, 2, 1, 1]
    # at t=½ both pieces are collapsed: every moved vertex sits on a chain vertex of both
    chain = set(map(tuple, np.round(morph.pieces[0].at(0.5), 12))) & set(map(tuple, np.round(morph.pieces[1].at(0.5), 12)))
    assert len(chain) >= morph.info.chain_vertices * 0.9
    # the sphere part away from the horn is shared and never moves
    p0 = morph.pieces[0]
    still = np.all(p0.at(0.0) == p0.at(0.5), axis=1)
    assert still.mean() > 0.5


def test_topological_distance_is_signed_by_side():
    a, b = built_pairs()["cylinder through cone (two chains)"]
    morph = coremorph.morph_meshes(a, b, method="perimeter")
    d0 = morph.pieces[0].topological_distance
    assert d0.shape == (morph.pieces[0].vertex_count,)
    # the cylinder (radius 0.4) leaves the cone through its base (z=-1) and its side (z=0.2):
    # outside the cone it is C_out (> 0), inside it is C_in (< 0)
    v = morph.pieces[0].at(0.0)
    z = v[:, 2]
    assert (d0[(z > 0.5) | (z < -1.2)] > 0).all()
    assert (d0[(z > -0.8) & (z < 0.0)] < 0).all()
    assert (d0 == 0).sum() >= morph.info.chain_vertices
    # BFS: neighbours differ by at most one step on each side
    f = morph.pieces[0].faces
    for i, j in ((0, 1), (1, 2), (2, 0)):
        di, dj = d0[f[:, i]], d0[f[:, j]]
        same = np.sign(di) * np.sign(dj) > 0
        assert np.abs(di - dj)[same].max() <= 1


def test_progress_is_reported_and_callback_errors_propagate():
    a, b = built_pairs()["offset tori"]
    seen = []
    coremorph.morph_meshes(a, b, progress=seen.append)
    assert seen and all(0.0 <= f <= 1.0 for f in seen) and seen[-1] == 1.0
    assert seen == sorted(seen)

    def boom(f):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        coremorph.morph_meshes(a, b, progress=boom)


def test_cube_shuffled_is_repaired_and_the_repair_is_reported(shared_data):
    cube = coremorph.read_mesh(os.path.join(shared_data, "meshes", "cube-shuffled.off"))
    v, f = cube
    ball = primitives.uv_sphere(0.5 * np.ptp(v, axis=0).max(), center=v.max(0))
    morph = coremorph.morph_meshes(cube, ball)
    assert any("orientation" in r for r in morph.repairs)
    diag = measure.bbox_diagonal(cube, ball)
    assert measure.hausdorff(morph.surface_at(0.0), cube, samples=4000) <= 1e-6 * diag


@pytest.mark.parametrize("make", [primitives.box, primitives.uv_sphere, primitives.torus, primitives.cylinder,
                                  primitives.cone, primitives.sphere_with_horn])
def test_primitives_are_closed_and_face_outward(make):
    """What the demos and tests build from needs no repair: every edge is walked once each way."""
    from solids3d import open_edges

    v, f = make()
    assert open_edges(v, f) == 0
    assert primitives._signed_volume(v, f) > 0
    morph = coremorph.morph_meshes((v, f), primitives.uv_sphere(0.4, center=v[0]))
    assert not any("orientation" in r for r in morph.repairs), morph.repairs


def test_remeshing_to_an_edge_length():
    a, b = built_pairs()["offset tori"]
    morph = coremorph.morph_meshes(a, b, edge_length=0.08)
    v, f = morph.surface_at(0.0)
    e = np.linalg.norm(v[f[:, 0]] - v[f[:, 1]], axis=1)
    assert np.median(e) < 0.12
    assert measure.hausdorff((v, f), a, samples=4000) < 0.01 * measure.bbox_diagonal(a, b)


def _twin_boxes():
    v1, f1 = primitives.box()
    v2, f2 = primitives.box((0, 0, 0), (2, 2, 2))
    return np.vstack([v1, v2]), np.vstack([f1, f2 + len(v1)])


def _nonmanifold():
    v, f = primitives.box(divisions=1)
    fin = np.array([[0, 1, len(v)]])
    return np.vstack([v, [[5, 5, 5]]]), np.vstack([f, fin, fin[:, [1, 0, 2]]])


BALL = primitives.uv_sphere(1.0, rings=10, segments=20)


@pytest.mark.parametrize("source, message", [
    (lambda d: coremorph.read_mesh(os.path.join(d, "meshes", "head.off")), "source mesh is not closed"),
    (lambda d: _twin_boxes(), "source mesh self-intersects"),
    (lambda d: primitives.uv_sphere(1.0, center=(5, 0, 0)), "do not overlap"),
    (lambda d: _nonmanifold(), "not 2-manifold"),
    (lambda d: (BALL[0].copy(), np.vstack([BALL[1], [[0, 0, 1]]])), "degenerate face"),
    (lambda d: (np.where(np.arange(len(BALL[0]))[:, None] == 3, np.nan, BALL[0]), BALL[1]), "non-finite coordinate at vertex 3"),
    (lambda d: (np.zeros((0, 3)), np.zeros((0, 3), int)), "source mesh is empty"),
])
def test_bad_meshes_raise_clear_value_errors(shared_data, source, message):
    with pytest.raises(ValueError, match=message):
        coremorph.morph_meshes(source(shared_data), BALL)


@pytest.mark.parametrize("other", [
    primitives.box((1, -1, -1), (3, 1, 1)),       # touch along a face
    primitives.box((1, 1, -1), (3, 3, 1)),        # touch along an edge
])
def test_touching_meshes_are_refused(other):
    with pytest.raises(ValueError, match="zero volume|do not overlap"):
        coremorph.morph_meshes(primitives.box(), other)
    with pytest.raises(ValueError, match="do not overlap"):
        coremorph.morph_meshes(primitives.box(), primitives.box((1, 1, 1), (3, 3, 3)))  # a point


def test_wrong_shapes_and_options():
    with pytest.raises(ValueError, match="vertices must be an"):
        coremorph.morph_meshes((np.zeros((4, 2)), np.zeros((1, 3), int)), BALL)
    with pytest.raises(ValueError, match="integer vertex indices"):
        coremorph.morph_meshes((BALL[0], BALL[1].astype(float)), BALL)
    with pytest.raises(ValueError, match="refers to vertex"):
        coremorph.morph_meshes((BALL[0], BALL[1] + 1000), BALL)
    with pytest.raises(ValueError, match="midpoint growing is 2D only"):
        coremorph.morph_meshes(BALL, BALL, method="midpoint")
    with pytest.raises(ValueError, match="unknown 3D growth method"):
        coremorph.morph_meshes(BALL, BALL, method="bulge")
    with pytest.raises(ValueError, match="same shape"):
        coremorph.morph_meshes(BALL, BALL)


def test_inputs_are_not_modified():
    a, b = built_pairs()["offset tori"]
    copies = [x.copy() for x in (*a, *b)]
    coremorph.morph_meshes(a, b, edge_length=0.2)
    for x, y in zip((*a, *b), copies):
        np.testing.assert_array_equal(x, y)


def test_duplicate_vertices_are_welded_and_reported():
    v, f = primitives.box(divisions=2)
    soup_v = v[f].reshape(-1, 3)  # every triangle with its own three vertices, as in STL
    soup_f = np.arange(len(soup_v)).reshape(-1, 3)
    ball = primitives.uv_sphere(1.0, center=(1, 0, 0), rings=10, segments=20)
    m = coremorph.morph_meshes((soup_v, soup_f), ball)
    assert any("merged" in r and "duplicate vert" in r for r in m.repairs)
    d = measure.bbox_diagonal((v, f), ball)
    assert measure.hausdorff(m.surface_at(0.0), (v, f), samples=3000) <= 1e-6 * d


@pytest.mark.parametrize("scale", [1e-9, 1e9])
def test_extreme_coordinate_scales(scale):
    a = primitives.uv_sphere(1.0, rings=10, segments=20)
    b = primitives.uv_sphere(0.8, center=(0.9, 0.1, 0), rings=10, segments=20)
    a, b = (a[0] * scale, a[1]), (b[0] * scale, b[1])
    for method in ("perimeter", "projection"):
        m = coremorph.morph_meshes(a, b, method=method)
        d = measure.bbox_diagonal(a, b)
        assert measure.hausdorff(m.surface_at(0.0), a, samples=2000) <= 1e-6 * d
        assert measure.hausdorff(m.surface_at(1.0), b, samples=2000) <= 1e-6 * d


def test_every_piece_face_lies_in_the_input_face_it_names():
    a = primitives.uv_sphere(rings=10, segments=20)
    b = primitives.uv_sphere(center=(0.9, 0, 0.1), rings=10, segments=20)
    morph = coremorph.morph_meshes(a, b, method="perimeter")
    for piece, (v, f), t in zip(morph.pieces, (a, b), (0.0, 1.0)):
        src = piece.source_faces
        assert src.shape == (len(piece.faces),) and src.min() >= 0 and src.max() < len(f)
        assert len(piece.faces) > len(f)  # corefinement split faces, and each piece names its origin
        rest = piece.at(t)
        tri = v[f[src]]
        normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        for k in range(3):
            assert np.abs(((rest[piece.faces[:, k]] - tri[:, 0]) * normal).sum(1)).max() < 1e-9
    remeshed = coremorph.morph_meshes(a, b, edge_length=0.2, method="perimeter")
    assert all((p.source_faces == -1).all() for p in remeshed.pieces)
