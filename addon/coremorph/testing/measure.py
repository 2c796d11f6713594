"""Measurements on meshes: surface sampling, Hausdorff distance, self-intersections."""

from __future__ import annotations

import numpy as np

from .. import _native


def sample_surface(vertices, triangles, count: int, seed: int = 0) -> np.ndarray:
    """`count` points spread over the surface by area, plus every vertex: (count + V, 3)."""
    v = np.asarray(vertices, float)
    f = np.asarray(triangles, np.int64)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    if area.sum() <= 0:
        return v.copy()
    rng = np.random.default_rng(seed)
    pick = rng.choice(len(f), size=count, p=area / area.sum())
    r1, r2 = rng.random(count), rng.random(count)
    s = np.sqrt(r1)
    pts = (1 - s)[:, None] * a[pick] + (s * (1 - r2))[:, None] * b[pick] + (s * r2)[:, None] * c[pick]
    return np.vstack([pts, v])


def closest_points(mesh, points) -> np.ndarray:
    """Closest points (P,3) on the surface of mesh = (V,F)."""
    v, f = mesh
    return _native.closest_points((np.asarray(v, float), np.asarray(f, np.int64)), np.asarray(points, float))


def hausdorff(mesh_a, mesh_b, samples: int = 20000) -> float:
    """Two-sided Hausdorff distance between two surfaces, by dense surface sampling."""
    pa = sample_surface(*mesh_a, samples)
    pb = sample_surface(*mesh_b, samples, seed=1)
    da = np.linalg.norm(closest_points(mesh_b, pa) - pa, axis=1).max()
    db = np.linalg.norm(closest_points(mesh_a, pb) - pb, axis=1).max()
    return float(max(da, db))


def points_inside(mesh, points) -> np.ndarray:
    """For each point (P,3): strictly inside the closed mesh (V,F)."""
    v, f = mesh
    return _native.points_inside((np.asarray(v, float), np.asarray(f, np.int64)), np.asarray(points, float))


def share_outside_union(points, mesh_a, mesh_b, tol: float) -> float:
    """Share of points more than tol outside the solid A∪B."""
    pts = np.asarray(points, float)
    inside = points_inside(mesh_a, pts) | points_inside(mesh_b, pts)
    near = (np.linalg.norm(closest_points(mesh_a, pts) - pts, axis=1) <= tol) | \
           (np.linalg.norm(closest_points(mesh_b, pts) - pts, axis=1) <= tol)
    return float(np.mean(~(inside | near)))


def self_intersecting_pairs(vertices, triangles) -> int:
    """Intersecting face pairs, counting neither adjacent nor collapsed faces."""
    return int(_native.self_intersecting_pairs((np.asarray(vertices, float), np.asarray(triangles, np.int64))))


def soup_crossing_faces(vertices, triangles) -> int:
    """Faces of a triangle soup (a frame) that cross another; welded by position first, so that
    neighbours that share positions only are not counted, nor collapsed faces."""
    return int(_native.soup_crossing_faces((np.asarray(vertices, float), np.asarray(triangles, np.int64))))


def winding_numbers(vertices, triangles, points) -> np.ndarray:
    """Generalised winding numbers (P,) of the soup's surface at points (P,3): ~1 inside, 0 outside."""
    return _native.winding_numbers((np.asarray(vertices, float), np.asarray(triangles, np.int64)),
                                   np.asarray(points, float))


def bbox_diagonal(*meshes) -> float:
    pts = np.vstack([np.asarray(m[0], float) for m in meshes])
    return float(np.linalg.norm(pts.max(0) - pts.min(0)))


def mean_gradient(image, region) -> float:
    """Sharpness of a picture: the mean magnitude of the grey-level gradient (per pixel, 0–255
    scale) over the pixels inside the convex hull of `region` (N,2) pixel positions."""
    from scipy.spatial import Delaunay  # Debian: python3-scipy

    grey = np.asarray(image, float)[..., :3].mean(axis=2)
    gy, gx = np.gradient(grey)
    h, w = grey.shape
    ys, xs = np.mgrid[:h, :w]
    inside = Delaunay(np.asarray(region, float)).find_simplex(np.c_[xs.ravel(), ys.ravel()]) >= 0
    if not inside.any():
        raise ValueError("the region covers no pixel")
    return float(np.hypot(gx, gy).ravel()[inside].mean())
