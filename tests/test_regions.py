"""Region growth: any text into any text, holes, several cores and topology changes, measured on
a raster of winding numbers (the inputs' even-odd fill; a frame's triangle coverage)."""

from __future__ import annotations

import string

import numpy as np
import pytest

import coremorph
from coremorph.io.glyphs import glyph_contours, text_contours
from region_metrics import RegionRaster
from region_pairs import traced_region

CHARS = string.ascii_uppercase + string.ascii_lowercase + string.digits
MID = np.linspace(0.1, 0.9, 9)
BAR = {"outside": 0.005, "uncovered": 0.005, "fold": 0.001}


def even_odd_area(contours) -> float:
    """Area of non-crossing contours under the even-odd rule: each contour's area, signed by
    how many others hold it."""
    def inside(p, poly):
        x, y = poly[:, 0], poly[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        crosses = (y > p[1]) != (yn > p[1])
        xs = x + (p[1] - y) * (xn - x) / np.where(yn != y, yn - y, 1)
        return bool(np.sum(crosses & (p[0] < xs)) % 2)

    total = 0.0
    for i, c in enumerate(contours):
        c = np.asarray(c, float)
        depth = sum(inside(c[0], np.asarray(o, float)) for j, o in enumerate(contours) if j != i)
        total += 0.5 * abs(np.cross(c, np.roll(c, -1, 0)).sum()) * (-1 if depth % 2 else 1)
    return total


def triangle_areas(vertices, triangles):
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def check_ends(m, A, B):
    """At t=0 the frame is A and at t=1 it is B: the grown (absorbed) triangles have no area, and
    the rest sums to the input's area; nothing is wound backwards."""
    for t, region, hidden in ((0.0, A, 2), (1.0, B, 1)):
        area = triangle_areas(m.at(t), m.triangles)
        assert np.all(area[m.pieces == hidden] == 0.0)
        assert area.min() >= -1e-12 * abs(area).max()
        want = even_odd_area(region)
        assert abs(area.sum() - want) <= 1e-9 * want


def frame_figures(m, A, B, res=200, times=MID):
    R = RegionRaster(A, B, res)
    worst = dict.fromkeys(BAR, 0.0)
    for f in m.sample(times):
        figures = R.measures(f, m.triangles)
        for k in worst:
            worst[k] = max(worst[k], figures[k])
    return worst


def meets_bar(worst) -> bool:
    return all(worst[k] <= BAR[k] for k in BAR)


def test_every_dejavu_glyph_pair_morphs_and_meets_the_bar():
    """All 3,782 ordered pairs of [A-Za-z0-9], at the same origin: no error, and every frame
    t = 0.1 … 0.9 (five of them here; scripts/glyph_pairs_report.py measures all nine) within
    the per-frame bar, with exact ends."""
    glyphs = {c: glyph_contours(c) for c in CHARS}
    failing = []
    for a in CHARS:
        for b in CHARS:
            if a == b:
                continue
            m = coremorph.morph_regions(glyphs[a], glyphs[b])
            worst = frame_figures(m, glyphs[a], glyphs[b], res=120, times=MID[::2])
            if not meets_bar(worst):
                failing.append((a + b, worst))
            if (ord(a) + ord(b)) % 17 == 0:  # the ends of a spread sample, by exact areas
                check_ends(m, glyphs[a], glyphs[b])
    assert not failing, failing[:10]


WORDS = [("CAT", "DOG"), ("2025", "2026"), ("HELLO", "WORLD"), ("grow", "glow"), ("moon", "noon"),
         ("Blend", "Blond"), ("ice", "fire"), ("one", "two"), ("day", "night"), ("Alpha", "Omega")]


@pytest.mark.parametrize("font", ["DejaVuSans", "LiberationSerif-Regular"])
@pytest.mark.parametrize("a,b", WORDS)
def test_words_grow_into_words(a, b, font):
    A, B = text_contours(a, font), text_contours(b, font)
    m = coremorph.morph_regions(A, B)
    check_ends(m, A, B)
    worst = frame_figures(m, A, B, res=400)
    assert meets_bar(worst), worst
    assert m.info.core_components >= 1 and not m.repairs


def disk(r=1.0, c=(0.0, 0.0), n=96, clockwise=False):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False) * (-1 if clockwise else 1)
    return np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)]


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


