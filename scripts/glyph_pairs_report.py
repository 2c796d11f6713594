#!/usr/bin/env python3
"""Every ordered pair of [A-Za-z0-9] of a font, grown by region growth: the per-frame figures of
every frame t = 0.1 … 0.9 on a raster of winding numbers (uncovered core, area outside A∪B,
folds), the share of pairs meeting the bar, and the worst pairs.

    scripts/glyph_pairs_report.py [--font DejaVuSans] [--res 200]
"""

import argparse
import os
import string
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "addon"), os.path.join(ROOT, "tests")]

import coremorph  # noqa: E402
from coremorph.io.glyphs import glyph_contours  # noqa: E402
from region_metrics import RegionRaster  # noqa: E402

BAR = {"uncovered": 0.005, "outside": 0.005, "fold": 0.001}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--font", default="DejaVuSans")
    parser.add_argument("--res", type=int, default=200)
    args = parser.parse_args()
    chars = string.ascii_uppercase + string.ascii_lowercase + string.digits
    glyphs = {c: glyph_contours(c, args.font) for c in chars}
    times = np.linspace(0.1, 0.9, 9)
    rows, errors, start = [], [], time.perf_counter()
    for a in chars:
        for b in chars:
            if a == b:
                continue
            try:
                m = coremorph.morph_regions(glyphs[a], glyphs[b])
            except ValueError as exc:
                errors.append((a + b, str(exc)))
                continue
            raster = RegionRaster(glyphs[a], glyphs[b], args.res)
            worst = dict.fromkeys(BAR, 0.0)
            for frame in m.sample(times):
                figures = raster.measures(frame, m.triangles)
                for k in worst:
                    worst[k] = max(worst[k], figures[k])
            rows.append((a + b, worst, m.info))
    meeting = [r for r in rows if all(r[1][k] <= BAR[k] for k in BAR)]
    print(f"{args.font}: {len(rows) + len(errors)} ordered pairs, {len(errors)} errors, "
          f"{len(meeting)} ({100 * len(meeting) / max(len(rows), 1):.2f} %) meet the bar in every frame "
          f"t = 0.1 … 0.9 on a {args.res}² raster ({time.perf_counter() - start:.0f} s)")
    for name, message in errors[:10]:
        print(f"  error {name}: {message}")
    cores = np.array([r[2].core_components for r in rows])
    events = np.array([r[2].topology_events for r in rows])
    print(f"core components: {np.bincount(cores).tolist()} pairs with 0, 1, 2, … ; pairs with a topology event: "
          f"{int((events > 0).sum())}")
    for k in BAR:
        name, worst, _ = max(rows, key=lambda r: r[1][k])
        print(f"worst {k}: {name} {100 * worst[k]:.3f} % (bar {100 * BAR[k]:.1f} %)")


if __name__ == "__main__":
    main()
