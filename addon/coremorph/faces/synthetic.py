"""Built-in faces for demos, tests and benchmarks, derived from MediaPipe's canonical face
(data/canonical_face_model.obj, Apache-2.0): varied features, varied UV layouts and
procedural textures, so that a composite has real work to do."""

from __future__ import annotations

import math
import os
from functools import lru_cache

import numpy as np

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "canonical_face_model.obj")

# Canonical-face vertex index of each default-template landmark.
LANDMARK_VERTICES = {
    "eye_r_outer": 33, "eye_l_outer": 263, "brow_l_outer": 300, "brow_l_inner": 336, "brow_r_inner": 107,
    "brow_r_outer": 70, "nose_bridge": 168, "nose_tip": 4, "mouth_r": 61, "mouth_l": 291,
}


# Canonical-face vertex of each point of the 68-point iBUG layout (face_templates.IBUG68_TEMPLATE),
# p00 … p67. Checked on the model: mirror pairs are exact mirror images, midline points lie on
# its plane of symmetry (tests/test_face_templates.py).
IBUG68_VERTICES = dict(zip((f"p{k:02d}" for k in range(68)), (
    234, 93, 132, 58, 172, 136, 150, 176, 152, 400, 379, 365, 397, 288, 361, 323, 454,  # jaw
    70, 63, 105, 66, 107, 336, 296, 334, 293, 300,  # brows
    168, 197, 5, 4, 98, 97, 2, 326, 327,  # nose bridge and base
    33, 160, 158, 133, 153, 144, 362, 385, 387, 263, 373, 380,  # eyes
    61, 40, 37, 0, 267, 270, 291, 321, 314, 17, 84, 91,  # outer lips
    78, 81, 13, 311, 308, 402, 14, 178)))  # inner lips
TEMPLATE_VERTICES = {"default": LANDMARK_VERTICES, "ibug68": IBUG68_VERTICES}


@lru_cache(maxsize=1)
def _canonical():
    from ..io.textured_obj import read_textured_obj

    d = read_textured_obj(DATA)
    # The model's UVs are per vertex (vt index == v index): recover them.
    uv = np.zeros((len(d["vertices"]), 2))
    uv[d["triangles"].reshape(-1)] = d["corner_uvs"].reshape(-1, 2)
    return d["vertices"], d["triangles"], uv


def canonical_landmarks(template: str = "default") -> dict:
    """A built-in template's landmarks on the canonical face (cm)."""
    v, _, _ = _canonical()
    return {n: v[i] for n, i in _vertices_of(template).items()}


def _vertices_of(template: str) -> dict:
    if template not in TEMPLATE_VERTICES:
        raise ValueError(f"no built-in face landmarks for template {template!r} (have: {', '.join(TEMPLATE_VERTICES)})")
    return TEMPLATE_VERTICES[template]


def subdivide(vertices, triangles, uvs, k: int):
    """Splits every triangle into k² (edge points shared); UVs are interpolated alike."""
    v, f, uv = np.asarray(vertices, float), np.asarray(triangles, np.int64), np.asarray(uvs, float)
    index, pts, tex = {}, list(v), list(uv)

    def vid(face, a, b, i, j):
        # lattice point i·a/k + j·b/k + (k-i-j)·c/k of face (a,b,c): keyed so that neighbours share it
        corners = ((i, a), (j, b), (k - i - j, f[face][2]))
        nz = [(w, x) for w, x in corners if w]
        if len(nz) == 1:
            return int(nz[0][1])
        key = tuple(sorted((int(x), w) for w, x in nz)) if len(nz) == 2 else ("f", face, i, j)
        if key not in index:
            w = np.array([c[0] for c in corners], float) / k
            ids = [int(c[1]) for c in corners]
            index[key] = len(pts)
            pts.append(w @ v[ids])
            tex.append(w @ uv[ids])
        return index[key]

    out = []
    for face, (a, b, c) in enumerate(f):
        grid = {(i, j): vid(face, a, b, i, j) for i in range(k + 1) for j in range(k + 1 - i)}
        for i in range(k):
            for j in range(k - i):
                out.append((grid[(i + 1, j)], grid[(i, j + 1)], grid[(i, j)]))
                if i + j < k - 1:
                    out.append((grid[(i + 1, j)], grid[(i + 1, j + 1)], grid[(i, j + 1)]))
    tris = np.array(out, np.int64)
    # keep the input's winding
    n0 = np.cross(v[f[0, 1]] - v[f[0, 0]], v[f[0, 2]] - v[f[0, 0]])
    p = np.array(pts)
    n1 = np.cross(p[tris[0, 1]] - p[tris[0, 0]], p[tris[0, 2]] - p[tris[0, 0]])
    if n0 @ n1 < 0:
        tris = tris[:, [0, 2, 1]]
    return p, tris, np.array(tex)