# (source, target, holes of the shown region over t: at t=0, mid-way, t=1; pieces of it likewise)
TOPOLOGY = {
    "annulus becomes a disk": ([disk(1.0), disk(0.5)], [disk(1.0)], (1, 1, 0), (1, 1, 1)),
    "disk becomes an annulus": ([disk(1.0)], [disk(1.0), disk(0.5)], (0, 1, 1), (1, 1, 1)),
    "two disks merge": ([disk(0.6, (-0.7, 0)), disk(0.6, (0.7, 0))], [rect(-1.3, -0.6, 1.3, 0.6)], (0, 0, 0), (2, 1, 1)),
    "one disk splits": ([rect(-1.3, -0.6, 1.3, 0.6)], [disk(0.6, (-0.7, 0)), disk(0.6, (0.7, 0))], (0, 0, 0), (1, 1, 2)),
    "a hole opens in a bar": ([rect(-2, -0.5, 2, 0.5)], [rect(-2, -0.5, 2, 0.5), disk(0.3)], (0, 1, 1), (1, 1, 1)),
    "a slab loses one of two holes": ([rect(-2, -1, 2, 1), disk(0.5, (-1, 0)), disk(0.5, (1, 0))],
                                      [rect(-2, -1, 2, 1), disk(0.5, (-1, 0))], (2, 2, 1), (1, 1, 1)),
    "an island appears": ([disk(1.0)], [disk(1.0), disk(0.4, (2.5, 0))], (0, 0, 0), (1, 2, 2)),
    "an island vanishes": ([disk(1.0), disk(0.4, (2.5, 0))], [disk(1.0)], (0, 0, 0), (2, 2, 1)),
    "an island inside a hole": ([rect(-2, -2, 2, 2), rect(-1.5, -1.5, 1.5, 1.5)],
                                [rect(-2, -2, 2, 2), rect(-1.5, -1.5, 1.5, 1.5), disk(0.6)], (1, 1, 1), (1, 2, 2)),
}


def holes_and_pieces(covered):
    from scipy import ndimage

    pieces = ndimage.label(covered)[1]
    empty, n = ndimage.label(~covered)
    border = set(np.unique(np.r_[empty[0], empty[-1], empty[:, 0], empty[:, -1]])) - {0}
    return n - len(border), pieces


@pytest.mark.parametrize("name", list(TOPOLOGY))
def test_topology_changes(name):
    A, B, holes, pieces = TOPOLOGY[name]
    m = coremorph.morph_regions(A, B)
    check_ends(m, A, B)
    assert meets_bar(frame_figures(m, A, B, res=300)), name
    R = RegionRaster(A, B, 300)
    seen = [holes_and_pieces(R.measures(f, m.triangles)["covered"]) for f in m.sample([0.0, 0.5, 1.0])]
    assert [h for h, _ in seen] == list(holes), (name, seen)
    assert [p for _, p in seen] == list(pieces), (name, seen)


def test_an_island_grows_from_a_seed_and_one_shrinks_to_a_point():
    A, B = [disk(1.0)], [disk(1.0), disk(0.4, (2.5, 0))]
    m = coremorph.morph_regions(A, B)
    assert m.info.seeded_parts == 1 and m.info.topology_events >= 1
    R = RegionRaster(A, B, 300)
    island = R.b & ~R.a
    prev = None
    for t in (0.05, 0.2, 0.5, 0.8):
        shown = R.measures(m.at(t), m.triangles)["covered"] & island
        assert holes_and_pieces(shown) == (0, 1)  # one piece round the seed, growing evenly
        assert abs(shown.sum() / island.sum() - t) < 0.03
        if prev is not None:
            assert np.all(shown[prev])  # fronts nest: what was shown stays shown
        prev = shown
    back = coremorph.morph_regions(B, A)
    last = back.at(0.999)
    area = triangle_areas(last, back.triangles)
    gone = (back.pieces == 1)
    centroid = last[back.triangles[gone & (area > 0)]].reshape(-1, 2)
    assert np.linalg.norm(centroid - centroid.mean(0), axis=1).max() < 0.1  # it ends at a point


