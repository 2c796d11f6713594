"""The look of region growth's frames (the 2D default) on 48 pairs: glyphs in six fonts of three
families, words, and outlines traced with OpenCV (tests/region_pairs.py). Every frame t = 0.1 …
0.9 is measured as a picture (tests/region_metrics.py):

- turning: the total absolute turning of the shown outline, traced from a 1000-px raster and
  simplified to 1.5 px, over the inputs' blend (1 − t)·T(A) + t·T(B);
- specks: components and holes of at least 3 px at 600 px that neither A, B nor A∩B has.

Pairs whose strokes cross (a stroke of A over one of B) at several places cannot all meet the
turning bar of 2.5: a crossing piece of the core at which parts of both sides are rooted shows
the stubs of both strokes in every middle frame, an X whose outline turns 6π where a stroke's
turns 2π. They are listed with the pockets of A∪B (holes of the union that neither input has,
which a frame encloses while both sides next to them show). Where rooting a part beside a pocket
at another of its contacts opens the pocket, the part grows from there: OPENED_POCKETS are pairs
that enclosed one with every part rooted at its longest contact."""

import json
import os

import numpy as np
import pytest

import coremorph
from coremorph.io.glyphs import glyph_contours
from region_metrics import FrameLook, RegionRaster, outline_turning, specks
from region_pairs import look_pairs

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "out")
TIMES = np.round(np.linspace(0.1, 0.9, 9), 2)
TURNING_BAR = 2.5
# Stroke crossings: the turning of their X-shaped middle frames (see above), with the bar they
# are held to instead.
CROSSING_STROKES = {"K→X (LiberationSans-Regular)", "M→W (FreeSans)", "2→Z (FreeSans)", "A→R (FreeSerif)",
                    "6→9 (FreeSerif)", "hello→world (DejaVuSans)", "Alpha→Omega (LiberationSans-Regular)"}
CROSSING_BAR = 4.5
# Pairs whose frames enclose a pocket of A∪B that no choice of roots opens: the only specks
# allowed, and only those. 2→Z's is pinched between two pieces of core that nearly touch, so
# every root of either side shows its stretch of the rim early.
UNION_POCKETS = {"2→Z (FreeSans)", "A→R (FreeSerif)"}

PAIRS = look_pairs()


def measure(A, B):
    morph = coremorph.morph_regions(A, B)
    look = FrameLook(A, B)
    row = {"turning": [], "pieces": 0, "holes": 0, "pockets": 0}
    for t, frame in zip(TIMES, morph.sample(TIMES)):
        row["turning"].append(look.turning_ratio(frame, morph.triangles, t))
        s = look.specks(frame, morph.triangles)
        for k in ("pieces", "holes", "pockets"):
            row[k] += s[k]
    return row


@pytest.fixture(scope="module")
def table():
    rows = {name: measure(*pair) for name, pair in PAIRS.items()}
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "metrics_region_look.json"), "w") as fh:
        json.dump({"times": TIMES.tolist(), "pairs": rows}, fh, indent=1)
    worst = [max(r["turning"]) for r in rows.values()]
    print(f"\nturning of the shown outline over the inputs' blend, t = 0.1 … 0.9: median of each pair's worst "
          f"frame {np.median(worst):.2f}, worst {max(worst):.2f}, {sum(w > TURNING_BAR for w in worst)} of "
          f"{len(rows)} pairs above {TURNING_BAR}")
    print(f"{'pair':<42}{'median':>8}{'worst':>7}{'specks':>8}{'pockets':>9}")
    for name, r in rows.items():
        print(f"{name:<42}{np.median(r['turning']):>8.2f}{max(r['turning']):>7.2f}{r['pieces'] + r['holes']:>8}"
              f"{r['pockets']:>9}")
    return rows


def test_the_corpus_has_several_fonts_words_and_traced_outlines():
    assert len(PAIRS) >= 40
    families = {f for f in ("DejaVu", "Liberation", "Free") if any(f in n for n in PAIRS)}
    assert families == {"DejaVu", "Liberation", "Free"}
    assert sum(n.startswith("traced") for n in PAIRS) >= 10
    assert sum(len(n.split("→")[0]) > 1 and not n.startswith("traced") for n in PAIRS) >= 5  # words
    assert CROSSING_STROKES <= set(PAIRS) and UNION_POCKETS <= set(PAIRS)


