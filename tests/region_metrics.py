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