def test_even_timing_as_shown():
    """Area timing: at every frame the grown parts together show the share t of their area,
    and the absorbed parts 1 - t, on the raster (C→G in DejaVu Serif and five more pairs)."""
    for a, b, font in [("C", "G", "DejaVuSerif"), ("O", "Q", "DejaVuSans"), ("E", "B", "DejaVuSans"),
                       ("n", "m", "DejaVuSerif"), ("1", "7", "DejaVuSans"), ("i", "j", "DejaVuSerif")]:
        A, B = glyph_contours(a, font), glyph_contours(b, font)
        m = coremorph.morph_regions(A, B)
        R = RegionRaster(A, B, 500)
        grown, absorbed = R.b & ~R.a, R.a & ~R.b
        whole = triangle_areas(m.at(1.0), m.triangles)[m.pieces == 2].sum(), \
            triangle_areas(m.at(0.0), m.triangles)[m.pieces == 1].sum()
        for t in np.linspace(0.05, 0.95, 19):
            f = m.at(t)
            shown = R.measures(f, m.triangles)["covered"]
            # On the raster where the parts span enough pixels for 5 % to mean something...
            for part, share in ((grown, t), (absorbed, 1 - t)):
                if part.sum() >= 2000:
                    assert abs((shown & part).sum() / part.sum() - share) < 0.05, (a, b, t)
            # ...and exactly, by the triangles' areas.
            area = triangle_areas(f, m.triangles)
            assert abs(area[m.pieces == 2].sum() - t * whole[0]) <= 1e-9 * whole[0]
            assert abs(area[m.pieces == 1].sum() - (1 - t) * whole[1]) <= 1e-9 * whole[1]


def test_the_raster_measure_sees_broken_frames():
    """The measure is not blind: reversed triangles are folds, dropped core is uncovered, and a
    vertex pulled out leaves A∪B."""
    A, B = glyph_contours("B"), glyph_contours("8")
    m = coremorph.morph_regions(A, B)
    R = RegionRaster(A, B, 200)
    f = m.at(0.5)
    assert R.measures(f, m.triangles[:, ::-1])["fold"] > 0.9
    assert R.measures(f, m.triangles[m.pieces != 0])["uncovered"] > 0.9
    doubled = np.vstack([m.triangles, m.triangles[m.pieces == 0]])
    assert R.measures(f, doubled)["fold"] > 0.1
    far = f.copy()
    far[m.triangles[m.pieces == 0][:, 0]] += 0.3
    assert R.measures(far, m.triangles)["outside"] > 0.01


@pytest.mark.parametrize("a,b,font", [("B", "8", "DejaVuSans"), ("a", "g", "LiberationSans-Regular"),
                                      ("Q", "O", "FreeSerif"), ("R", "A", "FreeSans")])
def test_traced_noisy_glyphs_with_holes(a, b, font):
    box = glyph_contours(a, font) + glyph_contours(b, font)
    A = traced_region(glyph_contours(a, font), box=box, seed=1)
    B = traced_region(glyph_contours(b, font), box=box, seed=2)
    m = coremorph.morph_regions(A, B)
    assert meets_bar(frame_figures(m, A, B, res=400))
    area0 = triangle_areas(m.at(0.0), m.triangles)
    assert np.all(area0[m.pieces == 2] == 0.0)


def test_traced_words():
    box = text_contours("SEED") + text_contours("TREE")
    A = traced_region(text_contours("SEED"), res=600, box=box, seed=3)
    B = traced_region(text_contours("TREE"), res=600, box=box, seed=4)
    m = coremorph.morph_regions(A, B)
    assert meets_bar(frame_figures(m, A, B, res=600))


def test_level_timing_and_options():
    A, B = glyph_contours("C"), glyph_contours("G")
    level = coremorph.morph_regions(A, B, timing="level")
    assert meets_bar(frame_figures(level, A, B))
    fine = coremorph.morph_regions(A, B, max_edge=0.01)
    assert fine.info.mesh_triangles > coremorph.morph_regions(A, B).info.mesh_triangles
    with pytest.raises(ValueError, match="timing"):
        coremorph.morph_regions(A, B, timing="soon")
    with pytest.raises(ValueError, match="max_edge"):
        coremorph.morph_regions(A, B, max_edge=-1)
    with pytest.raises(ValueError, match="over 20,000,000"):
        coremorph.morph_regions(A, B, max_edge=1e-6)


