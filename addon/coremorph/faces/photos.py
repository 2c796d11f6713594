"""Photograph composites (report Fig. 7.9): align the landmarks, warp every image onto their
mean, and average the warped images, with weights.

Two warps: "triangles" (the default: piecewise affine on a Delaunay triangulation of the mean
landmarks, framed by the image border so that the whole picture moves) and "beier_neely"
(the report's field warp on the template's segments).
"""

from __future__ import annotations

import os
from typing import List, Optional, Sequence, Union

import numpy as np

from .. import _native
from . import templates
from .inputs import DEFAULT_WARP, checked_weights
from .templates import FaceTemplate

WARPS = ("triangles", "beier_neely")
DEFAULT_IMAGE_WARP = "triangles"


class ImageCompositeResult:
    """The average photograph, its landmarks, and every input warped onto them."""

    def __init__(self, image, landmarks, warped, aligned, weights, template, names):
        self.image: np.ndarray = image  # (H, W, C) uint8, the reference's size
        self.landmarks: np.ndarray = landmarks  # (L, 2) pixels: the weighted mean shape
        self.warped: List[np.ndarray] = warped  # each input on the mean shape
        self.aligned_landmarks: np.ndarray = aligned  # (n, L, 2), similarity-aligned to the reference
        self.weights = weights
        self.template = template
        self.names = names

    def group(self, indices: Sequence[int], weights=None) -> np.ndarray:
        """The composite of a subset (a trait group), from the warped images: (H, W, C) uint8."""
        idx = list(indices)
        if not idx or any(not 0 <= i < len(self.warped) for i in idx):
            raise ValueError(f"a group needs face indices in [0, {len(self.warped) - 1}], got {idx}")
        return _average([self.warped[i] for i in idx], np.ones(len(idx)) if weights is None else weights)

    def __repr__(self) -> str:
        return f"<ImageCompositeResult {self.image.shape} faces={len(self.warped)} landmarks={len(self.landmarks)}>"


def similarity_2d(source: np.ndarray, target: np.ndarray):
    """(a, t) with target ≈ a·source + t in complex form: a 2D similarity, closed form
    (Umeyama in 2D; the 3D solver can mirror points that lie in one plane)."""
    zs = source[:, 0] + 1j * source[:, 1]
    zt = target[:, 0] + 1j * target[:, 1]
    ms, mt = zs.mean(), zt.mean()
    cs, ct = zs - ms, zt - mt
    denom = (cs.conj() * cs).real.sum()
    if not denom > 0:
        raise ValueError("landmarks all at one point: no similarity can be fitted")
    a = (cs.conj() * ct).sum() / denom
    return a, mt - a * ms


def apply_2d(similarity, points: np.ndarray) -> np.ndarray:
    a, t = similarity
    z = a * (points[:, 0] + 1j * points[:, 1]) + t
    return np.c_[z.real, z.imag]


def composite_images(images, landmarks, weights=None, reference: int = 0,
                     template: Union[None, str, FaceTemplate] = None, warp: str = DEFAULT_IMAGE_WARP,
                     warp_constants=DEFAULT_WARP, names: Optional[Sequence[str]] = None) -> ImageCompositeResult:
    """The average of photographs of faces.

    images: (H, W, 3|4) uint8 arrays or image file paths. landmarks: per image, (L, 2) pixel
    positions (x right, y down) in template order, a {name: (x, y[, z])} dict, or a landmark
    file (.pts, .json, .pp). template: a FaceTemplate, a built-in name or a JSON path; by
    default ibug68 for 68 points, else the default one. It orders named landmarks and gives
    Beier–Neely its segments. warp: "triangles" (default) or "beier_neely".
    Raises ValueError naming the image and the problem.
    """
    if warp not in WARPS:
        raise ValueError(f"unknown warp {warp!r} (expected one of: {', '.join(WARPS)})")
    images = [_image(im, f"image {i}") for i, im in enumerate(images)]
    n = len(images)
    if n < 1:
        raise ValueError("a photograph composite needs at least 1 image")
    if len(landmarks) != n:
        raise ValueError(f"landmarks: one set per image ({n}) is needed, got {len(landmarks)}")
    w = checked_weights(n, reference, weights, what="image")
    template = _template_for(template, landmarks)
    marks = [_landmarks(lm, template, f"image {i}", images[i].shape) for i, lm in enumerate(landmarks)]
    ref = marks[int(reference)]
    aligned = np.stack([apply_2d(similarity_2d(m, ref), m) for m in marks])
    mean = (w[:, None, None] * aligned).sum(axis=0) / w.sum()
    height, width = images[int(reference)].shape[:2]
    triangles = _frame_triangulation(mean, width, height) if warp == "triangles" else None
    warped = [_warp(images[i], marks[i], mean, width, height, warp, template, warp_constants, triangles)
              for i in range(n)]
    image_names = list(names) if names is not None else [f"image{i}" for i in range(n)]
    if len(image_names) != n:
        raise ValueError(f"names: one per image ({n}) is needed, got {len(image_names)}")
    return ImageCompositeResult(_average(warped, w), mean, warped, aligned, w / w.sum(), template, image_names)


