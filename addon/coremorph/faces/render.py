"""A textured mesh seen from one side, in plain numpy: what the landmark detector of a scan
looks at, and how the built-in test photographs are made; and rays cast back onto the mesh.

The camera is orthographic and looks down the view's -z axis (+y up, +x right): a point p
of the mesh lands at pixel (x, y) = scale·(R·p)[:2] mapped to the image, y down. Pixels
are sampled at their centres; every pixel knows the triangle it shows and where on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class View:
    """Where the camera stands: rotation (3×3, mesh → view axes), scale (pixels per mesh
    unit) and the pixel (x, y) where the view's origin lands."""

    rotation: np.ndarray
    scale: float
    origin: tuple

    def project(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) mesh points → (N, 3): pixel x, pixel y (down), depth (larger is nearer)."""
        q = np.asarray(points, float) @ np.asarray(self.rotation, float).T
        return np.c_[self.origin[0] + self.scale * q[:, 0], self.origin[1] - self.scale * q[:, 1], q[:, 2]]

    def unproject(self, pixels: np.ndarray, near: float):
        """Rays for (N, 2) pixels: (origins (N, 3), direction (3,)) in mesh space, starting at
        depth `near` (in front of the mesh) and looking into the view."""
        px = np.asarray(pixels, float)
        rot = np.asarray(self.rotation, float)
        q = np.c_[(px[:, 0] - self.origin[0]) / self.scale, (self.origin[1] - px[:, 1]) / self.scale,
                  np.full(len(px), float(near))]
        return q @ rot, -rot[2]


def framing(points: np.ndarray, rotation: np.ndarray, width: int, height: int, fill: float = 0.8) -> View:
    """The view that fits points, rotated, into `fill` of the image, centred."""
    q = np.asarray(points, float) @ np.asarray(rotation, float).T
    lo, hi = q[:, :2].min(axis=0), q[:, :2].max(axis=0)
    scale = fill * min(width / max(hi[0] - lo[0], 1e-12), height / max(hi[1] - lo[1], 1e-12))
    centre = (lo + hi) / 2
    return View(np.asarray(rotation, float), float(scale), (width / 2 - scale * centre[0], height / 2 + scale * centre[1]))


@dataclass
class Raster:
    """What every pixel shows: the triangle (-1: none), its barycentric weights, the depth."""

    triangle: np.ndarray  # (H, W) int64
    weights: np.ndarray  # (H, W, 3)
    depth: np.ndarray  # (H, W), -inf where no triangle


def rasterize(vertices, triangles, view: View, width: int, height: int) -> Raster:
    """The visible triangle at every pixel centre (a z-buffer; both sides of a triangle show)."""
    # A loop over triangles, each filling its bounding box with numpy: no rasterizer among the
    # project's dependencies runs without a GPU context.
    p = view.project(vertices)
    tris = np.asarray(triangles, np.int64)
    tri_id = np.full((height, width), -1, np.int64)
    weights = np.zeros((height, width, 3))
    depth = np.full((height, width), -np.inf)
    for t, (a, b, c) in enumerate(tris):
        pa, pb, pc = p[a], p[b], p[c]
        x0, x1 = int(max(np.floor(min(pa[0], pb[0], pc[0])), 0)), int(min(np.ceil(max(pa[0], pb[0], pc[0])), width))
        y0, y1 = int(max(np.floor(min(pa[1], pb[1], pc[1])), 0)), int(min(np.ceil(max(pa[1], pb[1], pc[1])), height))
        if x0 >= x1 or y0 >= y1:
            continue
        area = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
        if abs(area) < 1e-12:
            continue
        ys, xs = np.mgrid[y0:y1, x0:x1] + 0.5
        wa = ((pb[0] - xs) * (pc[1] - ys) - (pb[1] - ys) * (pc[0] - xs)) / area
        wb = ((pc[0] - xs) * (pa[1] - ys) - (pc[1] - ys) * (pa[0] - xs)) / area
        wc = 1.0 - wa - wb
        inside = (wa >= 0) & (wb >= 0) & (wc >= 0)
        z = wa * pa[2] + wb * pb[2] + wc * pc[2]
        win = inside & (z > depth[y0:y1, x0:x1])
        if not win.any():
            continue
        depth[y0:y1, x0:x1][win] = z[win]
        tri_id[y0:y1, x0:x1][win] = t
        weights[y0:y1, x0:x1][win] = np.stack([wa[win], wb[win], wc[win]], axis=-1)
    return Raster(tri_id, weights, depth)


def sample_texture(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear texture lookup: (..., 2) UVs (v up) → (..., C) float colours."""
    h, w = image.shape[:2]
    x = np.clip(uv[..., 0] * w - 0.5, 0, w - 1)
    y = np.clip((1.0 - uv[..., 1]) * h - 0.5, 0, h - 1)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    img = image.astype(float)
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bottom = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def vertex_normals(vertices, triangles) -> np.ndarray:
    v, f = np.asarray(vertices, float), np.asarray(triangles, np.int64)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    out = np.zeros_like(v)
    for k in range(3):
        np.add.at(out, f[:, k], n)
    return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)


