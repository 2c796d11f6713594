"""What a composite is given, checked and loaded: faces (dicts or files), weights, the texture
size, the warp. Each check raises ValueError naming the face and the problem."""

from __future__ import annotations

import os

import numpy as np

from .. import _native
from ..io.face_files import read_face_file
from .templates import TEMPLATES, FaceTemplate

# Beier–Neely (a, b, p); a is relative to the landmarks' extent (native WarpParams' defaults).
DEFAULT_WARP = _native.CompositeOptions().warp



def is_face_path(spec) -> bool:
    """A face given as a file: FACE.obj (landmarks beside it) or (FACE.obj, LANDMARKS)."""
    if isinstance(spec, tuple):
        return len(spec) == 2 and all(isinstance(p, (str, os.PathLike)) for p in spec)
    return isinstance(spec, (str, os.PathLike))


def face_label(spec, index: int) -> str:
    """A face's name: its file's stem, or face<index> for a face given as a dict."""
    if is_face_path(spec):
        path = spec[0] if isinstance(spec, tuple) else spec
        return os.path.splitext(os.path.basename(os.fspath(path)))[0]
    return f"face{index}"


def load_face(spec) -> dict:
    if isinstance(spec, dict):
        return spec
    if isinstance(spec, tuple):
        return read_face_file(spec[0], spec[1])
    return read_face_file(spec)


def _corner_uvs(face: dict, n_vertices: int, triangles: np.ndarray, what: str) -> np.ndarray:
    """The face's UVs, checked: per vertex (V,2) or per corner (F,3,2), as given."""
    uvs = face.get("uvs")
    if uvs is None:
        raise ValueError(f"{what} has no UVs")
    uvs = np.asarray(uvs, float)
    if uvs.shape in ((n_vertices, 2), (len(triangles), 3, 2)):  # per-vertex UVs are gathered natively
        return uvs
    raise ValueError(f"{what} UVs must be per vertex (V,2) or per corner (F,3,2), got shape {uvs.shape}")


def native_face(face: dict, template: FaceTemplate, what: str, need_image: bool) -> dict:
    try:
        v = np.ascontiguousarray(face["vertices"], dtype=np.float64)
        f = np.ascontiguousarray(face["triangles"], dtype=np.int64)
    except KeyError as exc:
        raise ValueError(f"{what} has no {exc.args[0]}") from None
    if v.ndim != 2 or v.shape[1] != 3 or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} vertices must be a finite (V, 3) array")
    if f.ndim != 2 or f.shape[1] != 3 or f.min() < 0 or f.max() >= len(v):
        raise ValueError(f"{what} triangles must be (F, 3) indices of its vertices")
    image = face.get("image")
    if need_image:
        if image is None:
            raise ValueError(f"{what} has no image")
        image = np.asarray(image)
        if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] not in (3, 4):
            raise ValueError(f"{what} image must be an (H, W, 3|4) uint8 array")
    marks = face.get("landmarks")
    if not isinstance(marks, dict):
        raise ValueError(f"{what} landmarks must be a {{name: (x, y, z)}} mapping")
    rows = []
    for name in template.landmarks:
        if name not in marks:
            hint = ""
            for other_name, other in TEMPLATES.items():
                if other is not template and set(other.landmarks) <= set(marks):
                    hint = f" (its landmarks are the {other_name} layout: use template {other_name!r}, --template {other_name})"
            raise ValueError(f"{what}: landmark {name!r} is missing{hint}")
        p = np.asarray(marks[name], float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"{what}: landmark {name!r} must be three finite numbers")
        rows.append(p)
    lm = np.array(rows)
    for a, b in template.segments:
        if np.linalg.norm(lm[template.landmarks.index(a)] - lm[template.landmarks.index(b)]) == 0:
            raise ValueError(f"{what}: feature segment {a!r}–{b!r} has zero length")
    # Without a texture, UVs are optional: the result then has zero UVs.
    uvs = _corner_uvs(face, len(v), f, what) if need_image or face.get("uvs") is not None else np.zeros((len(f), 3, 2))
    return {"vertices": v, "triangles": f, "corner_uvs": uvs, "image": image, "landmarks": lm}


def checked_texture_size(value):
    if value is None:
        return (0, 0)
    sizes = (value, value) if np.isscalar(value) else tuple(value)
    try:
        w, h = (int(x) for x in sizes)
    except (TypeError, ValueError):
        raise ValueError(f"texture_size must be a number or (width, height), got {value!r}") from None
    if not (16 <= w <= 8192 and 16 <= h <= 8192) or (w, h) != tuple(float(x) for x in sizes):
        raise ValueError(f"texture_size must be whole numbers in [16, 8192], got {value!r}")
    return (w, h)


def checked_weights(n: int, reference, weights, what: str = "face") -> np.ndarray:
    """The reference checked, and the weights: n finite non-negative numbers, not all zero."""
    if not 0 <= int(reference) < n:
        article = "an" if what[0] in "aeiou" else "a"
        raise ValueError(f"reference must be {article} {what} index in [0, {n - 1}], got {reference}")
    w = np.ones(n) if weights is None else np.asarray(weights, float)
    if w.shape != (n,) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ValueError(f"weights must be {n} finite non-negative numbers, not all zero")
    return w


