"""Closed triangle-mesh primitives (outward oriented) for demos, tests and benchmarks."""

from __future__ import annotations

import numpy as np


def _grid_faces(rows: int, cols: int, wrap_cols: bool = True) -> np.ndarray:
    """Two triangles per cell of a rows×cols vertex grid (columns wrap around)."""
    faces = []
    for i in range(rows - 1):
        for j in range(cols if wrap_cols else cols - 1):
            a, b = i * cols + j, i * cols + (j + 1) % cols
            c, d = a + cols, b + cols
            faces += [(a, b, d), (a, d, c)]
    return np.array(faces, np.int64)


def uv_sphere(radius=1.0, center=(0, 0, 0), rings=24, segments=48):
    """A UV sphere with single-vertex poles: (V, F)."""
    theta = np.linspace(0, np.pi, rings + 1)[1:-1]
    phi = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring = np.c_[np.sin(t).ravel() * np.cos(p).ravel(), np.sin(t).ravel() * np.sin(p).ravel(), np.cos(t).ravel()]
    v = np.vstack([[0, 0, 1], ring, [0, 0, -1]]) * radius + center
    body = _grid_faces(rings - 1, segments) + 1
    top = [(0, 1 + j, 1 + (j + 1) % segments) for j in range(segments)]
    s = 1 + (rings - 2) * segments
    south = len(v) - 1
    bottom = [(south, s + (j + 1) % segments, s + j) for j in range(segments)]
    f = np.vstack([top, body[:, [0, 2, 1]], bottom])
    return v, _outward(v, f)


def torus(major=1.0, minor=0.35, center=(0, 0, 0), rings=48, segments=24, axis="z"):
    u = np.linspace(0, 2 * np.pi, rings, endpoint=False)
    w = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    uu, ww = np.meshgrid(u, w, indexing="ij")
    r = major + minor * np.cos(ww)
    v = np.c_[(r * np.cos(uu)).ravel(), (r * np.sin(uu)).ravel(), (minor * np.sin(ww)).ravel()]
    if axis == "x":
        v = v[:, [2, 0, 1]]
    faces = []
    for i in range(rings):
        for j in range(segments):
            a = i * segments + j
            b = i * segments + (j + 1) % segments
            c = ((i + 1) % rings) * segments + j
            d = ((i + 1) % rings) * segments + (j + 1) % segments
            faces += [(a, c, d), (a, d, b)]
    return _finish(v + center, np.array(faces))


def cylinder(radius=0.5, z0=-1.0, z1=1.0, segments=32, stacks=8, center=(0, 0, 0)):
    return _lathe(np.full(stacks + 1, radius), np.linspace(z0, z1, stacks + 1), segments, center)


def cone(radius=1.0, z0=-1.0, z1=1.0, segments=32, stacks=8, center=(0, 0, 0)):
    zs = np.linspace(z0, z1, stacks + 1)[:-1]
    rs = radius * (z1 - zs) / (z1 - z0)
    return _lathe(rs, zs, segments, center, apex=z1)


def box(lo=(-1, -1, -1), hi=(1, 1, 1), divisions=4):
    """An axis-aligned box with each face split into divisions² quads (two triangles each)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    t = np.linspace(0, 1, divisions + 1)
    verts, faces, index = [], [], {}

    def vid(p):
        key = tuple(np.round(p, 12))
        if key not in index:
            index[key] = len(verts)
            verts.append(p)
        return index[key]

    for axis in range(3):
        for side in (0, 1):
            a1, a2 = [k for k in range(3) if k != axis]
            for i in range(divisions):
                for j in range(divisions):
                    quad = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.empty(3)
                        p[axis] = (lo if side == 0 else hi)[axis]
                        p[a1] = lo[a1] + t[i + di] * (hi[a1] - lo[a1])
                        p[a2] = lo[a2] + t[j + dj] * (hi[a2] - lo[a2])
                        quad.append(vid(p))
                    if (side == 0) != (axis == 1):  # the quad runs clockwise seen from outside
                        quad.reverse()
                    faces += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    return _finish(np.array(verts), np.array(faces))


def sphere_with_horn(radius=1.0, rings=32, segments=64, height=1.2, width=0.55, bend=0.4):
    """The UV sphere with a curved horn pushed out of its top, as one star-shaped mesh."""
    v, f = uv_sphere(radius, rings=rings, segments=segments)
    d = v / np.linalg.norm(v, axis=1, keepdims=True)
    angle = np.arccos(np.clip(d[:, 2], -1, 1))
    w = np.clip(1 - angle / width, 0, None)
    out = v * (1 + height * w[:, None] ** 2.2)
    out[:, 0] += bend * (height * w ** 2.2) ** 2
    return out, f


def _lathe(rs, zs, segments, center, apex=None):
    phi = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    ring = np.stack([np.cos(phi), np.sin(phi)], 1)
    v = [np.c_[r * ring, np.full(segments, z)] for r, z in zip(rs, zs)]
    v = np.vstack(v)
    f = list(_grid_faces(len(rs), segments))
    bottom = len(v)
    v = np.vstack([v, [0, 0, zs[0]]])
    f += [(bottom, (j + 1) % segments, j) for j in range(segments)]
    top = len(v)
    last = (len(rs) - 1) * segments
    v = np.vstack([v, [0, 0, apex if apex is not None else zs[-1]]])
    f += [(top, last + j, last + (j + 1) % segments) for j in range(segments)]
    return _finish(v + center, np.array(f))


def _signed_volume(v, f):
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def _outward(v, f):
    return f if _signed_volume(v, f) > 0 else f[:, [0, 2, 1]]


def _finish(v, f):
    v = np.asarray(v, float)
    return v, _outward(v, np.asarray(f, np.int64))
