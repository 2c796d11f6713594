"""Contact sheet of 2D growth frames, drawn from the raster of winding numbers (plain Python).

Each cell shows one frame: covered area (winding 1) dark, folds (any other winding number) red,
the uncovered core yellow, A's outline grey and B's blue. Rows are pairs, columns times.

    /usr/bin/python3 scripts/render_fronts_sheet.py --out docs/fronts.png [--pairs NAME ...]
"""

import argparse
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "tests"))

import coremorph  # noqa: E402
from polygon_metrics import raster_nonzero, raster_winding  # noqa: E402

DEFAULT_PAIRS = ("traced noisy: disk→star", "jagged: two squares", "comb: square→comb", "fingers: disk→hand")


def cell(morph, a, b, t, res):
    import cv2

    pts = np.vstack([a, b])
    lo, hi = pts.min(0), pts.max(0)
    pad = 0.04 * (hi - lo).max()
    side = (hi - lo).max() + 2 * pad
    centre = (lo + hi) / 2
    lo, hi = centre - side / 2, centre + side / 2
    w = raster_winding(morph.at(t), lo, hi, res)
    core = raster_nonzero(a, lo, hi, res) & raster_nonzero(b, lo, hi, res)
    img = np.full((res, res, 3), 255, np.uint8)
    img[w == 1] = (60, 60, 60)
    img[core & (w == 0)] = (0, 210, 255)
    img[(w != 0) & (w != 1)] = (0, 0, 230)
    img = img[::-1].copy()  # raster rows go up, image rows go down

    def px(p):
        q = (p - lo) / (hi - lo) * res
        return np.round(np.c_[q[:, 0], res - q[:, 1]] * 16).astype(np.int32)

    cv2.polylines(img, [px(a)], True, (150, 150, 150), 1, cv2.LINE_AA, shift=4)
    cv2.polylines(img, [px(b)], True, (200, 120, 40), 1, cv2.LINE_AA, shift=4)
    cv2.putText(img, f"t={t:.2f}", (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    return img


def sheet(pairs, times, res=220, **options):
    import cv2

    rows = []
    for name, (a, b) in pairs.items():
        morph = coremorph.morph_polygons(a, b, **options)
        rows.append(labelled(name, np.hstack([cell(morph, a, b, t, res) for t in times])))
    return np.vstack(rows)


def labelled(name, row):
    """A row of cells under a line with the pair's name."""
    import cv2

    label = np.full((18, row.shape[1], 3), 255, np.uint8)
    cv2.putText(label, name.replace("→", "->"), (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    return np.vstack([label, row])


def chosen(names, everything):
    """The named pairs of `everything`; exits naming the unknown ones."""
    unknown = [n for n in names if n not in everything]
    if unknown:
        raise SystemExit(f"unknown pairs {unknown}; known: {sorted(everything)}")
    return {n: everything[n] for n in names}


def main():
    import cv2
    from real_outlines import real_pairs

    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "fronts.png"))
    parser.add_argument("--pairs", nargs="*", default=list(DEFAULT_PAIRS))
    parser.add_argument("--times", type=float, nargs="*", default=[0.0, 0.2, 0.4, 0.6, 0.8, 0.95, 1.0])
    parser.add_argument("--res", type=int, default=220)
    parser.add_argument("--method", default="harmonic")
    parser.add_argument("--timing", default="area", help="harmonic timing: area or level")
    args = parser.parse_args()
    options = {"method": args.method}
    if args.method == "harmonic":
        options["timing"] = args.timing
    img = sheet(chosen(args.pairs, real_pairs()), args.times, args.res, **options)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    cv2.imwrite(args.out, img)
    print(args.out)


if __name__ == "__main__":
    main()