def _bumps(points, rng, count, amplitude, width):
    centres = points[rng.choice(len(points), count, replace=False)]
    vecs = rng.normal(size=(count, 3)) * amplitude
    d2 = ((points[:, None, :] - centres[None]) ** 2).sum(-1)
    return np.exp(-d2 / (2 * width ** 2)) @ vecs


def texture_for(uvs_of_landmarks: dict, size: int, rng, tone) -> np.ndarray:
    """A procedural face texture: skin with soft noise, dark brows and eyes, red lips, drawn at
    the landmarks' UVs."""
    yy, xx = np.mgrid[0:size, 0:size] + 0.5
    img = np.empty((size, size, 3))
    img[:] = tone
    noise = rng.normal(size=(size // 16 + 2, size // 16 + 2))
    coarse = np.kron(noise, np.ones((16, 16)))[:size, :size]
    img += 6 * coarse[..., None]

    def px(name):
        u, v = uvs_of_landmarks[name]
        return u * size, (1 - v) * size

    def stroke(a, b, width, colour, strength=1.0):
        (x0, y0), (x1, y1) = px(a), px(b)
        d = np.array([x1 - x0, y1 - y0])
        L2 = d @ d
        t = np.clip(((xx - x0) * d[0] + (yy - y0) * d[1]) / L2, 0, 1)
        dist = np.hypot(xx - (x0 + t * d[0]), yy - (y0 + t * d[1]))
        a_ = strength * np.exp(-(dist / width) ** 2)[..., None]
        img[:] = img * (1 - a_) + np.array(colour) * a_

    s = size / 256
    stroke("brow_l_outer", "brow_l_inner", 3.2 * s, (60, 40, 30))
    stroke("brow_r_inner", "brow_r_outer", 3.2 * s, (60, 40, 30))
    for outer, inner_x in (("eye_r_outer", 0.6), ("eye_l_outer", 0.6)):
        x, y = px(outer)
        cx = x + (size / 2 - x) * 0.38
        a_ = 0.9 * np.exp(-(((xx - cx) / (7 * s)) ** 2 + ((yy - y) / (3.2 * s)) ** 2))[..., None]
        img[:] = img * (1 - a_) + np.array((35, 30, 40)) * a_
    stroke("mouth_r", "mouth_l", 3.0 * s, (170, 60, 70))
    x, y = px("nose_tip")
    a_ = 0.35 * np.exp(-(((xx - x) / (5 * s)) ** 2 + ((yy - y) / (3 * s)) ** 2))[..., None]
    img[:] = img * (1 - a_) + np.array((150, 90, 80)) * a_
    return np.clip(img, 0, 255).astype(np.uint8)


def face(seed: int, strength: float = 1.0, subdivisions: int = 1, texture_size: int = 256, vary_uvs: bool = True,
         template: str = "default") -> dict:
    """A derived face: the canonical shape with smooth random feature changes (cm), a UV layout
    moved by a smooth random warp, and a matching procedural texture. Its landmarks follow the
    built-in `template` ("default" or "ibug68")."""
    rng = np.random.default_rng(seed)
    v, f, uv = _canonical()
    v = v + strength * _bumps(v, rng, 6, 0.25, 2.5)
    if subdivisions > 1:
        v, f, uv = subdivide(v, f, uv, subdivisions)
    if vary_uvs:
        centre = np.array([0.5, 0.5])
        ang, scale = rng.normal(0, 0.05 * strength), 1 + rng.normal(0, 0.04 * strength)
        rot = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]])
        uv = (uv - centre) @ rot.T * scale + centre + rng.normal(0, 0.015 * strength, 2)
        uv = uv + 0.01 * strength * np.sin(uv[:, ::-1] * 2 * np.pi + rng.uniform(0, 6, 2))
    lm = {n: v[i] for n, i in _vertices_of(template).items()}
    lm_uv = {n: uv[i] for n, i in LANDMARK_VERTICES.items()}  # the texture's features
    tone = np.array([205, 160, 130]) + rng.normal(0, 12, 3)
    return {"vertices": v, "triangles": f, "uvs": uv, "landmarks": lm,
            "image": texture_for(lm_uv, texture_size, rng, tone)}


