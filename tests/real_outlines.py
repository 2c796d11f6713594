"""Outline pairs made the way users' outlines are made: traced with OpenCV from rasterised and
noisy images, jagged hand-drawn edges, combs and tentacles that stick into the other shape, long
slivers, and glyphs of the Liberation and FreeFont families. All are built here, in the tests.

Each pair is (A, B) in one frame. Traced pairs are rasterised on one canvas, so that their
overlap is that of the shapes drawn."""

from __future__ import annotations

import numpy as np

from coremorph.io.glyphs import glyph_polygon
from pairs2d import disk, rect, star, wavy_disk

CANVAS = 512  # pixels across the traced pictures


def heart(n=160, scale=1.0, offset=(0.0, 0.0)):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x = 16 * np.sin(th) ** 3
    y = 13 * np.cos(th) - 5 * np.cos(2 * th) - 2 * np.cos(3 * th) - np.cos(4 * th)
    return scale * np.c_[x, y] / 17.0 + offset


def comb(teeth=5, width=2.0, height=1.6, base=0.35, tooth=0.14, offset=(0.0, 0.0)):
    """A comb: a bar along the bottom with `teeth` thin teeth pointing up."""
    x0, y0 = -width / 2, -height / 2
    pts = [(x0, y0), (x0 + width, y0)]
    gap = (width - teeth * tooth) / (teeth - 1)
    xs = [x0 + width - k * (tooth + gap) for k in range(teeth)]
    for k, x in enumerate(xs):
        right, left = x, x - tooth
        if k == 0:
            pts += [(right, y0 + height), (left, y0 + height), (left, y0 + base)]
        elif k == teeth - 1:
            pts += [(right, y0 + base), (right, y0 + height), (left, y0 + height)]
        else:
            pts += [(right, y0 + base), (right, y0 + height), (left, y0 + height), (left, y0 + base)]
    return np.array(pts, float) + offset


