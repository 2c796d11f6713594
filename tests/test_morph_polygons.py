"""The 2D growth morph through the Python API: exact ends, containment, sampling, errors."""

import json
import os

import numpy as np
import pytest

import coremorph
from pairs2d import all_pairs, disk, rect
from polygon_metrics import diag, frame_areas, hausdorff, point_to_polygon_distance, self_intersects

METHODS = ("perimeter", "midpoint", "projection")
PAIRS = all_pairs()
OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "out")


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("interpolation", ["linear", "spline"])
@pytest.mark.parametrize("name", sorted(PAIRS))
def test_frames_at_0_and_1_are_source_and_target(name, method, interpolation):
    a, b = PAIRS[name]
    morph = coremorph.morph_polygons(a, b, method=method, interpolation=interpolation)
    d = diag(a, b)
    assert hausdorff(morph.at(0.0), a) <= 1e-6 * d
    assert hausdorff(morph.at(1.0), b) <= 1e-6 * d
    # and in the reverse direction, which swaps absorbed and grown parts
    back = coremorph.morph_polygons(b, a, method=method, interpolation=interpolation)
    assert hausdorff(back.at(0.0), b) <= 1e-6 * d
    assert hausdorff(back.at(1.0), a) <= 1e-6 * d


def _inside_or_on(points, poly, tol):
    from coremorph.growth.outline import point_in_polygon

    on = point_to_polygon_distance(points, poly) <= tol
    return np.array([o or point_in_polygon(p, poly) for p, o in zip(points, on)])


def _crosses_interior(frame, region, tol):
    """True if some frame edge passes through the interior of `region` (sampled on edges)."""
    from coremorph.growth.outline import point_in_polygon

    a, b = frame, np.roll(frame, -1, axis=0)
    for u in np.linspace(0.05, 0.95, 19):
        pts = a + u * (b - a)
        far = point_to_polygon_distance(pts, region) > tol
        if any(f and point_in_polygon(p, region) for p, f in zip(pts, far)):
            return True
    return False


CONVEX_PART_CASES = {
    # (A, B, A∪B, C): every part is convex
    "bar grows out of square": (rect(0, 0, 4, 4), np.array([[0, 0], [4, 0], [4, 1], [9, 1], [9, 3], [4, 3], [4, 4], [0, 4]], float),
                                np.array([[0, 0], [4, 0], [4, 1], [9, 1], [9, 3], [4, 3], [4, 4], [0, 4]], float), rect(0, 0, 4, 4)),
    "crossing bars": (rect(-3, -1, 3, 1), rect(-1, -3, 1, 3),
                      np.array([[-3, -1], [-1, -1], [-1, -3], [1, -3], [1, -1], [3, -1], [3, 1], [1, 1], [1, 3], [-1, 3], [-1, 1], [-3, 1]], float),
                      rect(-1, -1, 1, 1)),
}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", sorted(CONVEX_PART_CASES))
def test_convex_parts_keep_the_core_and_stay_inside_the_union(case, method):
    a, b, union, core = CONVEX_PART_CASES[case]
    morph = coremorph.morph_polygons(a, b, method=method)
    tol = 1e-9 * diag(a, b)
    from coremorph.growth.outline import point_in_polygon

    for t in np.linspace(0, 1, 41):
        frame = morph.at(t)
        assert _inside_or_on(frame, union, tol).all(), f"t={t}: a vertex leaves A∪B"
        assert not _crosses_interior(frame, core, tol), f"t={t}: an edge cuts into the core"
        centre = core.mean(axis=0)
        winding_inside = point_in_polygon(centre, frame)
        assert winding_inside, f"t={t}: the core's centre is not covered"


