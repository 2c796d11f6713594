"""Overlapping polygon pairs for the 2D tests: glyphs from fonts-dejavu-core and built shapes."""

import numpy as np

from coremorph.io.glyphs import glyph_polygon


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


def star(n=7, r0=1.0, r1=0.55, offset=(0.0, 0.0), phase=0.0):
    k = np.arange(2 * n)
    r = np.where(k % 2 == 0, r0, r1)
    th = phase + np.pi * k / n
    return np.c_[r * np.cos(th), r * np.sin(th)] + offset


def disk(n=48, r=1.0, offset=(0.0, 0.0)):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[r * np.cos(th), r * np.sin(th)] + offset


GLYPH_PAIRS = [
    ("L", "E", "DejaVuSans"),
    ("u", "n", "DejaVuSansMono"),
    ("v", "w", "DejaVuSansMono"),
    ("C", "G", "DejaVuSerif"),
    ("I", "T", "DejaVuSerif"),
    ("h", "n", "DejaVuSerif"),
    ("F", "E", "DejaVuSansMono"),
    ("r", "n", "DejaVuSans"),
]


def glyph_pair(a, b, font):
    return glyph_polygon(a, font), glyph_polygon(b, font)


def constructed_pairs():
    square = rect(0, 0, 4, 4)
    square_and_bar = np.array([[0, 0], [4, 0], [4, 1], [9, 1], [9, 3], [4, 3], [4, 4], [0, 4]], float)
    u_shape = np.array([[0, 0], [4, 0], [4, 4], [3, 4], [3, 1], [1, 1], [1, 4], [0, 4]], float)
    return {
        "square→square+bar": (square, square_and_bar),
        "crossing bars": (rect(-3, -1, 3, 1), rect(-1, -3, 1, 3)),
        "disk→star": (disk(), star()),
        "offset disks": (disk(40), disk(56, 1.1, (1.2, 0.3))),
        "nested squares": (rect(-4, -4, 4, 4), rect(-1, -1, 2, 1)),
        "U→bar (two cores)": (u_shape, rect(-1, 2, 5, 3.5)),
        "long chain vs short": (np.r_[np.c_[np.linspace(0, 4, 40, endpoint=False), np.zeros(40)], [[4, 0], [4, 4], [0, 4]]],
                                rect(1, -1, 3, 0.5)),
    }


def all_pairs():
    pairs = {f"{a}→{b} ({font})": glyph_pair(a, b, font) for a, b, font in GLYPH_PAIRS}
    pairs.update(constructed_pairs())
    return pairs
