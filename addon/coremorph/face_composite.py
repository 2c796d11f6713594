"""Face composites, the plain-Python API (no bpy): templates, validation, the native pipeline."""

from __future__ import annotations

from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native, face_templates
from .face_templates import DEFAULT_TEMPLATE, IBUG68_TEMPLATE, TEMPLATES, FaceTemplate  # noqa: F401 (public names)


def _corner_uvs(face: dict, n_vertices: int, triangles: np.ndarray, what: str) -> np.ndarray:
    """The face's UVs, checked: per vertex (V,2) or per corner (F,3,2), as given."""
    uvs = face.get("uvs")
    if uvs is None:
        raise ValueError(f"{what} has no UVs")
    uvs = np.asarray(uvs, float)
    if uvs.shape in ((n_vertices, 2), (len(triangles), 3, 2)):  # per-vertex UVs are gathered natively
        return uvs
    raise ValueError(f"{what} UVs must be per vertex (V,2) or per corner (F,3,2), got shape {uvs.shape}")


def _native_face(face: dict, template: FaceTemplate, what: str, need_image: bool) -> dict:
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
            for other_name, other in face_templates.TEMPLATES.items():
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


def _texture_size(value):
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


def similarity(source, target) -> np.ndarray:
    """Umeyama similarity (3, 4) = [sR | t] taking points source (N,3) onto target (N,3)."""
    return _native.similarity(np.asarray(source, float), np.asarray(target, float))


class CompositeResult:
    """The average face: mesh, UVs, texture, and every input remeshed into its topology.

    A streamed composite keeps remeshed faces and warped textures only when asked (remeshed
    is then None and warped_textures empty); it lists the faces it skipped in `failed`, its
    group composites in `groups` and its PCA in `shape_pca`.
    """

    def __init__(self, raw: dict, template: FaceTemplate, weights: np.ndarray, names=None):
        self.vertices: np.ndarray = raw["vertices"]
        self.supermesh_vertices: np.ndarray = raw["supermesh_vertices"]  # the supermesh, aligned
        self.triangles: np.ndarray = raw["triangles"].astype(np.int64)
        self.uvs: np.ndarray = raw["corner_uvs"]  # (F,3,2) per corner
        self.texture: Optional[np.ndarray] = raw["texture"]
        self.remeshed: Optional[np.ndarray] = None if raw["remeshed"] is None else np.stack(raw["remeshed"])  # (n, V, 3)
        self.aligned_landmarks: np.ndarray = np.stack(raw["aligned_landmarks"])  # (n, L, 3)
        self.warped_textures: List[np.ndarray] = list(raw["warped_textures"])
        self.landmarks: Dict[str, np.ndarray] = dict(zip(template.landmarks, raw["landmarks"]))
        self.placed: np.ndarray = np.asarray(raw["placed"])  # share of supermesh vertices found on each face
        self.in_holes: np.ndarray = np.asarray(raw["in_holes"])  # share of supermesh vertices in each face's holes
        # per supermesh vertex, the weight of the faces found there: 0 where no face covers it
        self.coverage: np.ndarray = np.asarray(raw["coverage"])
        # closed inputs (through the sphere domain): each sphere map's flipped triangles and
        # worst |ln area ratio|; empty for open scans
        self.sphere_flipped: List[int] = list(raw.get("sphere_flipped", []))
        self.sphere_distortion: List[float] = list(raw.get("sphere_distortion", []))
        self.weights = weights
        self.template = template
        self.names: List[str] = list(names) if names is not None else [f"face{i}" for i in range(len(self.placed))]
        self.failed: List[Tuple[str, str]] = []  # (name, message) of each face a stream skipped
        self.groups: Dict[str, Tuple[np.ndarray, Optional[np.ndarray]]] = {}  # label → (vertices, texture)
        self.shape_pca = None  # a face_space.FaceSpace, when a stream was asked for one

    def __repr__(self) -> str:
        return f"<CompositeResult V={len(self.vertices)} faces={len(self.placed)} texture={None if self.texture is None else self.texture.shape}>"


