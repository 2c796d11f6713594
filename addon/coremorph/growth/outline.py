"""Planar outlines from mesh-like data: boundary loops, plane fitting, hole detection.

Pure numpy (no bpy) so plain-Python tests can exercise what the Blender operator uses.
"""

from __future__ import annotations

from typing import List, NamedTuple, Optional, Tuple

import numpy as np

from .. import _native


class Plane(NamedTuple):
    origin: np.ndarray  # (3,)
    u: np.ndarray  # (3,) in-plane x axis
    v: np.ndarray  # (3,) in-plane y axis
    normal: np.ndarray  # (3,)

    def to_2d(self, points: np.ndarray) -> np.ndarray:
        d = np.asarray(points, float) - self.origin
        return np.c_[d @ self.u, d @ self.v]

    def to_3d(self, points2d: np.ndarray) -> np.ndarray:
        p = np.asarray(points2d, float)
        return self.origin + p[..., :1] * self.u + p[..., 1:2] * self.v

    def distances(self, points: np.ndarray) -> np.ndarray:
        return np.abs((np.asarray(points, float) - self.origin) @ self.normal)


def fit_plane(points: np.ndarray) -> Plane:
    """Least-squares plane through (N,3) points, with a basis that keeps the XY plane as is.

    The normal points along the positive side of its dominant axis; u follows the world X
    axis (Y when the normal is close to X), so shapes drawn in the XY plane keep their x, y.
    """
    pts = np.asarray(points, float)
    centroid = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centroid, full_matrices=False)
    n = vt[-1]
    n = n / np.linalg.norm(n)
    if n[np.argmax(np.abs(n))] < 0:
        n = -n
    axis = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    u = axis - (axis @ n) * n
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    # Snap an axis-aligned plane exactly, so that coordinates round-trip without error.
    for k in range(3):
        if np.allclose(np.abs(n), np.eye(3)[k], atol=1e-12):
            n = np.eye(3)[k] * np.sign(n[k])
            u = np.round(u)
            v = np.cross(n, u)
            origin = np.zeros(3)
            origin[k] = centroid[k]
            return Plane(origin, u, v, n)
    return Plane(centroid, u, v, n)


def boundary_edges(loop_start: np.ndarray, loop_total: np.ndarray, loop_verts: np.ndarray) -> np.ndarray:
    """Directed edges (E,2) used by exactly one face, in their faces' winding."""
    loop_start = np.asarray(loop_start, np.int64)
    loop_total = np.asarray(loop_total, np.int64)
    loop_verts = np.asarray(loop_verts, np.int64)
    if not len(loop_start):
        return np.zeros((0, 2), np.int64)
    nxt = np.arange(len(loop_verts)) + 1
    last = loop_start + loop_total - 1
    nxt[last] = loop_start
    edges = np.c_[loop_verts, loop_verts[nxt]]
    # One int64 key per undirected edge: 1-D unique is far faster than unique(axis=0).
    lo, hi = edges.min(axis=1), edges.max(axis=1)
    key = lo * (int(hi.max()) + 1) + hi
    _, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    return edges[counts[inverse] == 1]


def closed_loops(edges: np.ndarray) -> Tuple[List[np.ndarray], int]:
    """Chains edges into closed loops of vertex indices; returns (loops, open chain count).

    Edges may be directed (face boundaries) or not (curve wires): each vertex of a loop must
    have exactly two incident edges.
    """
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    if not len(edges):
        return [], 0
    adjacency = {}
    for a, b in edges.tolist():
        adjacency.setdefault(a, []).append(b)
        adjacency.setdefault(b, []).append(a)
    seen = set()
    loops, open_chains = [], 0
    for start in adjacency:
        if start in seen:
            continue
        # Walk the component; it is a loop if every vertex has degree 2 and we return.
        component = [start]
        seen.add(start)
        prev, cur = None, start
        closed = False
        while True:
            nbrs = adjacency[cur]
            if len(nbrs) != 2:
                break
            nxt = nbrs[0] if nbrs[0] != prev else nbrs[1]
            if nbrs[0] == nbrs[1]:
                nxt = nbrs[0]
            if nxt == start:
                closed = True
                break
            if nxt in seen:
                break
            seen.add(nxt)
            component.append(nxt)
            prev, cur = cur, nxt
        stack = [v for v in component]
        while stack:  # mark the rest of a broken component as seen
            for w in adjacency[stack.pop()]:
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        if closed and len(component) >= 3:
            loops.append(np.array(component))
        else:
            open_chains += 1
    return loops, open_chains


def signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def point_in_polygon(p: np.ndarray, poly: np.ndarray) -> bool:
    x, y = p
    a, b = poly, np.roll(poly, -1, axis=0)
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.count_nonzero(crosses & (xs > x)) % 2)


def select_outline(loops2d: List[np.ndarray], name: str) -> Tuple[np.ndarray, Optional[str]]:
    """The one outline of a shape: refuses holes, keeps the largest of separate pieces.

    Returns (polygon (N,2), warning or None).
    """
    if not loops2d:
        raise ValueError(f"{name} has no closed outline")
    areas = [abs(signed_area(l)) for l in loops2d]
    order = np.argsort(areas)[::-1]
    biggest = loops2d[order[0]]
    for k in order[1:]:
        if point_in_polygon(loops2d[k][0], biggest):
            raise ValueError(f"{name} is a polygon with holes, which growth morphs do not support yet")
    warning = None
    if len(loops2d) > 1:
        warning = f"{name} has {len(loops2d)} separate outlines; using the largest"
    return biggest, warning


VIEWS = {"front": (0, 1), "side": (2, 1), "top": (0, 2)}  # (horizontal axis, vertical axis)


def silhouette(vertices, triangles, view: str = "front", resolution: int = 512, tolerance: float = 0.5) -> np.ndarray:
    """The outline (N, 2) of a mesh seen along an axis: front looks along -z (x, y), side along
    -x (z, y), top along -y (x, z). The projected triangles are rasterised with `resolution`
    cells on the longer side, traced, and simplified to within `tolerance` cells; holes are
    ignored and the largest outer outline is kept. Useful as a 2D shape for morph_polygons."""
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r} (expected one of {', '.join(VIEWS)})")
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"vertices must be a (V, 3) array, got shape {v.shape}")
    h, w = VIEWS[view]
    return _native.silhouette(np.ascontiguousarray(v[:, [h, w]]), np.asarray(triangles),
                            resolution=int(resolution), tolerance=float(tolerance))
