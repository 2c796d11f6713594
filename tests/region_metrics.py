"""Measurements on the frames of region growth, on a raster: the inputs' even-odd fill from the
winding numbers of their contours, and a frame's coverage from the winding numbers of its
triangles' boundaries (a counter-clockwise triangle adds 1 inside itself, a flipped one −1)."""

from __future__ import annotations

import numpy as np

from polygon_metrics import raster_winding_segments


def contour_segments(contours):
    a = np.vstack([np.asarray(c, float) for c in contours])
    b = np.vstack([np.roll(np.asarray(c, float), -1, axis=0) for c in contours])
    return a, b


def triangle_segments(vertices, triangles):
    v = np.asarray(vertices, float)
    t = np.asarray(triangles)
    a = v[t].reshape(-1, 2)
    b = v[t[:, [1, 2, 0]]].reshape(-1, 2)
    return a, b


class RegionRaster:
    """Regions A and B (lists of contours, even-odd) rasterised once on their padded box."""

    def __init__(self, A, B, res: int = 400, pad: float = 0.02):
        pts = np.vstack([np.asarray(c, float) for c in list(A) + list(B)])
        lo, hi = pts.min(0), pts.max(0)
        margin = pad * (hi - lo).max()
        side = (hi - lo).max() + 2 * margin
        centre = 0.5 * (lo + hi)
        self.lo, self.hi, self.res = centre - side / 2, centre + side / 2, res
        self.a = self.fill(A)
        self.b = self.fill(B)
        self.core, self.union = self.a & self.b, self.a | self.b

    def fill(self, contours) -> np.ndarray:
        """Even-odd fill of contours."""
        return (raster_winding_segments(*contour_segments(contours), self.lo, self.hi, self.res) % 2) != 0

    def coverage(self, vertices, triangles) -> np.ndarray:
        return raster_winding_segments(*triangle_segments(vertices, triangles), self.lo, self.hi, self.res)

    def measures(self, vertices, triangles) -> dict:
        """outside: frame area outside A∪B / area(A∪B); uncovered: area of C = A∩B the frame
        misses / area(C); fold: area covered other than once (twice, or backwards) / frame area."""
        w = self.coverage(vertices, triangles)
        covered = w != 0
        return {
            "outside": float((covered & ~self.union).sum()) / max(int(self.union.sum()), 1),
            "uncovered": float((self.core & ~covered).sum()) / max(int(self.core.sum()), 1),
            "fold": float(((w != 0) & (w != 1)).sum()) / max(int(covered.sum()), 1),
            "covered": covered,
        }


# The look of a frame: how much its outline turns, and specks. Both read a mask of a raster
# (rows up), as the frames are seen.

def outline_turning(mask: np.ndarray, simplify_px: float = 1.5) -> float:
    """Total absolute turning (radians) of every contour of a mask, outer ones and holes, traced
    with OpenCV and simplified to `simplify_px` pixels (Douglas–Peucker), so that only corners and
    notches a viewer sees count. A closed contour turns at least 2π, however small."""
    import cv2

    found, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    total = 0.0
    for c in found:
        p = cv2.approxPolyDP(c, simplify_px, True)[:, 0, :].astype(float)
        if len(p) < 3:
            total += 2 * np.pi
            continue
        d = np.roll(p, -1, 0) - p
        heading = np.arctan2(d[:, 1], d[:, 0])
        turn = np.angle(np.exp(1j * (np.roll(heading, -1) - heading)))
        total += max(2 * np.pi, float(np.abs(turn).sum()))
    return total


def _components(mask, connectivity):
    from scipy import ndimage

    structure = np.ones((3, 3), bool) if connectivity == 8 else None
    return ndimage.label(mask, structure=structure)


def _holes(mask):
    """Labels of the bounded components of the complement (4-connected, the dual of 8)."""
    labels, n = _components(~mask, 4)
    border = set(np.unique(np.r_[labels[0], labels[-1], labels[:, 0], labels[:, -1]])) - {0}
    keep = np.zeros(n + 1, bool)
    keep[1:] = True
    keep[list(border)] = False
    return np.where(keep[labels], labels, 0)


def specks(covered: np.ndarray, raster: "RegionRaster", min_px: int = 3) -> dict:
    """Components and holes of a frame's mask, of at least min_px pixels, that neither A, B nor
    A∩B has: a component is accounted for if it holds core, or lies in a component of A or of B
    that holds no core (an island of one side, which grows from or shrinks to a seed); a hole is
    accounted for if it meets a hole of A, of B or of A∩B. pockets: how many of those holes hold
    a pocket of A∪B (a hole of the union that neither input has)."""
    a, b, core = raster.a, raster.b, raster.core
    islands = np.zeros_like(covered)
    for side in (a, b):
        labels, n = _components(side, 8)
        with_core = np.zeros(n + 1, bool)
        with_core[np.unique(labels[side & core])] = True
        islands |= (labels > 0) & ~with_core[labels]
    labels, n = _components(covered, 8)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    holds_core = np.zeros(n + 1, bool)
    holds_core[np.unique(labels[core])] = True
    outside_islands = np.zeros(n + 1, bool)
    outside_islands[np.unique(labels[covered & ~islands])] = True
    pieces = [k for k in range(1, n + 1) if sizes[k] >= min_px and not holds_core[k] and outside_islands[k]]
    known = (_holes(a) > 0) | (_holes(b) > 0) | (_holes(core) > 0)
    hole_labels = _holes(covered)
    hole_sizes = np.bincount(hole_labels.ravel())
    met = set(np.unique(hole_labels[known]).tolist()) - {0}
    holes = [k for k in range(1, len(hole_sizes)) if hole_sizes[k] >= min_px and k not in met]
    # Of those, the ones that hold a pocket of A∪B: outside both, enclosed by the two together.
    pockets = set(np.unique(hole_labels[_holes(raster.union) > 0]).tolist())
    return {"pieces": len(pieces), "holes": len(holes), "pockets": sum(k in pockets for k in holes),
            "pixels": int(sum(sizes[k] for k in pieces) + sum(hole_sizes[k] for k in holes))}


class FrameLook:
    """The look measures of a pair's frames: turning on a `turning_res` raster against the
    blend of the inputs' turning, and specks on a `speck_res` raster."""

    def __init__(self, A, B, turning_res: int = 1000, speck_res: int = 600, simplify_px: float = 1.5):
        self.fine = RegionRaster(A, B, turning_res)
        self.coarse = RegionRaster(A, B, speck_res)
        self.simplify_px = simplify_px
        self.turning_a = outline_turning(self.fine.a, simplify_px)
        self.turning_b = outline_turning(self.fine.b, simplify_px)

    def turning_ratio(self, vertices, triangles, t: float) -> float:
        """The frame's turning over (1 − t)·T(A) + t·T(B)."""
        shown = self.fine.coverage(vertices, triangles) != 0
        return outline_turning(shown, self.simplify_px) / ((1 - t) * self.turning_a + t * self.turning_b)

    def specks(self, vertices, triangles) -> dict:
        return specks(self.coarse.coverage(vertices, triangles) != 0, self.coarse)
