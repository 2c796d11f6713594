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


def wavy_disk(n, radius, waves, amplitude, offset=(0.0, 0.0), phase=0.0):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    r = radius * (1 + amplitude * np.sin(waves * th))
    return np.c_[r * np.cos(th), r * np.sin(th)] + offset


def crescent(n=64, r_outer=1.3, centre=(0.5, 0.0), r_cut=1.0, cut_centre=(0.95, 0.0)):
    """The outer disk minus the cut disk: a crescent that opens to the right."""
    outer, cut = np.asarray(centre, float), np.asarray(cut_centre, float)
    d = np.linalg.norm(cut - outer)
    phi = np.arccos(np.clip((d * d + r_outer * r_outer - r_cut * r_cut) / (2 * d * r_outer), -1, 1))
    a = np.linspace(phi, 2 * np.pi - phi, n)  # counter-clockwise over the left side
    arc_out = outer + r_outer * np.c_[np.cos(a), np.sin(a)]
    top, bottom = arc_out[0] - cut, arc_out[-1] - cut
    b_top = np.arctan2(top[1], top[0]) % (2 * np.pi)
    b_bottom = np.arctan2(bottom[1], bottom[0]) % (2 * np.pi)
    b = np.linspace(b_bottom, b_top, n)[1:-1]  # back over the cut circle's left side, clockwise
    return np.r_[arc_out, cut + r_cut * np.c_[np.cos(b), np.sin(b)]]


def crescent_pairs():
    """Parts that wrap around the core (crescents) and parts with several lobes."""
    return {
        "crescents: offset disks": (disk(64), disk(64, 1.0, (0.6, 0.0))),
        "crescent wrapping the core": (disk(48, 0.8), crescent()),
        "two squares": (rect(0, 0, 4, 4), rect(2, 2, 6, 6)),
        "lobed part: flower→disk": (wavy_disk(180, 1.0, 6, 0.25), disk(64, 0.9, (0.5, 0.1))),
        "lobed parts: flower→flower": (wavy_disk(180, 1.0, 5, 0.2), wavy_disk(180, 1.0, 7, 0.18, (0.35, 0.0), 0.4)),
    }


def dense_pairs():
    """Outlines with thousands of vertices (harmonic growing meshes their parts thinned)."""
    return {
        "dense crescent (2×3000)": (disk(3000), disk(3000, 1.0, (0.6, 0.0))),
        "dense lobes (4000 + 4000)": (wavy_disk(4000, 1.0, 7, 0.15),
                                       np.c_[1.0, 0.8] * wavy_disk(4000, 1.0, 5, 0.2, phase=0.3) + [0.5, 0.0]),
        "dense wrapped crescent (1500 + 3000)": (disk(1500, 0.8), crescent(1500)),
    }


def _normalised(outline):
    lo, hi = outline.min(0), outline.max(0)
    return (outline - (lo + hi) / 2) / (hi - lo)[1]


def silhouette_pairs(shared_data_dir):
    """Real silhouettes traced from the shared meshes (head scan, blobby, eight), scaled to unit
    height and placed so that they overlap. Empty when the shared data is absent."""
    import os

    import coremorph
    from coremorph.growth.outline import silhouette

    meshes = {}
    for name in ("head", "blobby", "eight"):
        path = os.path.join(shared_data_dir, "meshes", f"{name}.off")
        if not os.path.isfile(path):
            return {}
        meshes[name] = coremorph.read_mesh(path)

    def outline(name, view):
        return _normalised(silhouette(*meshes[name], view=view, resolution=400, tolerance=0.75))

    return {
        "silhouettes: head profile→blobby": (outline("head", "side"), outline("blobby", "side") * 0.9 + [0.15, 0.0]),
        "silhouettes: head front→eight": (outline("head", "front"), outline("eight", "front") * 0.8 + [0.1, -0.05]),
        "silhouettes: blobby→head top": (outline("blobby", "front"), outline("head", "top") * 0.9 + [0.1, 0.1]),
    }