# Beier–Neely (a, b, p); a is relative to the landmarks' extent (native WarpParams' defaults).
DEFAULT_WARP = _native.CompositeOptions().warp


def composite(
    faces: Sequence[dict],
    reference: int = 0,
    weights=None,
    template: Union[None, str, FaceTemplate] = None,
    supermesh: Optional[dict] = None,
    progress: Optional[Callable[[float], None]] = None,
    warp: Tuple[float, float, float] = DEFAULT_WARP,
    view_direction=None,
    texture: bool = True,
    names: Optional[Sequence[str]] = None,
    texture_size=None,
    stream: bool = False,
    client=None,
    **stream_options,
) -> CompositeResult:
    """Average face of `faces` (report ch. 7): align, project, warp, remesh, average.

    Each face is a dict: vertices (V,3), triangles (F,3), uvs (V,2) or (F,3,2), image
    (H,W,3|4 uint8), landmarks {name: (3,)}. The supermesh (default: the reference face) is
    such a dict too; its image may be absent. warp = Beier–Neely (a, b, p), with a relative to
    the landmarks' extent. names: one per face (for trait tables); default face0, face1 ….
    template: a FaceTemplate, "default" (the report's five segments), "ibug68" (68 points,
    p00–p67, dense segments) or a JSON file path. texture_size: the composite texture's size,
    one number (square) or (width, height), in [16, 8192]; default the reference image's.
    Faces may also be file paths: FACE.obj with its landmarks beside it, or (FACE.obj, LANDMARKS).

    stream=True, or a Dask `client` (distributed.Client), takes the faces one at a time with
    bounded memory (face_stream.composite_stream): on a client the workers read the files
    themselves and the sums are reduced as a tree. Streaming options: keep (any of "remeshed",
    "warped_textures"), groups ({label: faces}, equal-weight group composites in the same
    pass), pca (shape components from the same pass), pca_rank, strict (a face that fails
    stops the run instead of being skipped and listed in result.failed), chunk_size (faces per
    cluster task; by default from the number of faces alone, so any cluster gives the same bytes).
    Raises ValueError naming the face and the problem.
    """
    if stream or client is not None:
        from .face_stream import composite_stream

        return composite_stream(faces, reference, weights, template, supermesh, progress, warp, view_direction, texture,
                                names, texture_size, client=client, **stream_options)
    if stream_options:
        raise ValueError(f"{', '.join(sorted(stream_options))}: options of a streamed composite (stream=True or client=...)")
    template = face_templates.resolve(template)
    from .face_stream import face_label, is_face_path, load_face

    faces = list(faces)
    if names is None and any(is_face_path(f) for f in faces):
        names = [face_label(f, i) for i, f in enumerate(faces)]
    faces = [load_face(f) if is_face_path(f) else f for f in faces]
    if len(faces) < 2:
        raise ValueError(f"a composite needs at least 2 faces, got {len(faces)}")
    w = checked_weights(len(faces), reference, weights)
    native_faces = [_native_face(f, template, f"face {i}", texture) for i, f in enumerate(faces)]
    native_super = None if supermesh is None else _native_face(supermesh, template, "supermesh", False)
    view = None if view_direction is None else tuple(float(x) for x in view_direction)
    size = _texture_size(texture_size)
    options = _native.CompositeOptions(reference=int(reference), weights=list(w / w.sum()),
                                       warp=tuple(float(x) for x in warp), view_direction=view, texture=bool(texture),
                                       texture_size=size)
    raw = _native.composite(native_faces, template.segment_indices(), supermesh=native_super, options=options,
                            progress=progress)
    if names is not None and len(names) != len(faces):
        raise ValueError(f"names: one per face is needed ({len(faces)}), got {len(names)}")
    return CompositeResult(raw, template, w / w.sum(), names)