def _frame(width, height) -> np.ndarray:
    """The output's corners and edge midpoints: they frame the triangulation, so that the
    background moves rigidly with the face."""
    return np.array([(x, y) for x in (0, width / 2, width - 1) for y in (0, height / 2, height - 1)
                     if (x, y) != (width / 2, height / 2)], float)


def _frame_triangulation(target, width, height) -> np.ndarray:
    """Delaunay triangles (T,3) of the target landmarks and the frame: the same for every image."""
    return _native.delaunay_triangles(np.vstack([target, _frame(width, height)])).astype(np.int64)


def _warp(image, source, target, width, height, warp, template, constants, triangles=None):
    if warp == "beier_neely":
        segs = template.segment_indices()
        src = [(*source[a], *source[b]) for a, b in segs]
        dst = [(*target[a], *target[b]) for a, b in segs]
        return _native.warp_image(image, src, dst, width=width, height=height,
                                  warp=tuple(float(c) for c in constants))
    if triangles is None:
        triangles = _frame_triangulation(target, width, height)
    # The frame goes back to the image by the similarity of the landmarks.
    frame = _frame(width, height)
    src = np.vstack([source, apply_2d(similarity_2d(target, source), frame)])
    dst = np.vstack([target, frame])
    return _native.warp_image_triangles(image, src, dst, triangles, width=int(width), height=int(height))


def source_points(source: np.ndarray, target: np.ndarray, width: int, height: int, points) -> np.ndarray:
    """Where points of the triangle warp's output (the frame of the target landmarks, width ×
    height) come from in an image whose landmarks are source: the warp's own mapping, for
    points inside the frame."""
    frame = _frame(width, height)
    dst = np.vstack([target, frame])
    src = np.vstack([source, apply_2d(similarity_2d(target, source), frame)])
    triangles = _frame_triangulation(target, width, height)  # the warp's own triangles
    pts = np.asarray(points, float).reshape(-1, 2)
    # Point location by barycentric coordinates in numpy: scipy is not in official Blender.
    a, b, c = (dst[triangles[:, k]] for k in range(3))
    e1, e2, d = b - a, c - a, pts[:, None, :] - a[None]
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    u = (d[..., 0] * e2[:, 1] - d[..., 1] * e2[:, 0]) / det
    v = (e1[:, 0] * d[..., 1] - e1[:, 1] * d[..., 0]) / det
    bary = np.stack([1 - u - v, u, v], axis=-1)  # (points, triangles, 3)
    best = bary.min(axis=-1).argmax(axis=1)  # the triangle a point lies deepest in
    weights = bary[np.arange(len(pts)), best]
    if np.any(weights.min(axis=1) < -1e-9):
        raise ValueError(f"a point lies outside the {width}×{height} frame of the warp")
    return np.einsum("ni,nij->nj", weights, src[triangles[best]])


def _average(images, weights) -> np.ndarray:
    w = np.asarray(weights, float)
    acc = np.zeros(images[0].shape, np.float64)
    for wi, im in zip(w / w.sum(), images):
        acc += wi * im
    return np.clip(np.rint(acc), 0, 255).astype(np.uint8)


def _image(image, what: str) -> np.ndarray:
    if isinstance(image, (str, os.PathLike)):
        if not os.path.isfile(image):
            raise ValueError(f"{what}: no such file {image}")
        image = _native.read_image(str(image))
    arr = np.asarray(image)
    if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ValueError(f"{what} must be an (H, W, 3|4) uint8 array")
    return np.ascontiguousarray(arr[..., :3])


def _template_for(template, landmarks) -> FaceTemplate:
    if template is not None:
        return templates.resolve(template)
    first = landmarks[0] if len(landmarks) else None
    if isinstance(first, (str, os.PathLike)) and str(first).lower().endswith(".pts"):
        return templates.IBUG68_TEMPLATE
    count = len(first) if first is not None else 0
    return templates.IBUG68_TEMPLATE if count == 68 else templates.DEFAULT_TEMPLATE


def _landmarks(value, template: FaceTemplate, what: str, shape) -> np.ndarray:
    if isinstance(value, (str, os.PathLike)):
        from ..io.landmarks import read_landmarks

        value = read_landmarks(str(value))
    if isinstance(value, dict):
        missing = [n for n in template.landmarks if n not in value]
        if missing:
            raise ValueError(f"{what}: landmark {missing[0]!r} is missing")
        value = [np.asarray(value[n], float)[:2] for n in template.landmarks]
    pts = np.asarray(value, float)
    if pts.ndim != 2 or pts.shape[1] < 2 or len(pts) != len(template.landmarks):
        raise ValueError(f"{what}: landmarks must be ({len(template.landmarks)}, 2) pixel positions, got shape {pts.shape}")
    pts = np.ascontiguousarray(pts[:, :2])
    if not np.all(np.isfinite(pts)):
        raise ValueError(f"{what}: a landmark is not a finite point")
    h, w = shape[:2]
    outside = np.nonzero((pts[:, 0] < -0.5 * w) | (pts[:, 0] > 1.5 * w) | (pts[:, 1] < -0.5 * h) | (pts[:, 1] > 1.5 * h))[0]
    if len(outside):
        raise ValueError(f"{what}: landmark {template.landmarks[outside[0]]!r} lies far outside the image "
                         f"({pts[outside[0]].round(1).tolist()} for {w}×{h}): are these pixel positions?")
    return pts
