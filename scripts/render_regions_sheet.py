"""Contact sheet of region growth's frames (the 2D default), drawn from the raster of winding
numbers of their triangles (plain Python, no Blender).

Each cell shows one frame: covered area (winding 1) dark, folds (any other winding) red, the
uncovered core yellow, A's outlines grey and B's blue. Rows are pairs, columns times; --zoom
shows a window of each pair's box (fractions x0,y0,x1,y1 of it, y up).

    /usr/bin/python3 scripts/render_regions_sheet.py --out docs/growth2d.png [--pairs NAME ...]
        [--times 0.2 0.4 0.6 0.8] [--zoom 0.5,0,1,0.5] [--res 300]
"""

import argparse
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import coremorph  # noqa: E402
from region_metrics import RegionRaster  # noqa: E402
from render_fronts_sheet import chosen, labelled  # noqa: E402

DEFAULT_PAIRS = ("C→G (DejaVuSerif)", "U→V (FreeSans)", "hello→world (DejaVuSans)", "traced noisy: disk→hand")


def window(A, B, zoom):
    """The square (lo, hi) of the pair's padded box, or of the part of it that zoom names."""
    R = RegionRaster(A, B, 2)
    lo, hi = R.lo, R.hi
    if zoom is not None:
        x0, y0, x1, y1 = zoom
        side = max(x1 - x0, y1 - y0) * (hi - lo).max()
        lo = lo + np.array([x0, y0]) * (hi - lo)
        hi = lo + side
    return lo, hi


def cell(morph, A, B, t, res, lo, hi):
    import cv2

    R = RegionRaster(A, B, res)
    R.lo, R.hi = lo, hi  # the same fills on the window
    a, b = R.fill(A), R.fill(B)
    w = R.coverage(morph.at(t), morph.triangles)
    img = np.full((res, res, 3), 255, np.uint8)
    img[w == 1] = (60, 60, 60)
    img[a & b & (w == 0)] = (0, 210, 255)
    img[(w != 0) & (w != 1)] = (0, 0, 230)
    img = img[::-1].copy()  # raster rows go up, image rows go down

    def px(p):
        q = (np.asarray(p, float) - lo) / (hi - lo) * res
        return np.round(np.c_[q[:, 0], res - q[:, 1]] * 16).astype(np.int32)

    cv2.polylines(img, [px(c) for c in A], True, (150, 150, 150), 1, cv2.LINE_AA, shift=4)
    cv2.polylines(img, [px(c) for c in B], True, (200, 120, 40), 1, cv2.LINE_AA, shift=4)
    cv2.putText(img, f"t={t:.2f}", (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    return img


def sheet(pairs, times, res=300, zoom=None):
    rows = []
    for name, (A, B) in pairs.items():
        morph = coremorph.morph_regions(A, B)
        lo, hi = window(A, B, zoom)
        rows.append(labelled(name, np.hstack([cell(morph, A, B, t, res, lo, hi) for t in times])))
    return np.vstack(rows)


def main():
    import cv2
    from region_pairs import look_pairs

    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "regions.png"))
    parser.add_argument("--pairs", nargs="*", default=list(DEFAULT_PAIRS))
    parser.add_argument("--times", type=float, nargs="*", default=[0.2, 0.4, 0.5, 0.6, 0.8])
    parser.add_argument("--res", type=int, default=300)
    parser.add_argument("--zoom", help="x0,y0,x1,y1: fractions of each pair's box, y up")
    args = parser.parse_args()
    zoom = [float(v) for v in args.zoom.split(",")] if args.zoom else None
    img = sheet(chosen(args.pairs, look_pairs()), args.times, args.res, zoom)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    cv2.imwrite(args.out, img)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