def photo(seed: int, size: int = 512, template: str = "ibug68", strength: float = 1.0):
    """A built-in "photograph": a derived face's texture, which shows its features where its
    landmarks' UVs are, and those landmarks as pixel positions (x right, y down): (image, (L, 2))."""
    f = face(seed, strength=strength, texture_size=size, template=template)
    marks = np.array([f["uvs"][i] for i in _vertices_of(template).values()])
    pixels = np.c_[marks[:, 0] * size - 0.5, (1.0 - marks[:, 1]) * size - 0.5]
    return f["image"], pixels


# Where structured-light and photogrammetry scans lose their surface, as (x, y) offsets (cm)
# from the nose tip seen from the front, and radii (cm): the eyes, the nostrils, the hairline
# and a notch at the jaw's edge.
SCAN_HOLES = (
    ((-2.8, 2.8), 0.9), ((2.8, 2.8), 0.8), ((-0.8, -1.1), 0.35), ((0.8, -1.1), 0.35), ((1.5, 7.2), 1.3),
    ((-6.4, -3.0), 1.1),
)


def punch_holes(face_data: dict, holes) -> dict:
    """A copy of a face with holes, as a scanner leaves them: every triangle whose centre lies,
    seen from the front, within a hole's radius of its centre (cm, from the nose tip) is gone,
    with its vertices, and the texture there is black. holes: ((x, y), radius) pairs."""
    from .. import _native

    v, tri, uv = face_data["vertices"], face_data["triangles"], face_data["uvs"]
    centre = v[tri].mean(axis=1)[:, :2] - np.asarray(face_data["landmarks"]["nose_tip"])[:2]
    gone = np.zeros(len(tri), bool)
    for (x, y), r in holes:
        gone |= np.hypot(centre[:, 0] - x, centre[:, 1] - y) < r
    image = face_data["image"].copy()
    if gone.any():
        h, w = image.shape[:2]
        texels = _native.vertex_field_in_uv(tri[gone], uv[tri[gone]], np.ones(len(v)), width=w, height=h)
        image[~np.isnan(texels)] = 0
    kept = tri[~gone]
    used = np.unique(kept)
    index = np.full(len(v), -1)
    index[used] = np.arange(len(used))
    return {**face_data, "vertices": v[used].copy(), "triangles": index[kept], "uvs": uv[used].copy(), "image": image}


def scan(seed: int, holes: int = len(SCAN_HOLES), noise: float = 0.0, **face_options) -> dict:
    """A built-in face as a scanner gives it: its first `holes` SCAN_HOLES punched, and
    Gaussian noise of `noise` cm on the vertices (landmarks stay where they were marked)."""
    f = face(seed, **face_options)
    if noise > 0:
        rng = np.random.default_rng(seed + 1000)
        f["vertices"] = f["vertices"] + rng.normal(0, noise, f["vertices"].shape)
    return punch_holes(f, SCAN_HOLES[:holes])


