#!/usr/bin/env python3
"""docs/near_identical.png: harmonic growing on an outline and its noisy copy (rows: trefoil
flower with noise 1e-2, reversed star with 3e-2, then both with 1e-9, the noise that crashed
the default method), at t = 0, 0.2, 0.4, 0.5, 0.6, 0.8, 1. Each tile is the frame's raster of
winding numbers: black where it is 1, red where it folds (any other value but 0).

    /usr/bin/python3 scripts/render_near_identical_sheet.py [OUT.png]
"""

import os
import struct
import sys
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "addon"), os.path.join(ROOT, "tests")]

import coremorph  # noqa: E402
from polygon_metrics import raster_winding  # noqa: E402
from test_near_identical import reversed_star, trefoil_flower  # noqa: E402

TIMES = [0, 0.2, 0.4, 0.5, 0.6, 0.8, 1.0]
ROWS = [(trefoil_flower, 1e-2), (reversed_star, 3e-2), (trefoil_flower, 1e-9), (reversed_star, 1e-9)]


def write_png(path, rgb):
    """An 8-bit RGB PNG (Debian's Python here has no imaging library; a PNG is three chunks)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def tile(frame, lo, hi, res=220):
    w = raster_winding(frame, lo, hi, res)
    img = np.full(w.shape + (3,), 255, np.uint8)
    img[w == 1] = (30, 30, 30)
    img[(w != 0) & (w != 1)] = (230, 20, 20)
    return np.pad(img[::-1], ((4, 4), (4, 4), (0, 0)), constant_values=200), int(((w != 0) & (w != 1)).sum())


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "near_identical.png")
    rows = []
    for make, noise in ROWS:
        a, b = make(noise)
        morph = coremorph.morph_polygons(a, b, method="harmonic")
        lo, hi = np.minimum(a.min(0), b.min(0)) - 0.05, np.maximum(a.max(0), b.max(0)) + 0.05
        tiles, folds = zip(*(tile(f, lo, hi) for f in morph.sample(TIMES)))
        rows.append(np.concatenate(tiles, 1))
        print(f"{make.__name__} noise {noise:g}: {morph.info.absorbed_parts + morph.info.grown_parts} parts, "
              f"{morph.info.harmonic_fallbacks} fall back, fold pixels per frame {list(folds)}")
    write_png(out, np.concatenate(rows, 0))
    print(out)


if __name__ == "__main__":
    main()