def test_in_between_frame_measurements_are_reported():
    """Per method: share of self-intersecting frames, worst area outside A∪B, worst uncovered core."""
    rows = {}
    for method in METHODS:
        n_frames = n_bad = 0
        worst_out = worst_uncovered = 0.0
        for name, (a, b) in PAIRS.items():
            morph = coremorph.morph_polygons(a, b, method=method)
            for t in np.linspace(0, 1, 11)[1:-1]:
                frame = morph.at(t)
                n_frames += 1
                n_bad += self_intersects(frame)
                out_frac, uncovered = frame_areas(frame, a, b, res=160)
                worst_out = max(worst_out, out_frac)
                worst_uncovered = max(worst_uncovered, uncovered)
        rows[method] = {
            "frames": n_frames,
            "self_intersecting_fraction": n_bad / n_frames,
            "max_area_outside_union": worst_out,
            "max_uncovered_core": worst_uncovered,
        }
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "metrics_2d.json"), "w") as fh:
        json.dump({"pairs": sorted(PAIRS), "methods": rows}, fh, indent=2)
    print("\nmethod      frames  self-intersecting  max outside A∪B  max uncovered C")
    for method, r in rows.items():
        print(f"{method:<11} {r['frames']:>6}  {r['self_intersecting_fraction']:>17.1%}  "
              f"{r['max_area_outside_union']:>15.2%}  {r['max_uncovered_core']:>15.2%}")
    for r in rows.values():
        assert 0.0 <= r["self_intersecting_fraction"] <= 1.0
        assert r["max_area_outside_union"] < 0.5 and r["max_uncovered_core"] <= 1.0


def test_info_describes_the_decomposition():
    pairs = PAIRS
    typed = coremorph.morph_polygons(*pairs["crossing bars"]).info
    assert (typed.absorbed_parts, typed.grown_parts) == (2, 2) and typed["grown_parts"] == 2
    assert repr(typed).startswith("PolygonMorphInfo(core_components=1, ")
    with pytest.raises(KeyError):
        typed["no_such_field"]
    info = typed.as_dict()
    reasons = info.pop("harmonic_fallback_reasons")
    assert info == {"core_components": 1, "absorbed_parts": 2, "grown_parts": 2, "contained": False,
                    "harmonic_fallbacks": 0}
    assert set(reasons) == {"degenerate", "sliver", "tiny_feature", "chains_cross", "refinement_cap",
                            "boundary_lost", "solver", "streamline"}
    assert sum(reasons.values()) == 0
    assert coremorph.morph_polygons(*pairs["U→bar (two cores)"]).info.core_components == 2
    assert coremorph.morph_polygons(*pairs["nested squares"]).info.contained


def test_sample_matches_at_and_has_the_right_shape():
    a, b = PAIRS["disk→star"]
    morph = coremorph.morph_polygons(a, b, method="midpoint")
    times = np.linspace(0, 1, 7)
    frames = morph.sample(times)
    assert frames.shape == (7, morph.vertex_count, 2) and frames.dtype == np.float64
    for t, f in zip(times, frames):
        np.testing.assert_array_equal(morph.at(t), f)
    np.testing.assert_array_equal(morph.at(-1.0), morph.at(0.0))  # clamped
    np.testing.assert_array_equal(morph.at(2.0), morph.at(1.0))


def test_paths_run_from_frame_0_to_frame_1_at_constant_speed():
    a, b = PAIRS["square→square+bar"]
    morph = coremorph.morph_polygons(a, b, method="perimeter")
    off, pts = morph.paths
    assert off.shape == (morph.vertex_count + 1,) and off[0] == 0 and off[-1] == len(pts)
    f0, f1, fh = morph.at(0), morph.at(1), morph.at(0.3)
    for k in range(morph.vertex_count):
        path = pts[off[k]:off[k + 1]]
        np.testing.assert_array_equal(path[0], f0[k])
        np.testing.assert_array_equal(path[-1], f1[k])
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        total = seg.sum()
        if total == 0:
            continue
        # position at t = 0.3 lies at 30 % of the path's length
        cum = np.r_[0, np.cumsum(seg)]
        s = 0.3 * total
        i = min(np.searchsorted(cum, s, side="right") - 1, len(seg) - 1)
        expected = path[i] + (s - cum[i]) / max(seg[i], 1e-300) * (path[i + 1] - path[i])
        np.testing.assert_allclose(fh[k], expected, atol=1e-9)


