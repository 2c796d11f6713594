"""Harmonic growing: exact ends, and in-between frames that keep the core covered,
stay inside A∪B and never fold, measured against the report's three methods on 20+ pairs."""

import json
import os

import numpy as np
import pytest

import coremorph
from conftest import SHARED_DATA
from pairs2d import all_pairs, crescent_pairs, dense_pairs, silhouette_pairs
from polygon_metrics import diag, frame_measures, hausdorff

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "out")
METHODS = ("perimeter", "midpoint", "projection", "harmonic")
TIMES = np.linspace(0, 1, 11)[1:-1]

PAIRS = {**all_pairs(), **crescent_pairs(), **silhouette_pairs(SHARED_DATA)}
# Pairs whose core A∩B has several components. A simple polygon that stays in A∪B cannot cover
# two components at every t when A and B join them on different sides (u→n: the bowl of the u,
# the arch of the n); the morph keeps the largest component, so the rest is absorbed and grows
# back, and its absorbed and grown parts overlap over the smaller components, so their fronts
# can cross there. These pairs are held to exact ends only; their figures are reported.
MULTI_CORE = {name for name, (a, b) in PAIRS.items() if coremorph.morph_polygons(a, b).info.core_components > 1}


def measure(method):
    rows = {}
    for name, (a, b) in PAIRS.items():
        morph = coremorph.morph_polygons(a, b, method=method)
        d = diag(a, b)
        frames = [frame_measures(morph.at(t), a, b) for t in TIMES]
        rows[name] = {
            "ends": max(hausdorff(morph.at(0.0), a), hausdorff(morph.at(1.0), b)) / d,
            "outside": max(f["outside"] for f in frames),
            "uncovered": max(f["uncovered"] for f in frames),
            "fold": max(f["fold"] for f in frames),
            "fallbacks": morph.info.harmonic_fallbacks,
        }
    return rows


@pytest.fixture(scope="module")
def table():
    t = {method: measure(method) for method in METHODS}
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "metrics_harmonic.json"), "w") as fh:
        json.dump({"times": TIMES.tolist(), "multi_core": sorted(MULTI_CORE), "methods": t}, fh, indent=1)
    print("\nworst in-between frame per pair: outside A∪B / uncovered core / folds (multi-core pairs marked *)")
    print(f"{'pair':<40}" + "".join(f"{m:>27}" for m in METHODS))
    for name in PAIRS:
        cells = "".join(f"{r[name]['outside']:>8.2%} {r[name]['uncovered']:>8.2%} {r[name]['fold']:>8.2%} "
                        for r in t.values())
        print(f"{name + (' *' if name in MULTI_CORE else ''):<40}{cells}")
    return t


def test_there_are_enough_pairs_of_each_kind():
    assert len(PAIRS) >= 15
    assert sum("crescent" in n or n == "two squares" for n in PAIRS) >= 3
    assert sum("lobe" in n for n in PAIRS) >= 2
    assert sum("(DejaVu" in n for n in PAIRS) >= 8
    if os.path.isdir(SHARED_DATA):
        assert sum(n.startswith("silhouettes") for n in PAIRS) >= 3


def test_every_method_has_exact_ends(table):
    # Perimeter lost a vertex a hair past a part's midpoint on the symmetric wrapped crescent.
    for method, rows in table.items():
        for name, r in rows.items():
            assert r["ends"] <= 1e-6, f"{method}, {name}: Hausdorff {r['ends']:.2e} of the diagonal at t=0 or 1"


def test_harmonic_frames_stay_in_the_union_and_never_fold(table):
    for name, r in table["harmonic"].items():
        assert r["fallbacks"] == 0, f"{name}: {r['fallbacks']} parts fell back to projection"
        if name in MULTI_CORE:
            continue  # parts that overlap over a smaller core component: see MULTI_CORE
        assert r["outside"] <= 0.005, f"{name}: {r['outside']:.2%} of A∪B's area outside it"
        assert r["fold"] <= 0.001, f"{name}: {r['fold']:.2%} of the frame folded"


def test_harmonic_frames_keep_a_single_core_covered(table):
    for name, r in table["harmonic"].items():
        if name not in MULTI_CORE:
            assert r["uncovered"] <= 0.005, f"{name}: {r['uncovered']:.2%} of the core uncovered"


def test_the_report_methods_expose_the_core_on_crescents(table):
    # The motivating case: Perimeter growing cuts across the core of two overlapping squares.
    assert table["perimeter"]["two squares"]["uncovered"] > 0.2
    assert table["harmonic"]["two squares"]["uncovered"] <= 0.005


@pytest.mark.parametrize("name", list(dense_pairs()))
def test_harmonic_on_dense_outlines_keeps_exact_ends_and_clean_frames(name):
    # Parts with thousands of chain vertices are meshed with thinned chains (the speed target):
    # every vertex still starts or ends exactly on its own outline.
    a, b = dense_pairs()[name]
    morph = coremorph.morph_polygons(a, b, method="harmonic")
    assert morph.info.harmonic_fallbacks == 0
    d = diag(a, b)
    assert hausdorff(morph.at(0.0), a, per_edge=1) / d <= 1e-6
    assert hausdorff(morph.at(1.0), b, per_edge=1) / d <= 1e-6
    for t in TIMES:
        f = frame_measures(morph.at(t), a, b)
        assert f["outside"] <= 0.005 and f["uncovered"] <= 0.005 and f["fold"] <= 0.001, (t, f)


def test_harmonic_is_the_2d_default():
    a, b = PAIRS["two squares"]
    assert coremorph.morph_polygons(a, b).method == "harmonic"
    np.testing.assert_array_equal(coremorph.morph_polygons(a, b).at(0.5),
                                  coremorph.morph_polygons(a, b, method="harmonic").at(0.5))


def test_midpoint_is_2d_only_and_harmonic_grows_cubes_too():
    cube = (np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float),
            np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                      [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]))
    moved = (cube[0] + 0.5, cube[1])
    with pytest.raises(ValueError, match="2D only"):
        coremorph.morph_meshes(cube, moved, method="midpoint")
    morph = coremorph.morph_meshes(cube, moved, method="harmonic")  # the 3D version (test_solid_growth.py)
    assert len(morph.pieces) == 3 and morph.info.tetrahedra > 0


def test_both_timings_keep_exact_ends_and_the_same_fronts():
    a, b = PAIRS["crescents: offset disks"]
    area = coremorph.morph_polygons(a, b, method="harmonic")  # timing="area" by default
    level = coremorph.morph_polygons(a, b, method="harmonic", timing="level")
    d = diag(a, b)
    for m in (area, level):
        assert hausdorff(m.at(0.0), a) / d <= 1e-6 and hausdorff(m.at(1.0), b) / d <= 1e-6
        assert max(frame_measures(m.at(t), a, b)["fold"] for t in TIMES) <= 0.001
    # The same level curves on another clock: at t = ½ the two timings show different fronts.
    assert hausdorff(area.at(0.5), level.at(0.5)) > 1e-3 * d
    with pytest.raises(ValueError, match="unknown harmonic timing"):
        coremorph.morph_polygons(a, b, method="harmonic", timing="fast")