def render(vertices, triangles, corner_uvs, texture, view: View, width: int, height: int, light=None,
           ambient: float = 1.0, background=(128, 128, 128)) -> tuple:
    """(image (H, W, 3) uint8, Raster): the mesh's texture as the view sees it. light: a unit
    direction (view axes, towards the light) for Lambert shading, ambient + (1 − ambient)·
    max(n·l, 0); None shows the texture as it is. corner_uvs: (F, 3, 2), or (V, 2) per vertex."""
    tris = np.asarray(triangles, np.int64)
    uvs = np.asarray(corner_uvs, float)
    corner = uvs[tris] if uvs.ndim == 2 else uvs
    raster = rasterize(vertices, tris, view, width, height)
    out = np.empty((height, width, 3))
    out[:] = np.asarray(background, float)
    shown = raster.triangle >= 0
    t, w = raster.triangle[shown], raster.weights[shown]
    colour = sample_texture(np.asarray(texture)[..., :3], (w[:, :, None] * corner[t]).sum(axis=1))
    if light is not None:
        normals = vertex_normals(vertices, tris) @ np.asarray(view.rotation, float).T
        n = (w[:, :, None] * normals[tris[t]]).sum(axis=1)
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
        lit = np.abs(n @ np.asarray(light, float))  # both sides lit alike: an open scan shows either
        colour *= (ambient + (1.0 - ambient) * lit)[:, None]
    out[shown] = colour
    return np.clip(np.rint(out), 0, 255).astype(np.uint8), raster


def cast_rays(vertices, triangles, origins: np.ndarray, direction: np.ndarray):
    """The first hit of each ray origins[i] + s·direction (s > 0) on the mesh (Möller–Trumbore,
    both sides): (points (N, 3), triangle (N,), -1 and NaN where a ray misses)."""
    v, f = np.asarray(vertices, float), np.asarray(triangles, np.int64)
    a, e1, e2 = v[f[:, 0]], v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]
    d = np.asarray(direction, float)
    pvec = np.cross(d, e2)
    det = (e1 * pvec).sum(axis=1)
    ok = np.abs(det) > 1e-14
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    points = np.full((len(origins), 3), np.nan)
    hit_tri = np.full(len(origins), -1, np.int64)
    for i, o in enumerate(np.asarray(origins, float)):
        s = o - a
        u = (s * pvec).sum(axis=1) * inv
        q = np.cross(s, e1)
        w = (q @ d) * inv
        dist = (e2 * q).sum(axis=1) * inv
        hits = ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (dist > 0)
        if hits.any():
            k = int(np.flatnonzero(hits)[np.argmin(dist[hits])])
            hit_tri[i] = k
            points[i] = o + dist[k] * d
    return points, hit_tri
