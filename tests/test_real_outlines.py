"""Harmonic growing on outlines made the way users make them (tests/real_outlines.py): traced
with OpenCV from rasterised and noisy pictures, jagged by hand, combs and tentacles, slivers,
and glyphs of Liberation and FreeFont. Every frame is measured as a picture: on a raster of
winding numbers under the nonzero rule, not with a polygon library (which loses the area of
rings that touch themselves)."""

import json
import os

import numpy as np
import pytest

import coremorph
from polygon_metrics import Raster, diag, near_edge_distance
from real_outlines import glyph_pairs, real_pairs

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "out")
TIMES = np.round(np.arange(0.05, 0.951, 0.05), 3)
RES = 320


def single_core_pairs():
    return {name: pair for name, pair in real_pairs().items()
            if coremorph.morph_polygons(*pair).info.core_components == 1}


PAIRS = single_core_pairs()


def end_error(frame, outline):
    """Two-sided: the frame's vertices on the outline, and the outline's vertices on the frame."""
    return max(near_edge_distance(frame, outline).max(), near_edge_distance(outline, frame).max())


def measure_pair(a, b):
    morph = coremorph.morph_polygons(a, b)
    raster = Raster(a, b, RES)
    frames = [raster.measures(f) for f in morph.sample(TIMES)]
    d = diag(a, b)
    return {
        "vertices": [len(a), len(b)],
        "ends": max(end_error(morph.at(0.0), a), end_error(morph.at(1.0), b)) / d,
        "fold": max(f["fold"] for f in frames),
        "uncovered": max(f["uncovered"] for f in frames),
        "outside": max(f["outside"] for f in frames),
        "fallbacks": morph.info.harmonic_fallbacks,
    }


@pytest.fixture(scope="module")
def table():
    rows = {name: measure_pair(*pair) for name, pair in PAIRS.items()}
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "metrics_real_outlines.json"), "w") as fh:
        json.dump({"times": TIMES.tolist(), "raster": RES, "pairs": rows}, fh, indent=1)
    print(f"\nworst in-between frame (t = 0.05 … 0.95) of harmonic growing, {RES}² raster, nonzero rule")
    print(f"{'pair':<42}{'|A|':>6}{'|B|':>6}{'folds':>9}{'uncovered':>11}{'outside':>9}{'ends':>10}")
    for name, r in rows.items():
        print(f"{name:<42}{r['vertices'][0]:>6}{r['vertices'][1]:>6}{r['fold']:>9.3%}{r['uncovered']:>11.3%}"
              f"{r['outside']:>9.3%}{r['ends']:>10.1e}")
    return rows


def test_the_corpus_is_big_and_made_like_real_data():
    assert len(PAIRS) >= 30
    made = [n for n in PAIRS if n.startswith(("traced", "jagged"))]
    assert len(made) >= len(PAIRS) / 2, made
    assert sum(n.startswith(("tentacles", "comb", "fingers")) or "comb" in n or "jellyfish" in n for n in PAIRS) >= 5
    assert sum("sliver" in n or "ellipses" in n for n in PAIRS) >= 2
    fonts = {n[n.index("(") + 1:-1] for n in PAIRS if "(" in n}
    assert {"LiberationSerif-Regular", "FreeSans", "LiberationSans-Regular", "FreeSerif"} <= fonts, fonts


def test_traced_outlines_are_jagged_pixel_outlines():
    # The traced pairs really are what OpenCV gives: hundreds of vertices on a pixel staircase.
    a, b = PAIRS["traced noisy: disk→star"]
    assert len(a) > 500 and len(b) > 500
    steps = np.abs(np.diff(a, axis=0))
    assert np.mean((steps.min(1) < 1e-12)) > 0.3  # mostly axis-aligned pixel steps


def test_every_in_between_frame_is_clean(table):
    bad = {n: r for n, r in table.items()
           if not (r["fold"] <= 0.001 and r["uncovered"] <= 0.005 and r["outside"] <= 0.005)}
    assert not bad, "frames over the bar (folds 0.1 %, uncovered core 0.5 %, outside A∪B 0.5 %): " + ", ".join(
        f"{n}: {r['fold']:.3%} / {r['uncovered']:.3%} / {r['outside']:.3%}" for n, r in bad.items())


