"""Harmonic growth in 3D: a closed surface between the core and A∪B in every frame, exact ends,
even volume (or pace), on primitives, marching-cubes blobs and CGAL's sample meshes."""

import os

import numpy as np
import pytest

import coremorph
from coremorph.testing import measure

import solids3d as S
import surface_looks as looks

TIMES = np.linspace(0.1, 0.9, 5)


def _pairs():
    built = S.built_pairs()
    pairs = {k: built[k] for k in ("sphere → sphere with horn", "cylinder through cone", "offset tori",
                                   "nested spheres", "blob → blob (metaballs, marching cubes)")}
    if os.path.exists(S.CGAL_DATA):  # Debian's libcgal-demo, which scripts/setup.sh installs
        pairs["ball → hand (CGAL hand.off)"] = S.hand_pair()
    return pairs


@pytest.fixture(scope="module", params=list(_pairs()))
def grown(request):
    a, b = _pairs()[request.param]
    return request.param, a, b, coremorph.morph_meshes(a, b, method="harmonic")


def test_every_frame_is_closed_and_between_core_and_union(grown):
    name, a, b, morph = grown
    diag = measure.bbox_diagonal(a, b)
    core = S.core_samples(a, b, 300)
    # The growth's own first and last frames too, where the exact inputs hand over.
    last = 1 - 1e-6 - 1e-9
    for t in [1e-6 + 1e-9, *TIMES, last]:
        fig = S.frame_figures(morph, a, b, t, core, diag)
        # The frames hold the core exactly (their faces are the inputs' own wherever they touch
        # it): no sample may fall outside, where the closed-growth bar allowed 0.5 %.
        assert fig["uncovered core"] == 0, (name, t, fig["uncovered core"])
        assert fig["outside"] == 0, (name, t, fig["outside"])
        assert fig["crossing"] <= 0.001, (name, t, fig["crossing"])
        assert fig["open edges"] == 0, (name, t, fig["open edges"])
        v, f = fig["vertices"], fig["faces"]
        winding_far = measure.winding_numbers(v, f, np.array([[10 * diag, 0, 0]]))
        assert abs(winding_far[0]) < 1e-6


def test_ends_are_the_inputs_and_the_growth_sits_between(grown):
    name, a, b, morph = grown
    assert [p.visible[0] for p in morph.pieces] == [0.0, 1.0 - 1e-6, 1e-6]
    assert [p.visible[1] for p in morph.pieces] == [1e-6, 1.0, 1.0 - 1e-6]
    first = morph.surface_at(0.0)
    last = morph.surface_at(1.0)
    diag = measure.bbox_diagonal(a, b)
    assert measure.hausdorff(first, a, 3000) <= 1e-6 * diag
    assert measure.hausdorff(last, b, 3000) <= 1e-6 * diag
    # The growth itself starts as A and ends as B, triangle for triangle: nothing pops when the
    # exact inputs hand over.
    growth = morph.pieces[2]
    for t, mesh in ((0.0, a), (1.0, b)):
        assert measure.hausdorff(S.shown_surface(growth, t), mesh, 3000) <= 1e-12 * diag, (name, t)
    assert morph.info.tetrahedra > 100


def test_even_volume_timing(grown):
    """With area timing the shown volume moves evenly from vol(A) to vol(B): core + (1 − t)|A∖B| + t|B∖A|."""
    name, a, b, _ = grown
    morph = coremorph.morph_meshes(a, b, method="harmonic", timing="area")
    growth = morph.pieces[2]
    f = growth.faces.astype(np.int64)
    start, end = S.shown_volume(growth.at(0.0), f), S.shown_volume(growth.at(1.0), f)
    mid = [S.shown_volume(growth.at(t), f) for t in TIMES]
    # the parts' volumes |A∖B| + |B∖A|, by sampling the bounding box
    rng = np.random.default_rng(1)
    pts = np.vstack([a[0], b[0]])
    lo, hi = pts.min(0), pts.max(0)
    q = lo + (hi - lo) * rng.random((20000, 3))
    in_a, in_b = measure.points_inside(a, q), measure.points_inside(b, q)
    parts = np.mean(in_a != in_b) * np.prod(hi - lo)
    for t, vol in zip(TIMES, mid):
        want = (1 - t) * start + t * end
        # The tables are exact at their knots and cubic between: well within a percent, against
        # a Monte-Carlo estimate of the parts' volume (20,000 samples: a few percent).
        assert abs(vol - want) <= 0.05 * parts, (name, t, vol, want, parts)
    assert abs(start - S.shown_volume(*a)) <= 1e-9 * S.shown_volume(*a)
    assert abs(end - S.shown_volume(*b)) <= 1e-9 * S.shown_volume(*b)


def test_even_pace_timing_moves_no_front_far_in_a_step(grown):
    """The default timing: no frame step of 1 % moves the surface by more than 1.2 % of the
    diagonal (each part's front at no more than 1.11 times an even pace, and no front's way
    longer than 0.75 diagonals here). The worst is ball → hand's first step: 0.80 % built on
    Debian 12 (CGAL 5.5, GCC 12) and on Debian 13 (CGAL 6.0, GCC 14). The bytes are the same
    in every run on one system, so this cannot flip by chance."""
    name, a, b, morph = grown
    diag = measure.bbox_diagonal(a, b)
    for t in (1e-6, 0.25, 0.5, 0.75, 0.99 - 1e-6):
        step = measure.hausdorff(S.shown_surface(morph.pieces[2], t), S.shown_surface(morph.pieces[2], t + 0.01), 3000)
        assert step <= 0.012 * diag, (name, t, step / diag)


