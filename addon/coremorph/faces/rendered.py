"""Built-in test photographs whose true landmarks are known: the built-in faces
(synthetic.face) with a face-like texture painted at their iBUG 68 points, rendered under
varied pose and light, with those points projected.

The painting puts every feature exactly where the template's points say (eye corners and
lids on the eye points, lips on the lip points, brows on the brow points), and the jaw
points lie on the mesh's outline, so the projected points are the truth by construction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import render, synthetic

BACKGROUNDS = ((92, 104, 118), (150, 145, 135), (60, 62, 70), (180, 186, 190))


def _fill(mask_shape, polygon) -> np.ndarray:
    """Pixels whose centres lie inside a polygon ((N, 2) pixel x, y): even-odd crossings."""
    h, w = mask_shape
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    inside = np.zeros((h, w), bool)
    poly = np.asarray(polygon, float)
    for (x0, y0), (x1, y1) in zip(poly, np.roll(poly, -1, axis=0)):
        if y0 == y1:
            continue
        crosses = (ys >= min(y0, y1)) & (ys < max(y0, y1))
        x_at = x0 + (ys - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (xs < x_at)
    return inside


def _soft(mask: np.ndarray, passes: int = 2) -> np.ndarray:
    """A mask with edges softened by 3×3 box blurs (anti-aliasing)."""
    m = mask.astype(float)
    for _ in range(passes):
        p = np.pad(m, 1, mode="edge")
        m = sum(p[dy:dy + m.shape[0], dx:dx + m.shape[1]] for dy in range(3) for dx in range(3)) / 9.0
    return m


def _blend(img, alpha, colour):
    a = np.clip(alpha, 0, 1)[..., None]
    img[:] = img * (1 - a) + np.asarray(colour, float) * a


def _polyline_distance(shape, points) -> np.ndarray:
    h, w = shape
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    best = np.full((h, w), np.inf)
    for (x0, y0), (x1, y1) in zip(points[:-1], points[1:]):
        d = np.array([x1 - x0, y1 - y0])
        t = np.clip(((xs - x0) * d[0] + (ys - y0) * d[1]) / max(d @ d, 1e-12), 0, 1)
        best = np.minimum(best, np.hypot(xs - x0 - t * d[0], ys - y0 - t * d[1]))
    return best


def paint_face(points: np.ndarray, size: int, rng, tone) -> np.ndarray:
    """A face texture (size², uint8) with skin, brows, eyes, nose and lips drawn on the iBUG 68
    points given in texture pixels (x right, y down)."""
    p = np.asarray(points, float)
    shape = (size, size)
    img = np.empty((size, size, 3))
    img[:] = tone
    noise = rng.normal(size=(size // 8 + 2, size // 8 + 2))
    img += 5 * np.kron(noise, np.ones((8, 8)))[:size, :size, None]
    iod = np.linalg.norm(p[36:42].mean(0) - p[42:48].mean(0))
    ys, xs = np.mgrid[0:size, 0:size] + 0.5
    # hair above the forehead, with a soft hairline
    brow_y = p[17:27, 1].min()
    hairline = brow_y - 0.55 * iod + 0.08 * iod * np.cos((xs - p[27, 0]) / iod * 2.2)
    _blend(img, np.clip((hairline - ys) / (0.08 * iod), 0, 1), rng.choice([(50, 35, 25), (95, 70, 45), (30, 28, 30)]))
    # the outline of the face darker, as a rounded face is lit
    jaw = p[0:17]
    _blend(img, 0.25 * np.exp(-_polyline_distance(shape, jaw) / (0.12 * iod)), (90, 60, 50))
    for brow in (p[17:22], p[22:27]):
        d = _polyline_distance(shape, brow)
        _blend(img, np.clip(1.2 - d / (0.05 * iod), 0, 1) * 0.85, (55, 38, 28))
    for eye in (p[36:42], p[42:48]):
        centre, width = eye.mean(0), np.linalg.norm(eye[3] - eye[0])
        socket = np.hypot((xs - centre[0]) / (0.6 * width), (ys - centre[1]) / (0.45 * width))
        _blend(img, 0.3 * np.exp(-socket ** 2), (110, 70, 60))
        white = _soft(_fill(shape, eye))
        _blend(img, white, (232, 226, 220))
        iris = np.hypot(xs - centre[0], ys - centre[1])
        _blend(img, white * np.clip(0.21 * width - iris + 0.5, 0, 1), rng.choice([(70, 45, 30), (60, 90, 110), (80, 95, 60)]))
        _blend(img, white * np.clip(0.09 * width - iris + 0.5, 0, 1), (10, 10, 12))
        lid = _polyline_distance(shape, eye[[0, 1, 2, 3]])
        _blend(img, np.clip(1.3 - lid / (0.035 * width + 0.6), 0, 1), (30, 22, 22))
        lower = _polyline_distance(shape, eye[[3, 4, 5, 0]])
        _blend(img, 0.5 * np.clip(1.0 - lower / (0.02 * width + 0.5), 0, 1), (90, 60, 55))
    # nose: the sides of the bridge in shadow, nostrils dark
    for side in (p[[27, 31]], p[[27, 35]]):
        _blend(img, 0.18 * np.exp(-_polyline_distance(shape, side) / (0.06 * iod)), (120, 75, 60))
    for a, b in ((31, 32), (34, 35)):
        c = 0.5 * (p[a] + p[b]) + np.array([0, -0.02 * iod])
        r = np.hypot((xs - c[0]) / (0.07 * iod), (ys - c[1]) / (0.04 * iod))
        _blend(img, 0.85 * np.clip(1.2 - r, 0, 1), (45, 25, 25))
    lips = _soft(_fill(shape, p[48:60]))
    _blend(img, 0.85 * lips, (170, 75, 80))
    mouth = _polyline_distance(shape, p[[60, 61, 62, 63, 64]])
    _blend(img, np.clip(1.2 - mouth / (0.018 * iod + 0.5), 0, 1), (70, 25, 30))
    return np.clip(img, 0, 255).astype(np.uint8)


def painted_face(seed: int, texture_size: int = 512, strength: float = 1.0) -> dict:
    """A built-in face (synthetic.face, iBUG 68 landmarks) whose texture shows a face."""
    rng = np.random.default_rng(10_000 + seed)
    face = synthetic.face(seed, strength=strength, texture_size=16, template="ibug68", subdivisions=2)
    uv = np.array([face["uvs"][i] for i in _ibug_vertices(face)])
    # The canonical face's UVs have v growing down the face: painted upright with y = v, the
    # picture is flipped into the texture's rows (v up).
    px = np.c_[uv[:, 0] * texture_size - 0.5, uv[:, 1] * texture_size - 0.5]
    tone = np.array([200, 150, 120]) * rng.uniform(0.55, 1.15) + rng.normal(0, 8, 3)
    face["image"] = np.ascontiguousarray(paint_face(px, texture_size, rng, np.clip(tone, 40, 240))[::-1])
    return face


def _ibug_vertices(face):
    """The iBUG 68 points' vertex indices in a (possibly subdivided) built-in face: subdivision
    keeps the original vertices first, in order."""
    return list(synthetic.IBUG68_VERTICES.values())


@dataclass
class TestPhoto:
    """A rendered built-in face: the image, its 68 true points (pixels) and how it was made."""

    image: np.ndarray
    points: np.ndarray
    seed: int
    yaw: float
    pitch: float
    roll: float


def rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Mesh → view rotation from angles in degrees: yaw about +y, pitch about +x, roll about +z."""
    y, p, r = np.radians([yaw, pitch, roll])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return rz @ rx @ ry


