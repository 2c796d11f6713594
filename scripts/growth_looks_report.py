#!/usr/bin/env python3
"""How 3D growth frames look, per pair of tests/solids3d.py, under the default method: a Markdown
table of each pair's worst figure over t = ¼, ½, ¾ against its bar.

    scripts/growth_looks_report.py [--pair NAME ...] [--held-out] [--samples 4000]

own      share of the shown area on A's or B's own surface (face centroids within 1e-4 of the
         bounding-box diagonal)
rough    area-weighted mean angle between neighbouring face normals, over the rougher input's
area     shown area over (1 − t)·area(A) + t·area(B)
pop      Hausdorff distance between the frames at t and t + 0.01, worst over POP_TIMES (every
         tenth, and 0.01, 0.02, 0.05, 0.95, 0.97, 0.98, 0.99), in % of the diagonal
open, crossing, uncovered   the closed-growth bars: open edges per piece, faces crossing another
         face, core samples not enclosed (tests/solids3d.py frame_figures)
"""

import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "addon"), os.path.join(ROOT, "tests")]

import coremorph  # noqa: E402
import solids3d  # noqa: E402
import surface_looks as looks  # noqa: E402
from coremorph.testing import measure  # noqa: E402

TIMES = (0.25, 0.5, 0.75)
# Every tenth, and finer at the ends, where fronts start and close.
POP_TIMES = (0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.97, 0.98, 0.99)
# name: (heading, worst of the three t is the "min" or the "max", passes(value), bar as printed)
BARS = {
    "own": ("own", min, lambda x: x >= 0.5, "≥ 50 %"),
    "rough": ("rough", max, lambda x: x <= 1.3, "≤ 1.3×"),
    "area_low": ("area", min, lambda x: x >= 0.8, "0.8–1.25"),
    "area_high": (None, max, lambda x: x <= 1.25, None),
    "pop": ("pop", max, lambda x: x <= 0.01, "≤ 1 %"),
    "open": ("open edges", max, lambda x: x == 0, "0"),
    "crossing": ("crossing", max, lambda x: x <= 0.001, "≤ 0.1 %"),
    "uncovered": ("uncovered", max, lambda x: x <= 0.005, "≤ 0.5 %"),
}


def pair_figures(a, b, samples):
    """The morph's time and each measure's worst value over TIMES (pop over POP_TIMES)."""
    start = time.perf_counter()
    morph = coremorph.morph_meshes(a, b)
    seconds = time.perf_counter() - start
    diag = measure.bbox_diagonal(a, b)
    rougher = max(looks.roughness(*looks.shown(*a)), looks.roughness(*looks.shown(*b)))
    area_a, area_b = looks.area(*a), looks.area(*b)
    core = solids3d.core_samples(a, b, 600)
    per_t = {k: [] for k in BARS}
    for t in TIMES:
        v, f = looks.frame(morph, t)
        blend = looks.area(v, f) / ((1 - t) * area_a + t * area_b)
        closed = solids3d.frame_figures(morph, a, b, t, core, diag)
        for key, value in (("own", looks.on_input_share(v, f, a, b, 1e-4 * diag)),
                           ("rough", looks.roughness(v, f) / rougher), ("area_low", blend), ("area_high", blend),
                           ("open", closed["open edges"]), ("crossing", closed["crossing"]),
                           ("uncovered", closed["uncovered core"])):
            per_t[key].append(value)
    per_t["pop"] = [looks.pop(morph, t, samples=samples) / diag for t in POP_TIMES]
    worst = {k: BARS[k][1](values) for k, values in per_t.items()}
    worst["pop at"] = POP_TIMES[per_t["pop"].index(worst["pop"])]
    return seconds, morph, worst


def cell(key, value):
    if key == "own":
        return f"{100 * value:.0f} %"
    if key == "rough":
        return f"{value:.2f}×"
    if key == "open":
        return f"{value}"
    return f"{100 * value:.2f} %"


def row(name, a, b, seconds, morph, worst):
    ok = {k: BARS[k][2](worst[k]) for k in BARS}
    mark = lambda good: "" if good else " ✗"  # noqa: E731
    cells = [name, f"{len(a[1]):,} + {len(b[1]):,}", f"{seconds:.2f} s", f"{morph.info.tetrahedra:,}"]
    for key in ("own", "rough"):
        cells.append(cell(key, worst[key]) + mark(ok[key]))
    cells.append(f"{worst['area_low']:.2f}–{worst['area_high']:.2f}" + mark(ok["area_low"] and ok["area_high"]))
    cells.append(f"{cell('pop', worst['pop'])} at {worst['pop at']:g}" + mark(ok["pop"]))
    for key in ("open", "crossing", "uncovered"):
        cells.append(cell(key, worst[key]) + mark(ok[key]))
    return "| " + " | ".join(cells) + " |", all(ok.values())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pair", action="append",
                        help="a pair name of solids3d.pairs(), or of held_out_pairs() with --held-out (default: all)")
    parser.add_argument("--held-out", action="store_true",
                        help="solids3d.held_out_pairs() instead: creatures no setting was chosen on")
    parser.add_argument("--samples", type=int, default=4000, help="surface samples per Hausdorff distance")
    args = parser.parse_args()
    pairs = solids3d.held_out_pairs() if args.held_out else solids3d.pairs()
    names = args.pair or list(pairs)
    headings = [h for h, *_ in BARS.values() if h]
    bars = [bar for *_, bar in BARS.values() if bar]
    print("| pair | triangles | morph | tetrahedra | " + " | ".join(headings) + " |")
    print("|---" * (4 + len(headings)) + "|")
    print("| bar | | | | " + " | ".join(bars) + " |")
    passed = 0
    for name in names:
        a, b = pairs[name]
        line, ok = row(name, a, b, *pair_figures(a, b, args.samples))
        passed += ok
        print(line, flush=True)
    print(f"\n{passed} of {len(names)} pairs meet every bar (✗: a bar missed; worst over t = ¼, ½, ¾; "
          f"pop over t = {', '.join(f'{t:g}' for t in POP_TIMES)})")


if __name__ == "__main__":
    main()
