"""Measurements on 2D frames for the tests: Hausdorff distance, self-intersection, and
rasterized areas under the nonzero fill rule."""

from __future__ import annotations

import numpy as np


def _segments(poly: np.ndarray):
    a = np.asarray(poly, float)
    return a, np.roll(a, -1, axis=0)


def point_to_polygon_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of each point (P,2) to the boundary of poly (N,2)."""
    a, b = _segments(poly)
    d = b - a
    len2 = np.maximum((d * d).sum(1), 1e-300)
    out = np.empty(len(points))
    for start in range(0, len(points), 2048):
        p = points[start:start + 2048, None, :]
        u = np.clip(((p - a) * d).sum(2) / len2, 0.0, 1.0)
        q = a + u[..., None] * d
        out[start:start + 2048] = np.sqrt(((p - q) ** 2).sum(2)).min(1)
    return out


def boundary_samples(poly: np.ndarray, per_edge: int = 8) -> np.ndarray:
    a, b = _segments(poly)
    u = np.linspace(0, 1, per_edge, endpoint=False)
    return (a[:, None, :] + u[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)


def hausdorff(p: np.ndarray, q: np.ndarray, per_edge: int = 8) -> float:
    """Two-sided Hausdorff distance between polygon boundaries, sampled along every edge."""
    return float(max(point_to_polygon_distance(boundary_samples(p, per_edge), q).max(),
                     point_to_polygon_distance(boundary_samples(q, per_edge), p).max()))


def diag(*polys) -> float:
    pts = np.vstack(polys)
    return float(np.linalg.norm(pts.max(0) - pts.min(0)))


def self_intersects(poly: np.ndarray, tol: float = 1e-12) -> bool:
    """True if two non-adjacent edges cross properly (zero-length edges are ignored)."""
    p = np.asarray(poly, float)
    keep = np.r_[True, np.linalg.norm(np.diff(p, axis=0), axis=1) > tol]
    p = p[keep]
    if len(p) > 1 and np.linalg.norm(p[0] - p[-1]) <= tol:
        p = p[:-1]
    n = len(p)
    if n < 4:
        return False
    a, b = _segments(p)
    scale = max(1.0, float(np.abs(p).max()))
    eps = tol * scale * scale

    def orient(o, s, t):
        return (s[..., 0] - o[..., 0]) * (t[..., 1] - o[..., 1]) - (s[..., 1] - o[..., 1]) * (t[..., 0] - o[..., 0])

    idx = np.arange(n)
    for i in range(n):
        j = idx[(idx > i + 1) & ~((i == 0) & (idx == n - 1))]
        if not len(j):
            continue
        d1 = orient(a[i], b[i], a[j])
        d2 = orient(a[i], b[i], b[j])
        d3 = orient(a[j], b[j], a[i][None])
        d4 = orient(a[j], b[j], b[i][None])
        if np.any((d1 * d2 < -eps) & (d3 * d4 < -eps)):
            return True
    return False


def raster_nonzero(poly: np.ndarray, lo, hi, res: int) -> np.ndarray:
    """Pixel centres of a res×res grid over [lo, hi] inside poly under the nonzero rule."""
    return raster_winding(poly, lo, hi, res) != 0


def raster_winding(poly: np.ndarray, lo, hi, res: int) -> np.ndarray:
    """The winding number of poly at the pixel centres of a res×res grid over [lo, hi]."""
    ys = lo[1] + (np.arange(res) + 0.5) * (hi[1] - lo[1]) / res
    xs = lo[0] + (np.arange(res) + 0.5) * (hi[0] - lo[0]) / res
    a, b = _segments(poly)
    winding = np.zeros((res, res), np.int32)
    for y_index, y in enumerate(ys):
        up = (a[:, 1] <= y) & (b[:, 1] > y)
        down = (b[:, 1] <= y) & (a[:, 1] > y)
        cross = up | down
        if not cross.any():
            continue
        aa, bb = a[cross], b[cross]
        x_at = aa[:, 0] + (y - aa[:, 1]) * (bb[:, 0] - aa[:, 0]) / (bb[:, 1] - aa[:, 1])
        sign = np.where(up[cross], 1, -1)
        # winding(x) = sum of signs of crossings to the right of x
        order = np.argsort(x_at)
        x_sorted, s_sorted = x_at[order], sign[order]
        suffix = np.r_[np.cumsum(s_sorted[::-1])[::-1], 0]
        winding[y_index] = suffix[np.searchsorted(x_sorted, xs)]
    return winding


def frame_areas(frame, A, B, res: int = 400):
    """(area outside A∪B / area(A∪B), uncovered area of C / area(C)) for one frame."""
    m = frame_measures(frame, A, B, res)
    return m["outside"], m["uncovered"]


def frame_measures(frame, A, B, res: int = 300) -> dict:
    """The issue-7 measures of one frame, on a res×res raster of the pair's bounding box:
    outside = area of the frame outside A∪B / area(A∪B); uncovered = area of C = A∩B not
    covered / area(C); fold = area the frame winds around backwards or more than once (nonzero
    rule) / area of the frame. Frames are counter-clockwise, so covered means winding 1."""
    pts = np.vstack([A, B, frame])
    lo, hi = pts.min(0), pts.max(0)
    pad = 1e-3 * (hi - lo).max()
    lo, hi = lo - pad, hi + pad
    ra, rb = raster_nonzero(A, lo, hi, res), raster_nonzero(B, lo, hi, res)
    w = raster_winding(frame, lo, hi, res)
    covered, union, core = w != 0, ra | rb, ra & rb
    return {
        "outside": float((covered & ~union).sum()) / max(union.sum(), 1),
        "uncovered": float((core & ~covered).sum()) / max(core.sum(), 1),
        "fold": float(((w != 0) & (w != 1)).sum()) / max(covered.sum(), 1),
    }