def test_ends_are_exact(table):
    for name, r in table.items():
        assert r["ends"] <= 1e-6, f"{name}: ends off by {r['ends']:.2e} of the diagonal"


# Even Area timing, as shown: C → G in DejaVu Serif (whose bar popped in over the last frames)
# and glyph pairs of the other fonts.
TIMING_PAIRS = ("C→G (DejaVuSerif)", "C→G (LiberationSerif-Regular)", "C→G (FreeSans)", "L→E (FreeSans)",
                "r→n (LiberationSerif-Regular)", "r→n (FreeSans)", "f→t (LiberationSerif-Regular)")


def timing_pair(name):
    if name == "C→G (DejaVuSerif)":
        from pairs2d import glyph_pair

        return glyph_pair("C", "G", "DejaVuSerif")
    return glyph_pairs()[name]


def shown_shares(a, b, times, timing="area"):
    """(grown, absorbed): the share of B∖A shown and of A∖B still shown at each time."""
    morph = coremorph.morph_polygons(a, b, timing=timing)
    raster = Raster(a, b, res=400)
    grown_part, absorbed_part = raster.b & ~raster.a, raster.a & ~raster.b
    grown, absorbed = [], []
    for frame in morph.sample(times):
        covered = raster.winding(frame) != 0
        grown.append((covered & grown_part).sum() / grown_part.sum() if grown_part.any() else np.nan)
        absorbed.append((covered & absorbed_part).sum() / absorbed_part.sum() if absorbed_part.any() else np.nan)
    return np.array(grown), np.array(absorbed)


@pytest.mark.parametrize("name", TIMING_PAIRS)
def test_area_timing_is_even_as_shown(name):
    a, b = timing_pair(name)
    times = np.linspace(0.0, 1.0, 41)
    grown, absorbed = shown_shares(a, b, times)
    print(f"\n{name}: shown share of the grown parts at t = 0, 0.125, … 1:",
          " ".join(f"{g:.3f}" for g in grown[::5]))
    assert np.isfinite(grown).all(), f"{name}: no grown parts to time"
    np.testing.assert_array_less(np.abs(grown - times), 0.05 + 1e-12, err_msg=f"{name}: grown parts off their share t")
    if np.isfinite(absorbed).all():  # (L inside E: nothing is absorbed)
        np.testing.assert_array_less(np.abs(absorbed - (1 - times)), 0.05 + 1e-12,
                                     err_msg=f"{name}: absorbed parts off their share 1 - t")


def test_level_timing_curve_is_reported():
    # Level timing sweeps u evenly, not area: report its curve (the bar of the G comes last).
    a, b = timing_pair("C→G (DejaVuSerif)")
    times = np.linspace(0.0, 1.0, 9)
    grown, _ = shown_shares(a, b, times, timing="level")
    print("\nC→G (DejaVuSerif), level timing: shown share of the grown parts at t = 0 … 1:",
          " ".join(f"{g:.3f}" for g in grown))
    assert grown[0] <= 0.01 and grown[-1] >= 0.99
    assert np.all(np.diff(grown) >= -0.005)


@pytest.mark.parametrize("name", ["traced noisy: disk→star", "tentacles: heart→jellyfish", "comb: square→comb",
                                  "jagged: two squares", "traced noisy: C→G (Liberation Serif)"])
def test_later_frames_never_cross_earlier_ones(name):
    # Absorbed parts only shrink and grown parts only grow: what a later frame shows of A∖B an
    # earlier one shows too, and what an earlier frame shows of B∖A a later one shows too.
    a, b = PAIRS[name]
    morph = coremorph.morph_polygons(a, b)
    raster = Raster(a, b, res=400)
    absorbed_part, grown_part = raster.a & ~raster.b, raster.b & ~raster.a
    covered = [raster.winding(f) != 0 for f in morph.sample(np.linspace(0.05, 0.95, 10))]
    for earlier, later in zip(covered, covered[1:]):
        crossed = (later & ~earlier & absorbed_part).sum() + (earlier & ~later & grown_part).sum()
        assert crossed <= 0.0005 * (absorbed_part.sum() + grown_part.sum()), f"{name}: {crossed} pixels cross back"