def test_input_forms_and_nothing_modified():
    A = glyph_contours("o")
    copies = [c.copy() for c in A]
    one = coremorph.morph_regions(A, {"contours": [c.tolist() for c in glyph_contours("e")]})
    assert all(np.array_equal(a, c) for a, c in zip(A, copies))
    single = coremorph.morph_regions(rect(0, 0, 2, 1), rect(1, 0, 3, 1).tolist())  # one array, one list
    assert (single.info.absorbed_parts, single.info.core_components, single.info.grown_parts) == (1, 1, 1)
    region = coremorph.Region(A, "nonzero")
    assert coremorph.morph_regions(region, A).info.absorbed_parts == 0
    assert one.vertex_count == one.at(0.3).shape[0]


def test_bad_input_names_the_contour():
    sq = rect(0, 0, 1, 1)
    cases = [
        ([], "source is empty"),
        ([sq, sq[:2]], "source contour 1 has fewer than 3 distinct points"),
        ([sq, np.array([[0, 0], [1, 1], [2, 2.0]])], "source contour 1 has zero area"),
        ([np.array([[0, 0], [np.nan, 0], [1, 1.0]])], "source contour 0 has a non-finite coordinate at point 1"),
        ([np.zeros((3, 3))], "source contour 0 must be an .N, 2. array"),
        ({"points": []}, 'needs a "contours" key'),
    ]
    for bad, message in cases:
        with pytest.raises(ValueError, match=message):
            coremorph.morph_regions(bad, [sq])
    with pytest.raises(ValueError, match="target region is empty"):
        coremorph.morph_regions([sq], [sq, sq[::-1].copy()])  # two copies cancel under even-odd
    with pytest.raises(ValueError, match="fill rule"):
        coremorph.morph_regions(coremorph.Region([sq], "winding"), [sq])


def test_crossing_contours_are_filled_by_the_nonzero_rule_and_reported():
    sq = rect(0, 0, 1, 1)
    bow = np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]])
    m = coremorph.morph_regions([bow], [sq])
    assert m.repairs == ["source contour 0 crosses or touches itself: source is filled by the nonzero rule "
                         "instead of even-odd"]
    overlapping = [rect(0, 0, 1, 1), rect(0.5, 0.5, 1.5, 1.5)]
    m = coremorph.morph_regions([sq], overlapping)
    assert "target contours 0 and 1 cross or touch" in m.repairs[0]
    area = triangle_areas(m.at(1.0), m.triangles).sum()
    assert abs(area - 1.75) < 1e-12  # the union, not the even-odd 1.5


DIGEST = """
import hashlib, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import coremorph
from coremorph.io.glyphs import text_contours
th = np.linspace(0, 2 * np.pi, 10000, endpoint=False)
wavy = lambda r, w, a, dx, ph: np.c_[r * (1 + a * np.sin(w * th + ph)) * np.cos(th) + dx, r * (1 + a * np.sin(w * th + ph)) * np.sin(th)]
h = hashlib.sha256()
for A, B in (([wavy(1.0, 7, 0.15, 0.0, 0.0)], [wavy(1.0, 5, 0.2, 0.5, 0.3)]), (text_contours("grow"), text_contours("glow"))):
    m = coremorph.morph_regions(A, B)
    h.update(m.triangles.tobytes()); h.update(m.sample(np.linspace(0, 1, 33)).tobytes())
print(h.hexdigest())
"""


def test_frames_are_the_same_bytes_in_any_process_and_thread_count():
    """Large parts are solved and timed on several threads, and their frames written in blocks
    on several threads: the bytes do not depend on how many."""
    import os
    import subprocess
    import sys

    addon = os.path.dirname(os.path.dirname(coremorph.__file__))
    digests = set()
    for threads in ("1", "2", "3", "2"):
        run = subprocess.run([sys.executable, "-c", DIGEST, addon], capture_output=True, text=True, check=True,
                             env={**os.environ, "COREMORPH_THREADS": threads})
        digests.add(run.stdout.strip())
    assert len(digests) == 1, digests
