"""Glyph outlines from TrueType fonts as polygons, via fontTools. Fonts are named by file stem
(DejaVuSans, LiberationSerif-Regular, FreeSerif) under the Debian font folders, or by path."""

from __future__ import annotations

import os
from functools import lru_cache
from typing import List

import numpy as np

FONT_DIR = "/usr/share/fonts/truetype/dejavu"
# Searched in order for a font named by its file stem: DejaVu first (fonts-dejavu-core), then
# the other Debian TrueType families (fonts-liberation2, fonts-freefont-ttf, ...).
FONT_ROOTS = (FONT_DIR, "/usr/share/fonts/truetype", "/usr/share/fonts/opentype")


def font_path(name: str) -> str:
    if os.path.isabs(name) or os.sep in name:
        if not os.path.isfile(name):
            raise ValueError(f"font not found: {name}")
        return name
    for root in FONT_ROOTS:
        for folder, _, files in sorted(os.walk(root)) if os.path.isdir(root) else ():
            for ext in (".ttf", ".otf"):
                if name + ext in files:
                    return os.path.join(folder, name + ext)
    raise ValueError(f"font not found: {name}.ttf under {', '.join(FONT_ROOTS[1:])} "
                     "(Debian packages fonts-dejavu-core, fonts-liberation2, fonts-freefont-ttf)")


@lru_cache(maxsize=8)
def _font(path: str):
    from fontTools.ttLib import TTFont  # Debian: python3-fonttools

    return TTFont(path)


class _FlattenPen:
    """A fontTools pen that flattens quadratic and cubic segments into polylines."""

    def __init__(self, steps: int, glyph_set=None):
        self.steps = steps
        self.glyph_set = glyph_set
        self.contours: List[list] = []
        self._cur: list = []

    def moveTo(self, p):
        self._cur = [tuple(p)]

    def lineTo(self, p):
        self._cur.append(tuple(p))

    def _curve(self, pts):
        p0 = np.array(self._cur[-1], float)
        ctrl = np.array([p0] + [np.array(p, float) for p in pts])
        for t in np.linspace(0, 1, self.steps + 1)[1:]:
            c = ctrl.copy()
            while len(c) > 1:
                c = (1 - t) * c[:-1] + t * c[1:]
            self._cur.append(tuple(c[0]))

    def qCurveTo(self, *pts):
        # TrueType: implied on-curve points halfway between consecutive off-curve points.
        pts = list(pts)
        if pts[-1] is None:
            pts = pts[:-1]
        offs, end = pts[:-1], pts[-1]
        for k, off in enumerate(offs):
            nxt = end if k == len(offs) - 1 else tuple((np.array(off) + np.array(offs[k + 1])) / 2)
            self._curve([off, nxt])

    def curveTo(self, *pts):
        self._curve(list(pts))

    def closePath(self):
        if len(self._cur) > 1 and np.allclose(self._cur[0], self._cur[-1]):
            self._cur.pop()
        self.contours.append(self._cur)
        self._cur = []

    endPath = closePath

    def addComponent(self, glyph_name, transform):
        # Composite glyphs (accented letters): each component drawn through its transform.
        if self.glyph_set is None:
            raise ValueError("composite glyphs need the font's glyph set")
        from fontTools.pens.transformPen import TransformPen

        self.glyph_set[glyph_name].draw(TransformPen(self, transform))


def glyph_contours(char: str, font: str = "DejaVuSans", steps: int = 6) -> List[np.ndarray]:
    """All contours of a glyph, in font units scaled so that the em square is 1."""
    tt = _font(font_path(font))
    cmap = tt.getBestCmap()
    if ord(char) not in cmap:
        raise ValueError(f"{font} has no glyph for {char!r}")
    glyphs = tt.getGlyphSet()
    pen = _FlattenPen(steps, glyphs)
    glyphs[cmap[ord(char)]].draw(pen)
    scale = 1.0 / tt["head"].unitsPerEm
    return [np.array(c, float) * scale for c in pen.contours if len(c) >= 3]


def text_contours(text: str, font: str = "DejaVuSans", steps: int = 6) -> List[np.ndarray]:
    """All contours of a line of text, glyphs placed by their advance widths (no kerning), the
    em square 1 and the first glyph's origin at 0."""
    tt = _font(font_path(font))
    cmap = tt.getBestCmap()
    glyphs = tt.getGlyphSet()
    scale = 1.0 / tt["head"].unitsPerEm
    out, x = [], 0.0
    for char in text:
        if ord(char) not in cmap:
            raise ValueError(f"{font} has no glyph for {char!r}")
        name = cmap[ord(char)]
        pen = _FlattenPen(steps, glyphs)
        glyphs[name].draw(pen)
        out.extend(np.array(c, float) * scale + [x, 0.0] for c in pen.contours if len(c) >= 3)
        x += tt["hmtx"][name][0] * scale
    if not out:
        raise ValueError(f"{text!r} has no outlines in {font}")
    return out


def glyph_polygon(char: str, font: str = "DejaVuSans", steps: int = 6) -> np.ndarray:
    """The outline of a glyph with exactly one contour (no holes): (N,2)."""
    contours = glyph_contours(char, font, steps)
    if len(contours) != 1:
        raise ValueError(f"glyph {char!r} of {font} has {len(contours)} contours; one is needed (no holes)")
    return contours[0]
