"""Region pairs for the look of 2D growth: glyphs with holes in six fonts of three families
(DejaVu, Liberation, FreeFont), words, and outlines traced with OpenCV from noisy pictures,
holes included. None of them is tuned on: they are the kinds of input users bring."""

from __future__ import annotations

import numpy as np

from coremorph.io.glyphs import glyph_contours, text_contours
from real_outlines import traced_pairs
from region_metrics import RegionRaster

GLYPHS = {
    "DejaVuSans": [("C", "G"), ("O", "Q"), ("E", "B"), ("a", "g"), ("S", "8"), ("i", "j")],
    "DejaVuSerif": [("C", "G"), ("n", "m"), ("R", "B"), ("h", "b"), ("c", "e")],
    "LiberationSans-Regular": [("P", "R"), ("o", "p"), ("v", "y"), ("1", "7"), ("K", "X")],
    "LiberationSerif-Regular": [("C", "G"), ("u", "n"), ("D", "O"), ("f", "t"), ("3", "8")],
    "FreeSans": [("M", "W"), ("b", "d"), ("2", "Z"), ("U", "V"), ("e", "a")],
    "FreeSerif": [("A", "R"), ("g", "q"), ("6", "9"), ("l", "k"), ("T", "Y")],
}
WORDS = [("CAT", "DOG", "DejaVuSans"), ("hello", "world", "DejaVuSans"), ("grow", "glow", "LiberationSerif-Regular"),
         ("2025", "2026", "FreeSans"), ("moon", "noon", "FreeSerif"), ("Alpha", "Omega", "LiberationSans-Regular")]
SILHOUETTES = ("traced noisy: disk→hand", "traced noisy: heart→jellyfish", "traced noisy: square→comb",
               "traced: square→heart", "traced noisy: offset disks")
TRACED = [("B", "8", "DejaVuSans"), ("a", "g", "LiberationSans-Regular"), ("Q", "O", "FreeSerif"),
          ("R", "A", "FreeSans"), ("e", "c", "DejaVuSerif"), ("m", "n", "LiberationSerif-Regular")]


def traced_region(contours, res=400, noise_px=1.0, seed=0, box=None):
    """A region rasterised (even-odd), made jagged by scanner-like noise, and traced back with
    OpenCV: every contour, outer ones and holes (RETR_CCOMP)."""
    import cv2

    R = RegionRaster(contours, contours if box is None else box, res)
    img = R.fill(contours).astype(np.float32) * 255
    rng = np.random.default_rng(seed)
    field = cv2.GaussianBlur(img, (0, 0), noise_px) + rng.normal(0, 40 * noise_px, img.shape).astype(np.float32)
    binary = cv2.medianBlur((field > 127).astype(np.uint8) * 255, 3)
    found, _ = cv2.findContours(binary, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    step = (R.hi - R.lo) / res
    out = [R.lo + (c[:, 0, :].astype(float) + 0.5) * step for c in found if len(c) >= 8]
    assert out
    return out


def traced_pair(A, B, seed, res=400):
    """A and B printed on one canvas, scanned with noise and traced."""
    box = list(A) + list(B)
    return traced_region(A, res, box=box, seed=seed), traced_region(B, res, box=box, seed=seed + 1)


def look_pairs() -> dict:
    """name → (A, B), lists of contours (even-odd)."""
    pairs = {f"{a}→{b} ({font})": (glyph_contours(a, font), glyph_contours(b, font))
             for font, chars in GLYPHS.items() for a, b in chars}
    pairs.update({f"{a}→{b} ({font})": (text_contours(a, font), text_contours(b, font)) for a, b, font in WORDS})
    pairs.update({f"traced noisy: {a}→{b} ({font})": traced_pair(glyph_contours(a, font), glyph_contours(b, font), 40 + 2 * k)
                  for k, (a, b, font) in enumerate(TRACED)})
    silhouettes = traced_pairs()
    pairs.update({name: ([silhouettes[name][0]], [silhouettes[name][1]]) for name in SILHOUETTES})
    return pairs