def jellyfish(tentacles=5, n=400, offset=(0.0, 0.0)):
    """A dome with wavy tentacles hanging down from it, one outline."""
    dome = [(np.cos(a), 0.8 * np.sin(a)) for a in np.linspace(0, np.pi, n // 4)]
    pts = list(dome)
    xs = np.linspace(-0.85, 0.85, tentacles)
    half = 0.06
    for k, xc in enumerate(xs):  # left to right along the bottom
        length = 1.3 + 0.2 * np.sin(3 * k)
        ys = np.linspace(0, -length, n // (2 * tentacles))
        wave = 0.1 * np.sin(ys * 5 + k)
        if k == 0:
            pts.append((-1.0, 0.0))
        pts += [(xc - half + w, y) for w, y in zip(wave, ys)]
        pts += [(xc + half + w, y) for w, y in zip(wave[::-1], ys[::-1])][1:]
        if k + 1 < tentacles:
            pts.append((xc + half + 0.02, 0.0))
            pts.append(((xc + xs[k + 1]) / 2, 0.12))
            pts.append((xs[k + 1] - half - 0.02, 0.0))
    pts.append((1.0, 0.0))
    out = np.array(pts[1:], float)  # the dome's first point (1, 0) closes the loop
    keep = np.r_[True, np.linalg.norm(np.diff(out, axis=0), axis=1) > 1e-9]
    return out[keep] + offset


def hand(offset=(0.0, 0.0), scale=1.0):
    """A palm with four fingers and a thumb: rounded rectangles sticking out of a disk."""
    import cv2

    res = CANVAS
    img = np.zeros((res, res), np.uint8)
    to_px = lambda p: np.round((np.asarray(p) * 0.22 + 0.5) * res).astype(np.int32)
    cv2.circle(img, tuple(to_px((0, -0.4))), int(0.22 * res * 0.9), 255, -1)
    for k, angle in enumerate(np.radians([-30, -10, 10, 30])):
        base = np.array([0.0, -0.4])
        tip = base + 2.0 * np.array([np.sin(angle), np.cos(angle)])
        cv2.line(img, tuple(to_px(base)), tuple(to_px(tip)), 255, int(0.22 * res * 0.28))
        cv2.circle(img, tuple(to_px(tip)), int(0.22 * res * 0.14), 255, -1)
    cv2.line(img, tuple(to_px((0, -0.6))), tuple(to_px((-1.4, 0.2))), 255, int(0.22 * res * 0.3))
    outline = _largest_contour(img, simplify=0.75)
    return (outline / res - 0.5) / 0.22 * scale + offset


def _largest_contour(img, simplify=0.0):
    import cv2

    # Despeckle first, as tracing tools do (potrace's turd size): a 3×3 median removes one-pixel
    # burrs and bridges, whose contours would run out and back along themselves.
    img = cv2.medianBlur(img, 3)
    contours, _ = cv2.findContours(img, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    c = max(contours, key=cv2.contourArea)
    if simplify > 0:
        c = cv2.approxPolyDP(c, simplify, True)
    p = _without_spurs(c[:, 0, :].astype(float) + 0.5)
    # Image rows go down: flip y, so that counter-clockwise stays counter-clockwise.
    return np.c_[p[:, 0], CANVAS - p[:, 1]]


def _without_spurs(p):
    """The contour without the out-and-back runs that a pixel-wide spur leaves (a vertex whose
    neighbours coincide), and without any pixel it passes twice (a pinch: the smaller loop goes)."""
    changed = True
    while changed and len(p) > 3:
        changed = False
        same = np.all(np.roll(p, 1, 0) == np.roll(p, -1, 0), axis=1)
        if same.any():
            i = int(np.flatnonzero(same)[0])
            p = np.delete(p, [i, (i + 1) % len(p)], axis=0)
            changed = True
            continue
        seen = {}
        for k, q in enumerate(map(tuple, p)):
            if q in seen:
                j = seen[q]
                inner, outer = p[j:k], np.r_[p[k:], p[:j]]
                area = lambda r: abs(np.cross(r, np.roll(r, -1, 0)).sum())
                p = outer if area(outer) >= area(inner) else inner
                changed = True
                break
            seen[q] = k
    return p


def traced_pair(a, b, noise_px=0.0, simplify=0.0, seed=0, blur=True):
    """A and B rasterised on one canvas, made jagged by `noise_px` of pixel noise on their
    edges, and traced back with cv2.findContours (simplified by approxPolyDP by `simplify` px)."""
    import cv2

    rng = np.random.default_rng(seed)
    pts = np.vstack([a, b])
    lo, hi = pts.min(0), pts.max(0)
    scale = 0.8 * CANVAS / (hi - lo).max()
    centre = (lo + hi) / 2

    def to_px(p):
        q = (p - centre) * scale + CANVAS / 2
        return np.c_[q[:, 0], CANVAS - q[:, 1]]

    def trace(poly):
        img = np.zeros((CANVAS, CANVAS), np.uint8)
        cv2.fillPoly(img, [np.round(to_px(poly) * 16).astype(np.int32)], 255, cv2.LINE_8, shift=4)
        if noise_px > 0:
            # Scanner noise: a blurred edge plus per-pixel noise, thresholded again; the edge
            # then wanders by about noise_px pixels with single-pixel notches and burrs.
            field = cv2.GaussianBlur(img.astype(np.float32), (0, 0), noise_px)
            field += rng.normal(0, 40 * noise_px, img.shape).astype(np.float32)
            img = (field > 127).astype(np.uint8) * 255
        elif blur:
            img = (cv2.GaussianBlur(img.astype(np.float32), (0, 0), 0.7) > 127).astype(np.uint8) * 255
        # _largest_contour gives y up again: pixel units of the unflipped picture.
        return (_largest_contour(img, simplify) - CANVAS / 2) / scale + centre

    return trace(a), trace(b)


def jagged(poly, amplitude, seed=0, spacing=None):
    """A hand-drawn version of poly: resampled at `spacing` with alternating-sign zigzag noise of
    up to `amplitude` normal to the outline (halved until the outline does not cross itself,
    which it can at sharp corners)."""
    from polygon_metrics import self_intersects

    while True:
        q = _zigzag(poly, amplitude, seed, spacing)
        if not self_intersects(q):
            return q
        amplitude /= 2


def _zigzag(poly, amplitude, seed, spacing):
    rng = np.random.default_rng(seed)
    p = np.asarray(poly, float)
    seg = np.linalg.norm(np.roll(p, -1, 0) - p, axis=1)
    total = seg.sum()
    spacing = spacing or total / 300
    s = np.arange(0, total, spacing)
    cum = np.r_[0, np.cumsum(seg)]
    idx = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(p) - 1)
    lam = ((s - cum[idx]) / np.maximum(seg[idx], 1e-300))[:, None]
    q = p[idx] + lam * (np.roll(p, -1, 0)[idx] - p[idx])
    tangent = np.roll(p, -1, 0)[idx] - p[idx]
    normal = np.c_[-tangent[:, 1], tangent[:, 0]] / np.maximum(np.linalg.norm(tangent, axis=1), 1e-300)[:, None]
    sign = np.where(np.arange(len(q)) % 2 == 0, 1.0, -1.0)
    return q + (amplitude * sign * rng.uniform(0.3, 1.0, len(q)))[:, None] * normal


def ellipse(n, rx, ry, angle=0.0, offset=(0.0, 0.0)):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    p = np.c_[rx * np.cos(th), ry * np.sin(th)]
    c, s = np.cos(angle), np.sin(angle)
    return p @ np.array([[c, s], [-s, c]]) + offset


GLYPH_FONTS = ("LiberationSerif-Regular", "FreeSans")  # as drawn
TRACED_FONTS = ("LiberationSans-Regular", "FreeSerif")  # rasterised with noise and traced
GLYPH_PAIRS = (("C", "G"), ("L", "E"), ("I", "T"), ("h", "n"), ("r", "n"), ("f", "t"), ("F", "E"))


def glyph_pairs(fonts=GLYPH_FONTS):
    """Glyph pairs of two font families besides DejaVu."""
    return {f"{a}→{b} ({font})": (glyph_polygon(a, font), glyph_polygon(b, font)) for font in fonts for a, b in GLYPH_PAIRS}


def traced_glyph_pairs():
    """The same glyph pairs in two more fonts, printed, scanned with noise and traced."""
    return {f"traced noisy: {name}": traced_pair(a, b, noise_px=1.0, seed=20 + k)
            for k, (name, (a, b)) in enumerate(glyph_pairs(TRACED_FONTS).items())}


def traced_pairs():
    """Silhouettes traced from rasterised pictures, some with 1–2 px of scanner noise."""
    serif_c, serif_g = glyph_polygon("C", "LiberationSerif-Regular"), glyph_polygon("G", "LiberationSerif-Regular")
    return {
        "traced: disk→star": traced_pair(disk(200), star(7, 1.15, 0.6)),
        "traced noisy: disk→star": traced_pair(disk(200), star(7, 1.15, 0.6), noise_px=1.5, seed=1),
        "traced noisy: heart→jellyfish": traced_pair(heart(scale=2.0, offset=(0.0, -0.3)), jellyfish(offset=(0.0, -0.2)),
                                                     noise_px=1.0, seed=2),
        "traced: jellyfish→heart": traced_pair(jellyfish(offset=(0.0, -0.2)), heart(scale=2.0, offset=(0.0, -0.3))),
        "traced noisy: disk→hand": traced_pair(disk(200, 0.45, (0.0, -0.4)), hand(), noise_px=1.5, seed=3),
        "traced: hand→disk": traced_pair(hand(), disk(200, 0.5, (0.1, -0.3)), simplify=0.75),
        "traced noisy: C→G (Liberation Serif)": traced_pair(serif_c, serif_g, noise_px=1.0, seed=4),
        "traced: h→n (FreeSerif)": traced_pair(glyph_polygon("h", "FreeSerif"), glyph_polygon("n", "FreeSerif"), simplify=0.5),
        "traced noisy: r→n (Liberation Sans)": traced_pair(glyph_polygon("r", "LiberationSans-Regular"),
                                                           glyph_polygon("n", "LiberationSans-Regular"), noise_px=1.0, seed=14),
        "traced noisy: square→comb": traced_pair(rect(-0.9, -0.6, 0.9, 1.2), comb(), noise_px=1.0, seed=15),
        "traced noisy: flower→flower": traced_pair(wavy_disk(300, 1.0, 5, 0.2),
                                                   wavy_disk(300, 1.0, 7, 0.18, (0.35, 0.0), 0.4), noise_px=2.0, seed=5),
        "traced noisy: offset disks": traced_pair(disk(200), disk(200, 1.0, (0.6, 0.0)), noise_px=2.0, seed=6),
        "traced noisy: disk→jellyfish": traced_pair(disk(200, 1.2, (0.0, -0.7)), jellyfish(7, offset=(0.0, -0.2)),
                                                    noise_px=1.0, seed=7),
        "traced: square→heart": traced_pair(rect(-0.8, -0.8, 0.8, 0.8), heart(offset=(0.4, 0.3)), simplify=1.0),
        "jagged: disk→star": (jagged(disk(200), 0.02, 8), jagged(star(7, 1.15, 0.6), 0.02, 9)),
        "jagged: heart→disk": (jagged(heart(), 0.015, 10), disk(120, 0.8, (0.4, 0.2))),
        "jagged: flower→disk": (jagged(wavy_disk(300, 1.0, 6, 0.25), 0.02, 11), disk(64, 0.9, (0.5, 0.1))),
        "jagged: two squares": (jagged(rect(0, 0, 4, 4), 0.06, 12), jagged(rect(2, 2, 6, 6), 0.06, 13)),
        "jagged: L→E (FreeSans)": (jagged(glyph_polygon("L", "FreeSans"), 0.004, 17, 0.004),
                                   jagged(glyph_polygon("E", "FreeSans"), 0.004, 18, 0.004)),
        "jagged: square→comb": (jagged(rect(-0.9, -0.6, 0.9, 1.2), 0.01, 19), comb()),
    }


def wrapping_pairs():
    """Parts that wrap around thin core protrusions, and long thin slivers."""
    return {
        "tentacles: heart→jellyfish": (heart(scale=2.0, offset=(0.0, -0.3)), jellyfish(offset=(0.0, -0.2))),
        "tentacles: disk→jellyfish": (disk(160, 1.2, (0.0, -0.7)), jellyfish(7, offset=(0.0, -0.2))),
        "comb: square→comb": (rect(-0.9, -0.6, 0.9, 1.2), comb()),
        "comb: comb→square": (comb(7, 2.4), rect(-1.3, -0.6, 1.3, 1.0)),
        "fingers: disk→hand": (disk(120, 0.45, (0.0, -0.4)), hand()),
        "slivers: crossing ellipses": (ellipse(200, 2.0, 0.08), ellipse(200, 2.0, 0.08, np.radians(8))),
        "slivers: thin blade→disk": (ellipse(300, 2.5, 0.05, 0.0, (1.5, 0.0)), disk(120, 0.6)),
    }


def single_core(pairs):
    import coremorph

    return {n: p for n, p in pairs.items() if coremorph.morph_polygons(*p).info.core_components == 1}


def real_pairs():
    return {**traced_pairs(), **traced_glyph_pairs(), **wrapping_pairs(), **glyph_pairs()}