def test_level_timing_moves_the_front_with_t():
    a, b = _pairs()["sphere → sphere with horn"]
    morph = coremorph.morph_meshes(a, b, method="harmonic", timing="level")
    growth = morph.pieces[2]
    f = growth.faces.astype(np.int64)
    vols = [S.shown_volume(growth.at(t), f) for t in np.linspace(0.05, 0.95, 10)]
    assert np.all(np.diff(vols) > 0)  # B∖A grows, nothing of A is lost (A ⊂ B here)


def test_frames_are_nested():
    """S(t1) ⊆ S(t2) for t1 < t2 where only B grows (A ⊂ B): points inside once stay inside."""
    a, b = _pairs()["nested spheres"]
    morph = coremorph.morph_meshes(a, b, method="harmonic")
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1, 1, (1500, 3))
    inside_before = np.zeros(len(pts), bool)
    for t in np.linspace(0.05, 0.95, 7):
        v, f = morph.surface_at(t)
        inside = measure.winding_numbers(v, f, pts) > 0.5
        assert not np.any(inside_before & ~inside)
        inside_before = inside


def test_bad_options_are_refused():
    a, b = _pairs()["offset tori"]
    with pytest.raises(ValueError, match="cell_size"):
        coremorph.morph_meshes(a, b, method="harmonic", cell_size=0)
    with pytest.raises(ValueError, match="timing"):
        coremorph.morph_meshes(a, b, method="harmonic", timing="fast")
    with pytest.raises(ValueError, match="overlap"):
        coremorph.morph_meshes(a, (b[0] + 10.0, b[1]), method="harmonic")


def test_overlap_and_parts_are_read_off_the_corefined_pair():
    """The corefined surfaces say whether the solids share volume and what grows; the very same
    mesh twice is refused."""
    from coremorph.testing import primitives as P

    ball = P.uv_sphere(0.5)
    with pytest.raises(ValueError, match="same shape"):
        coremorph.morph_meshes(ball, ball, method="harmonic")
    with pytest.raises(ValueError, match="do not overlap"):  # boxes overlap, the balls do not
        coremorph.morph_meshes(ball, P.uv_sphere(0.5, center=(0.9, 0.9, 0)), method="harmonic")
    info = coremorph.morph_meshes(*_pairs()["nested spheres"], method="harmonic").info
    assert info.contained and (info.absorbed_parts, info.grown_parts) == (0, 1)
    info = coremorph.morph_meshes(*_pairs()["offset tori"], method="harmonic").info
    assert not info.contained and info.absorbed_parts >= 1 and info.grown_parts >= 1


def test_a_skin_at_one_distance_from_the_core_holds_the_clock_no_longer_than_its_frames_move():
    """Ball → five-fingered blob: the ball lies inside the blob's palm, whose skin has no chain
    and lies at nearly one distance from the ball, so the palm's cap reaches all of it at a
    grazing angle. The clock follows the level surface's move through the part, so the fingers
    grow from the first half on, and the frame at t = ½ shows at least 0.8 times the blended
    area. Counted at the skin's own front speed, which is huge there while the frame hardly
    moves, the palm took the first half: 0.74 times the blend at ½, and only 42 % of the frame
    at ¼ was the inputs' own surface (85 % now)."""
    a, b = S.built_pairs()["ball → five-fingered blob (metaballs)"]
    morph = coremorph.morph_meshes(a, b, method="harmonic")
    diag = measure.bbox_diagonal(a, b)
    assert looks.area(*looks.frame(morph, 0.5)) >= 0.8 * 0.5 * (looks.area(*a) + looks.area(*b))
    assert looks.on_input_share(*looks.frame(morph, 0.25), a, b, 1e-4 * diag) >= 0.5


def test_touching_edges_and_needles_of_corefinement_are_meshed():
    """Box → torus: the torus runs through the box's vertical edges, where corefinement leaves
    points within 1e-16 of each other and needle faces, which TetGen refuses (or crashed on)
    until they are welded. Every frame is closed, and no part is seeded."""
    a, b = S.built_pairs()["box → torus"]
    morph = coremorph.morph_meshes(a, b, method="harmonic")
    assert morph.info.seeded_parts == 0
    growth = morph.pieces[2]
    for t in (0.1, 0.5, 0.9):
        assert S.open_edges(growth.at(t), growth.faces) == 0, t


def test_a_shell_apart_from_the_rest_is_grown_too():
    """A is two balls, one far from B: that one (an island of A∖B) shrinks to a seed and is in
    every frame until it has gone."""
    from coremorph.testing import primitives as P

    near, far = P.uv_sphere(0.5), P.uv_sphere(0.5, center=(3, 0, 0))
    a = (np.vstack([near[0], far[0]]), np.vstack([near[1], far[1] + len(near[0])]))
    b = P.uv_sphere(0.6, center=(0.3, 0, 0))
    morph = coremorph.morph_meshes(a, b, method="harmonic")
    growth = morph.pieces[2]
    f = growth.faces.astype(np.int64)
    start = S.shown_volume(growth.at(0.0), f)
    assert abs(start - S.shown_volume(*a)) <= 1e-9 * S.shown_volume(*a)
    assert morph.info.seeded_parts >= 1
    v = growth.at(0.5)
    shown = np.unique(f[S._area(v, f) > 0])
    assert v[shown][:, 0].max() > 2.5  # half of the far ball is still there