def test_spacing_resamples_every_edge():
    a, b = PAIRS["crossing bars"]
    morph = coremorph.morph_polygons(a, b, spacing=0.25)
    for t in (0.0, 1.0):
        f = morph.at(t)
        edges = np.linalg.norm(np.roll(f, -1, axis=0) - f, axis=1)
        assert edges.max() <= 0.25 + 1e-9
    assert hausdorff(morph.at(0), a) < 1e-9 and hausdorff(morph.at(1), b) < 1e-9


def test_inputs_are_not_modified():
    a, b = PAIRS["disk→star"]
    a0, b0 = a.copy(), b.copy()
    coremorph.morph_polygons(a, b, spacing=0.1)
    np.testing.assert_array_equal(a, a0)
    np.testing.assert_array_equal(b, b0)


@pytest.mark.parametrize("source, target, message", [
    (rect(0, 0, 1, 1), rect(3, 3, 4, 4), "source and target do not overlap"),
    (rect(0, 0, 1, 1), rect(1, 0, 2, 1), "source and target do not overlap"),
    (rect(0, 0, 1, 1), rect(1, 1, 2, 2), "source and target do not overlap"),
    (np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float), rect(0, 0, 1, 1), "source polygon is not simple"),
    (rect(0, 0, 1, 1), np.array([[0, 0], [1, 0], [0, 0], [1, 0]], float), "target polygon has fewer than 3 distinct vertices"),
    (np.array([[0, 0], [np.nan, 0], [0, 1]]), rect(0, 0, 1, 1), "non-finite"),
    (np.array([[0, 0], [np.inf, 0], [0, 1]]), rect(0, 0, 1, 1), "non-finite"),
    (rect(0, 0, 1, 1), np.array([[0, 0], [1, 1], [2, 2]], float), "zero area"),
    (rect(0, 0, 1, 1), rect(0, 0, 1, 1)[::-1], "same shape"),
    (np.zeros((4, 3)), rect(0, 0, 1, 1), r"source must be an \(N, 2\) array"),
    ("not numbers", rect(0, 0, 1, 1), "source must be an"),
])
def test_bad_input_raises_a_clear_value_error(source, target, message):
    with pytest.raises(ValueError, match=message):
        coremorph.morph_polygons(source, target)


def test_bad_options_raise_value_errors():
    a, b = rect(0, 0, 2, 2), rect(1, 1, 3, 3)
    with pytest.raises(ValueError, match="unknown growth method"):
        coremorph.morph_polygons(a, b, method="harmonic?")
    with pytest.raises(ValueError, match="unknown interpolation"):
        coremorph.morph_polygons(a, b, interpolation="cubic")
    with pytest.raises(ValueError, match="spacing must be a positive number"):
        coremorph.morph_polygons(a, b, spacing=0)
    with pytest.raises(ValueError, match="times must be finite"):
        coremorph.morph_polygons(a, b).sample([0.5, np.nan])


def test_large_polygons_are_handled():
    a = disk(10000)
    b = disk(10000, 1.0, (0.7, 0.1))
    morph = coremorph.morph_polygons(a, b, method="perimeter")
    assert morph.vertex_count >= 10000
    f0, f1 = morph.at(0), morph.at(1)
    rng = np.random.default_rng(0)
    for frame, poly in ((f0, a), (f1, b)):  # a random subset of vertices, both ways
        pick = rng.choice(len(frame), 400, replace=False)
        assert point_to_polygon_distance(frame[pick], poly).max() < 1e-9
        pick = rng.choice(len(poly), 400, replace=False)
        assert point_to_polygon_distance(poly[pick], frame).max() < 1e-9