def test_the_shown_outline_turns_at_most_two_and_a_half_times_the_inputs(table):
    over = {n: max(r["turning"]) for n, r in table.items()
            if max(r["turning"]) > (CROSSING_BAR if n in CROSSING_STROKES else TURNING_BAR)}
    assert not over, f"frames over the turning bar: {over}"
    assert sum(max(r["turning"]) <= TURNING_BAR for r in table.values()) >= 41
    assert np.median([max(r["turning"]) for r in table.values()]) <= 1.8
    both = [n for n, r in table.items() if max(r["turning"]) <= TURNING_BAR and not r["pieces"] + r["holes"]]
    assert len(both) >= 41, f"{len(both)} pairs meet the turning and the speck bars"


def test_no_specks_but_pockets_of_the_union(table):
    pieces = {n: r["pieces"] for n, r in table.items() if r["pieces"]}
    assert not pieces, f"components that neither A, B nor A∩B has: {pieces}"
    holes = {n: (r["holes"], r["pockets"]) for n, r in table.items()
             if r["holes"] and (n not in UNION_POCKETS or r["pockets"] < r["holes"])}
    assert not holes, f"holes that neither A, B nor A∩B has, and no pocket of A∪B: {holes}"


# Glyph pairs whose frames enclosed a pocket of A∪B while each part grew out of its longest
# contact: in each, rooting a part beside the pocket at another contact opens it.
OPENED_POCKETS = [("U", "V", "FreeSans"), ("u", "n", "LiberationSerif-Regular"), ("w", "z", "LiberationSerif-Regular"),
                  ("M", "Q", "FreeSans"), ("P", "Z", "FreeSans")]


@pytest.mark.parametrize("a,b,font", OPENED_POCKETS)
def test_frames_never_enclose_a_pocket_that_a_root_opens(a, b, font):
    A, B = glyph_contours(a, font), glyph_contours(b, font)
    morph = coremorph.morph_regions(A, B)
    look = FrameLook(A, B, turning_res=8)
    times = np.round(np.linspace(0.02, 0.98, 49), 2)
    enclosed = [t for t, frame in zip(times, morph.sample(times)) if look.specks(frame, morph.triangles)["holes"]]
    assert not enclosed, f"{a}→{b} ({font}) encloses a hole at t = {enclosed}"


def square(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


def test_the_measures_are_not_blind():
    """A notched front turns more than a straight one, a speck and a hole that neither input has
    are counted, and a pocket of the union is told from other holes."""
    R = RegionRaster([square(0, 0, 4, 2)], [square(0, 0, 4, 2)], 1000)
    straight = R.fill([square(0, 0, 2, 2)])
    teeth = [[2 + 0.06 * (k % 2), 2 * k / 20] for k in range(21)]
    notched = R.fill([np.array([[0, 0]] + teeth + [[0, 2]], float)])
    assert outline_turning(notched) > 3 * outline_turning(straight)
    assert abs(outline_turning(straight) - 2 * np.pi) < 1e-9
    R = RegionRaster([square(0, 0, 4, 2)], [square(0, 0, 4, 2)], 600)
    frame = R.fill([square(0, 0, 4, 2), square(1, 0.5, 1.2, 0.7)])  # a hole
    assert specks(frame, R)["holes"] == 1 and specks(frame, R)["pockets"] == 0
    frame = R.fill([square(0, 0, 4, 2)]) | R.fill([square(4.02, 0.5, 4.06, 0.55)])  # outside: not in A∪B
    assert specks(frame, R)["pieces"] == 1
    U = RegionRaster([np.array([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]], float)],
                     [square(0, 2, 3, 3)], 600)  # U and a lid: the union has a pocket
    assert specks(U.union, U) == {"pieces": 0, "holes": 1, "pockets": 1, "pixels": specks(U.union, U)["pixels"]}
