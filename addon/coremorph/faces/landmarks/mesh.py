"""Automatic iBUG 68 landmarks on a textured face mesh (a scan): the mesh is rendered through
its texture from the front, the photograph detector finds the 2D points, and a ray cast from
each point along the view lifts it onto the surface.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from .. import render
from . import detect
from ..templates import IBUG68_TEMPLATE

# Facings tried by facing="auto": (the direction the face looks, its up), in mesh axes.
FACINGS = {"+z": ((0, 0, 1), (0, 1, 0)), "-y": ((0, -1, 0), (0, 0, 1)), "+y": ((0, 1, 0), (0, 0, 1)),
           "-z": ((0, 0, -1), (0, 1, 0)), "+x": ((1, 0, 0), (0, 0, 1)), "-x": ((-1, 0, 0), (0, 0, 1))}
DEFAULT_SIZE = 512
LIGHT_AMBIENT = 0.55  # a light at the camera on top of the texture: relief, as in a flash photograph


@dataclass
class MeshLandmarks:
    """Detected landmarks of a mesh: {name: (3,)} in the mesh's space for every point of the
    iBUG 68 template; `missed` names the points whose ray missed the mesh (they are placed at
    the surface point nearest their ray). Also the render the detector saw, its 2D points, the
    face's confidence and the facing used."""

    landmarks: Dict[str, np.ndarray]
    missed: List[str]
    confidence: float
    facing: str
    image: np.ndarray
    points_2d: np.ndarray
    view: render.View = field(repr=False)


def facing_rotation(facing) -> np.ndarray:
    """Mesh → view rotation for a facing name ("+z", "-y", …) or a (direction, up) pair."""
    if isinstance(facing, str):
        if facing not in FACINGS:
            raise ValueError(f"unknown facing {facing!r} (expected 'auto' or one of: {', '.join(FACINGS)})")
        facing = FACINGS[facing]
    front, up = (np.asarray(v, float) for v in facing)
    z = front / np.linalg.norm(front)
    y = up - (up @ z) * z
    if not np.linalg.norm(y) > 1e-9:
        raise ValueError("facing: the up direction must not be parallel to the facing direction")
    y /= np.linalg.norm(y)
    return np.stack([np.cross(y, z), y, z])


def front_render(vertices, triangles, uvs, image, rotation, size: int = DEFAULT_SIZE):
    """(image, view): the mesh through its texture, the face filling 80 % of a square image."""
    view = render.framing(vertices, rotation, size, size, fill=0.8)
    light = np.array([0.0, 0.0, 1.0])
    picture, _ = render.render(vertices, triangles, uvs, image, view, size, size, light=light,
                                    ambient=LIGHT_AMBIENT, background=(110, 110, 110))
    return picture, view


def detect_mesh_landmarks(vertices, triangles, uvs, image, facing="auto", size: int = DEFAULT_SIZE,
                          detector: Optional[detect.Detector] = None) -> MeshLandmarks:
    """iBUG 68 landmarks on a textured mesh. vertices (V, 3), triangles (F, 3), uvs (V, 2) or
    (F, 3, 2), image (H, W, 3|4) uint8. facing: where the face looks in mesh axes ("+z", "-y",
    …, or a (direction, up) pair); "auto" tries each axis and keeps the most confident face.
    Raises ValueError when no view shows a face, or when Node or its packages are missing."""
    v = np.asarray(vertices, float)
    tris = np.asarray(triangles, np.int64)
    if v.ndim != 2 or v.shape[1] != 3 or tris.ndim != 2 or tris.shape[1] != 3 or not len(tris):
        raise ValueError(f"a face mesh needs (V, 3) vertices and (F, 3) triangles, got {v.shape} and {tris.shape}")
    if image is None:
        raise ValueError("the mesh has no texture image: the detector looks at the textured face")
    names = list(FACINGS) if isinstance(facing, str) and facing == "auto" else [facing]
    own = detector is None
    detector = detector or detect.Detector()
    try:
        best, inside = None, []
        for name in names:
            picture, view = front_render(v, tris, uvs, np.asarray(image)[..., :3], facing_rotation(name), size)
            faces = detector.detect(picture, all_faces=False)
            if not faces or (best is not None and faces[0].confidence <= best[0].confidence):
                continue
            points, missed = lift(v, tris, view, faces[0].points)
            if not nose_in_front(view, points):
                inside.append(str(name))  # an open surface seen from behind shows a mirrored face
                continue
            best = (faces[0], name, picture, view, points, missed)
    finally:
        if own:
            detector.close()
    if best is None:
        tried = ", ".join(str(n) for n in names)
        seen = f"; from {', '.join(inside)} it showed its inside" if inside else ""
        raise ValueError(f"no face found on the mesh seen from {tried}{seen} (is its texture a face, and its front "
                         f"one of these?)")
    face, name, picture, view, points, missed = best
    landmarks = dict(zip(IBUG68_TEMPLATE.landmarks, points))
    return MeshLandmarks(landmarks, [IBUG68_TEMPLATE.landmarks[k] for k in missed], face.confidence,
                         str(name), picture, face.points, view)


def nose_in_front(view: render.View, points: np.ndarray) -> bool:
    """Whether the lifted nose tip (p30) is nearer the camera than the inner eye corners (p39,
    p42), as on a face seen from the front; seen from behind, it is farther."""
    depth = view.project(points[[30, 39, 42]])[:, 2]
    return bool(depth[0] > 0.5 * (depth[1] + depth[2]))


def lift(vertices, triangles, view: render.View, pixels: np.ndarray):
    """The surface points under 2D points: a ray along the view from each. A ray that misses
    takes the vertex nearest to it. Returns ((N, 3) points, indices of the rays that missed)."""
    near = float(view.project(vertices)[:, 2].max()) + 1.0
    origins, direction = view.unproject(pixels, near)
    points, hit = render.cast_rays(vertices, triangles, origins, direction)
    missed = np.flatnonzero(hit < 0)
    used = np.unique(np.asarray(triangles, np.int64))
    for k in missed:
        rel = vertices[used] - origins[k]
        off = rel - np.outer(rel @ direction, direction)
        points[k] = vertices[used[np.argmin((off ** 2).sum(axis=1))]]
    return points, [int(k) for k in missed]


def landmark_error(detected: Dict[str, np.ndarray], truth: Dict[str, np.ndarray], names: Sequence[str] = ()):
    """Per-point distances between two iBUG 68 landmark sets, as fractions of the truth's
    distance between the eye centres (the mean of each eye's six points)."""
    names = list(names) or list(IBUG68_TEMPLATE.landmarks)
    d = np.array([detected[n] for n in names], float)
    t = np.array([truth[n] for n in names], float)
    eyes = [np.mean([truth[f"p{k:02d}"] for k in range(a, a + 6)], axis=0) for a in (36, 42)]
    return np.linalg.norm(d - t, axis=1) / np.linalg.norm(eyes[0] - eyes[1])