def test_photo(seed: int, size: int = 384, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0,
               fill: float = 0.62, light=(0.3, 0.4, 1.0), ambient: float = 0.45, face=None) -> TestPhoto:
    """One built-in face rendered at a pose (degrees), lit from `light` (view axes)."""
    face = painted_face(seed) if face is None else face
    rng = np.random.default_rng(20_000 + seed)
    rot = rotation(yaw, pitch, roll)
    view = render.framing(face["vertices"], rot, size, size, fill)
    view.origin = (view.origin[0] + rng.normal(0, 0.04) * size, view.origin[1] + rng.normal(0, 0.04) * size)
    light = np.asarray(light, float) / np.linalg.norm(light)
    background = BACKGROUNDS[seed % len(BACKGROUNDS)]
    image, _ = render.render(face["vertices"], face["triangles"], face["uvs"], face["image"], view, size, size,
                                  light=light, ambient=ambient, background=background)
    truth = view.project(np.array([face["landmarks"][f"p{k:02d}"] for k in range(68)]))[:, :2]
    return TestPhoto(image, truth, seed, yaw, pitch, roll)


def test_photos(count: int, size: int = 384, first_seed: int = 0):
    """`count` test photographs under varied pose (yaw ±25°, pitch ±12°, roll ±12°), light and
    scale, each a different built-in face: a seeded, repeatable set."""
    rng = np.random.default_rng(31_337)
    out = []
    for k in range(count):
        yaw, pitch, roll = rng.uniform(-25, 25), rng.uniform(-12, 12), rng.uniform(-12, 12)
        light = (rng.uniform(-0.8, 0.8), rng.uniform(-0.2, 0.8), 1.0)
        out.append(test_photo(first_seed + k, size, yaw, pitch, roll, fill=rng.uniform(0.45, 0.7), light=light,
                              ambient=rng.uniform(0.3, 0.6)))
    return out


def point_errors(points: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Per-point distances of 68 points from the truth, in % of the truth's pupil distance (the
    distance between the centres of the two eyes' six points)."""
    t = np.asarray(truth, float)
    pupils = np.linalg.norm(t[36:42].mean(axis=0) - t[42:48].mean(axis=0))
    return 100.0 * np.linalg.norm(np.asarray(points, float) - t, axis=1) / pupils


def hull_sharpness(image: np.ndarray, points: np.ndarray) -> float:
    """The mean gradient magnitude (grey levels per pixel) inside the convex hull of points:
    how sharp a composite is where the face is."""
    from scipy.spatial import ConvexHull  # Debian: python3-scipy (tests and benchmarks only)

    pts = np.asarray(points, float)
    hull = pts[ConvexHull(pts).vertices]
    grey = np.asarray(image, float)[..., :3].mean(axis=2)
    gy, gx = np.gradient(grey)
    inside = _fill(grey.shape, hull)
    return float(np.hypot(gx, gy)[inside].mean())
