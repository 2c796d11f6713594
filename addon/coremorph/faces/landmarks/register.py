"""Detected landmarks registered to the composite of the other faces.

A detector places each face's points on its own, and its scatter from face to face blurs a
composite. Here every face with detected points is warped onto the group's mean shape, as the
composite warps it, and a dense optical flow (OpenCV's DIS) from the composite of the *other*
faces to it tells where that composite's features lie in this face. Each detected point moves
by the flow at its place in the mean shape, mapped back into its photograph. Faces whose
points were placed by hand are the fixed part of the group: they shape the composite but do
not move.

Guards, so that a flow that fails moves nothing far: a point moves only where the flow forward
and back agree (a round trip within MAX_ROUND_TRIP of the pupil distance), and never further
than MAX_SHIFT of it, in the frame and in its photograph. All faces are first brought by a similarity to one frame in which the
pupils lie EYES pixels apart, so that the flow sees faces of one size whatever the photographs'
resolution.
"""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .. import photos
from .detect import read_photo
from ..photos import apply_2d, similarity_2d

FRAME = 256  # side of the square frame the flow runs in (pixels)
EYES = 64.0  # the mean shape's pupil distance in that frame (pixels)
MAX_SHIFT = 0.10  # × the pupil distance: the farthest a point moves
MAX_ROUND_TRIP = 0.05  # × the pupil distance: a larger forward-and-back flow error leaves the point
MIN_FACES = 3  # the composite of the others needs at least two faces


def pupil_distance(points: np.ndarray) -> float:
    """The distance between the centres of the two eyes' six iBUG 68 points."""
    return float(np.linalg.norm(points[36:42].mean(axis=0) - points[42:48].mean(axis=0)))


def available() -> bool:
    """Whether OpenCV's Python module (Debian: python3-opencv), which has the flow, imports."""
    try:
        import cv2  # noqa: F401
    except ImportError:
        return False
    return True


def register_to_group(images: Sequence[np.ndarray], points: Sequence[np.ndarray],
                      movable: Optional[Sequence[bool]] = None) -> list:
    """The landmarks (each (68, 2) pixels) of photographs ((H, W, 3|4) uint8 arrays or image
    files, read one at a time) after one round of registration to the composite of the others; points of faces not movable (default: all
    movable) come back unchanged. Groups of fewer than MIN_FACES come back unchanged."""
    pts = [np.asarray(p, float).reshape(68, 2) for p in points]
    move = [True] * len(pts) if movable is None else [bool(m) for m in movable]
    if len(images) != len(pts) or len(move) != len(pts):
        raise ValueError(f"register: one landmark set and one movable flag per image ({len(images)}), "
                         f"got {len(pts)} and {len(move)}")
    if len(pts) < MIN_FACES or not any(move):
        return [p.copy() for p in pts]
    to_frame = _frame_similarities(pts)
    framed = [_into_frame(read_photo(im), s) for im, s in zip(images, to_frame)]
    framed_pts = [apply_2d(s, p) for s, p in zip(to_frame, pts)]
    group = photos.composite_images(framed, framed_pts)
    shifts = _shifts(group.warped, group.landmarks, move)
    out = []
    for p, q, s, d, m in zip(pts, framed_pts, to_frame, shifts, move):
        if not m:
            out.append(p.copy())
            continue
        moved = apply_2d(_inverse(s), photos.source_points(q, group.landmarks, FRAME, FRAME, group.landmarks + d))
        out.append(p + _limited(moved - p, MAX_SHIFT * pupil_distance(p)))
    return out


def _limited(shift: np.ndarray, longest: float) -> np.ndarray:
    length = np.linalg.norm(shift, axis=1, keepdims=True)
    return shift * np.minimum(1.0, longest / np.maximum(length, 1e-12))


def _frame_similarities(pts):
    """For each face, the similarity that takes its points onto the group's mean shape placed in
    the middle of the frame with EYES between the pupils."""
    aligned = [apply_2d(similarity_2d(p, pts[0]), p) for p in pts]
    mean = np.mean(aligned, axis=0)
    lo, hi = mean.min(axis=0), mean.max(axis=0)
    scale = EYES / pupil_distance(mean)
    target = (mean - (lo + hi) / 2) * scale + FRAME / 2
    return [similarity_2d(p, target) for p in pts]


def _inverse(similarity):
    a, t = similarity
    return 1 / a, -t / a


def _into_frame(image, similarity) -> np.ndarray:
    import cv2  # Debian: python3-opencv

    a, t = similarity
    matrix = np.array([[a.real, -a.imag, t.real], [a.imag, a.real, t.imag]])
    return cv2.warpAffine(np.ascontiguousarray(image[..., :3]), matrix, (FRAME, FRAME), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_REPLICATE)


def _shifts(warped, mean, move) -> np.ndarray:
    """(n, 68, 2): how far each face's features lie from the composite of the others' at the mean
    shape's points, in the frame; zero for faces that do not move and where the flow is unsure."""
    import cv2  # Debian: python3-opencv

    n = len(warped)
    grey = [cv2.cvtColor(np.ascontiguousarray(w), cv2.COLOR_RGB2GRAY) for w in warped]
    total = np.sum([g.astype(np.float64) for g in grey], axis=0)
    limit = pupil_distance(mean)
    out = np.zeros((n, len(mean), 2))
    for i in (k for k in range(n) if move[k]):
        others = np.clip(np.rint((total - grey[i]) / (n - 1)), 0, 255).astype(np.uint8)
        forward = _flow(others, grey[i])
        d = _sample(forward, mean)
        back = _sample(_flow(grey[i], others), mean + d)
        sure = np.linalg.norm(d + back, axis=1) <= MAX_ROUND_TRIP * limit
        out[i] = np.where(sure[:, None], _limited(d, MAX_SHIFT * limit), 0.0)
    # the moved points stay inside the frame, where the warp maps them back
    return np.clip(mean + out, 0, FRAME - 1) - mean


def _flow(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dense flow (H, W, 2) with a(x) ≈ b(x + flow(x)): DIS at full resolution."""
    import cv2  # Debian: python3-opencv

    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    dis.setFinestScale(0)
    return dis.calc(a, b, None)


def _sample(field: np.ndarray, points: np.ndarray) -> np.ndarray:
    """A (H, W, 2) field at points (x, y), bilinearly."""
    import cv2  # Debian: python3-opencv

    x = np.ascontiguousarray(points[:, :1], np.float32)
    y = np.ascontiguousarray(points[:, 1:2], np.float32)
    return np.hstack([cv2.remap(np.ascontiguousarray(field[..., k]), x, y, cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_REPLICATE) for k in range(2)])