def icosphere(subdivisions: int):
    """A unit icosphere: (vertices (V,3), triangles (F,3)), counter-clockwise from outside."""
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7),
         (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        mid, out = {}, []

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = verts[a] + verts[b]
                verts.append(p / np.linalg.norm(p))
                mid[key] = len(verts) - 1
            return mid[key]

        for a, b, c in f:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = out
    return np.array(verts), np.array(f, np.int64)


# Directions (unit sphere, +z the front, +y up) of the default template's landmarks on a head.
_HEAD_LANDMARKS = {
    "eye_r_outer": (-0.42, 0.22), "eye_l_outer": (0.42, 0.22), "brow_l_outer": (0.44, 0.38), "brow_l_inner": (0.12, 0.36),
    "brow_r_inner": (-0.12, 0.36), "brow_r_outer": (-0.44, 0.38), "nose_bridge": (0.0, 0.24), "nose_tip": (0.0, -0.02),
    "mouth_r": (-0.2, -0.32), "mouth_l": (0.2, -0.32),
}


def head(seed: int, subdivisions: int = 4, strength: float = 1.0, texture_size: int = 256, moved=None,
         sphere=None) -> dict:
    """A closed genus-0 head (cm): an egg-shaped skull with a nose, brows, eye sockets and a
    chin, smooth random feature changes per seed, equirectangular UVs (a seam at the back,
    UVs per corner) and a texture showing its features. Its landmarks (default template) are
    vertices. moved: an optional function (V,3) → (V,3) applied to the surface last (a known
    smooth displacement), which the landmarks follow. sphere: (unit vectors (V,3), triangles)
    to shape instead of an icosphere of `subdivisions`."""
    rng = np.random.default_rng(seed)
    d, f = icosphere(subdivisions) if sphere is None else (np.asarray(sphere[0], float), np.asarray(sphere[1], np.int64))
    x, y, z = d.T

    def bump(cx, cy, width, height):
        centre = np.array([cx, cy, np.sqrt(max(1 - cx * cx - cy * cy, 0))])
        return height * np.exp(-((d - centre) ** 2).sum(1) / (2 * width ** 2))

    r = 1 + bump(0, -0.05, 0.12, 0.22) + bump(0, 0.35, 0.25, 0.05) - bump(-0.35, 0.22, 0.1, 0.05) - bump(0.35, 0.22, 0.1, 0.05)
    r = r + bump(0, -0.55, 0.2, 0.06)
    v = d * r[:, None] * np.array([7.5, 10.0, 9.0])
    v = v + strength * _bumps(v, rng, 6, 0.25, 2.5)
    if moved is not None:
        v = moved(v)
    lm_index = {}
    for name, (lx, ly) in _HEAD_LANDMARKS.items():
        target = np.array([lx, ly, np.sqrt(1 - lx * lx - ly * ly)])
        lm_index[name] = int(np.argmax(d @ target))
    # Through math, not numpy: numpy's arctan2 on strided arrays may round a last bit
    # differently by the arrays' place in memory, and the heads must be the same every time.
    u = np.array([math.atan2(p, q) for p, q in zip(x, z)]) / (2 * np.pi) + 0.5  # the seam at the back (u = 0 | 1)
    vv = np.array([math.acos(min(max(-c, -1.0), 1.0)) for c in y]) / np.pi
    corner = np.stack([u[f], vv[f]], axis=-1)  # (F,3,2)
    span = corner[..., 0].max(1) - corner[..., 0].min(1)
    wrap = span > 0.5  # triangles across the seam: their small u's go past 1
    corner[wrap, :, 0] = np.where(corner[wrap, :, 0] < 0.5, corner[wrap, :, 0] + 1, corner[wrap, :, 0])
    lm_uv = {n: (u[i], vv[i]) for n, i in lm_index.items()}
    tone = np.array([205, 160, 130]) + rng.normal(0, 12, 3)
    return {"vertices": v, "triangles": f, "uvs": corner, "landmarks": {n: v[i] for n, i in lm_index.items()},
            "image": texture_for(lm_uv, texture_size, rng, tone)}
