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


def near_edge_distance(points: np.ndarray, poly: np.ndarray, k: int = 24) -> np.ndarray:
    """Distance of each point to the boundary of poly, in linear-logarithmic time (frames have
    10⁵ vertices): every edge is sampled at most a median edge length apart, and each point is
    measured against the edges of its k nearest samples. A point on an edge has one of that
    edge's samples within half the spacing, so only many closer samples of other edges could
    crowd it out, and the answer is never less than the true distance."""
    from scipy.spatial import cKDTree  # Debian: python3-scipy

    a, b = _segments(poly)
    length = np.linalg.norm(b - a, axis=1)
    spacing = max(float(np.median(length)), 1e-300)
    pieces = np.maximum(1, np.ceil(length / spacing).astype(np.int64))
    edge = np.repeat(np.arange(len(a)), pieces)
    frac = (np.arange(pieces.sum()) - np.repeat(np.cumsum(pieces) - pieces, pieces) + 0.5) / np.repeat(pieces, pieces)
    samples = a[edge] + frac[:, None] * (b - a)[edge]
    k = min(k, len(samples))
    _, idx = cKDTree(samples).query(points, k=k)
    idx = edge[idx.reshape(len(points), k)]
    pa, pb = a[idx], b[idx]
    d = pb - pa
    len2 = np.maximum((d * d).sum(2), 1e-300)
    u = np.clip(((points[:, None, :] - pa) * d).sum(2) / len2, 0.0, 1.0)
    q = pa + u[..., None] * d
    return np.sqrt(((points[:, None, :] - q) ** 2).sum(2)).min(1)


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
    return raster_winding_segments(*_segments(poly), lo, hi, res)


def raster_winding_segments(a: np.ndarray, b: np.ndarray, lo, hi, res: int) -> np.ndarray:
    """The winding number of the closed curves made of segments a→b (each (S,2)) at the pixel
    centres of a res×res grid over [lo, hi].

    Each edge adds its sign (+1 upward) to every pixel centre left of where it crosses that
    centre's row: per crossing one entry in a difference table, summed from the right."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    step = (hi - lo) / res
    # Rows in pixel units: centre k sits at k + 0.5.
    ay, by = (a[:, 1] - lo[1]) / step[1] - 0.5, (b[:, 1] - lo[1]) / step[1] - 0.5
    ax, bx = (a[:, 0] - lo[0]) / step[0] - 0.5, (b[:, 0] - lo[0]) / step[0] - 0.5
    up = ay <= by
    y0, y1 = np.where(up, ay, by), np.where(up, by, ay)
    # Rows k with y0 <= k < y1 (half-open, as a crossing rule must be).
    k0 = np.clip(np.ceil(y0), 0, res).astype(np.int64)
    k1 = np.clip(np.ceil(y1), 0, res).astype(np.int64)
    count = np.maximum(k1 - k0, 0)
    edge = np.repeat(np.arange(len(a)), count)
    row = np.repeat(k0, count) + (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count))
    # The crossing is computed from the lower end, so that an edge and its reverse (two
    # triangles' shared edge) cross every row at the same x and cancel exactly.
    lx, ly = np.where(up, ax, bx)[edge], np.where(up, ay, by)[edge]
    hx, hy = np.where(up, bx, ax)[edge], np.where(up, by, ay)[edge]
    t = (row - ly) / (hy - ly)
    x = lx + t * (hx - lx)
    sign = np.where(by[edge] > ay[edge], 1, -1)
    # Pixel centres j < x get the sign: j <= ceil(x) - 1.
    col = np.clip(np.ceil(x), 0, res).astype(np.int64)
    table = np.zeros((res, res + 1), np.int32)
    np.add.at(table, (row, col), sign)
    # Centre j's winding: the entries of columns after j (col = ceil(x) > j means x > j).
    return np.cumsum(table[:, ::-1], axis=1)[:, ::-1][:, 1:].astype(np.int32)


def frame_areas(frame, A, B, res: int = 400):
    """(area outside A∪B / area(A∪B), uncovered area of C / area(C)) for one frame."""
    m = frame_measures(frame, A, B, res)
    return m["outside"], m["uncovered"]


class Raster:
    """A pair's bounding box (with `extra` points, padded by `pad` of its size) and A, B and
    their core rasterised on it once, to measure many frames of the pair."""

    def __init__(self, A, B, res: int = 300, pad: float = 0.05, extra=None):
        pts = np.vstack([A, B] + ([extra] if extra is not None else []))
        lo, hi = pts.min(0), pts.max(0)
        margin = pad * (hi - lo).max()
        self.lo, self.hi, self.res = lo - margin, hi + margin, res
        self.a, self.b = raster_nonzero(A, self.lo, self.hi, res), raster_nonzero(B, self.lo, self.hi, res)
        self.core, self.union = self.a & self.b, self.a | self.b

    def winding(self, frame):
        return raster_winding(frame, self.lo, self.hi, self.res)

    def measures(self, frame) -> dict:
        """outside = area of the frame outside A∪B / area(A∪B); uncovered = area of C = A∩B not
        covered / area(C); fold = area the frame winds around backwards or more than once
        (nonzero rule) / area of the frame. Frames are counter-clockwise: covered is winding 1."""
        w = self.winding(frame)
        covered = w != 0
        return {
            "outside": float((covered & ~self.union).sum()) / max(self.union.sum(), 1),
            "uncovered": float((self.core & ~covered).sum()) / max(self.core.sum(), 1),
            "fold": float(((w != 0) & (w != 1)).sum()) / max(covered.sum(), 1),
        }


def frame_measures(frame, A, B, res: int = 300) -> dict:
    """The measures of one frame (Raster.measures), on a res×res raster of the box of the pair
    and the frame."""
    return Raster(A, B, res, pad=1e-3, extra=frame).measures(frame)
