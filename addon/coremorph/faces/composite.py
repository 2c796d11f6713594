"""Face composites in memory, the plain-Python API (no bpy): validation, then the native pipeline.
For many faces with bounded memory, or on a Dask cluster, see faces.stream.composite_stream."""

from __future__ import annotations

from typing import Callable, Optional, Sequence, Tuple, Union

import numpy as np

from .. import _native
from . import templates
from .inputs import DEFAULT_WARP, checked_weights, face_label, is_face_path, load_face, native_face, checked_texture_size
from .result import CompositeResult
from .templates import FaceTemplate


def similarity(source, target) -> np.ndarray:
    """Umeyama similarity (3, 4) = [sR | t] taking points source (N,3) onto target (N,3)."""
    return _native.similarity(np.asarray(source, float), np.asarray(target, float))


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

    For hundreds of faces, with bounded memory or on a Dask cluster, use composite_stream: it
    takes the same arguments and gives the same composite up to rounding.
    Raises ValueError naming the face and the problem.
    """
    template = templates.resolve(template)
    faces = list(faces)
    if names is None and any(is_face_path(f) for f in faces):
        names = [face_label(f, i) for i, f in enumerate(faces)]
    faces = [load_face(f) if is_face_path(f) else f for f in faces]
    if len(faces) < 2:
        raise ValueError(f"a composite needs at least 2 faces, got {len(faces)}")
    w = checked_weights(len(faces), reference, weights)
    native_faces = [native_face(f, template, f"face {i}", texture) for i, f in enumerate(faces)]
    native_super = None if supermesh is None else native_face(supermesh, template, "supermesh", False)
    view = None if view_direction is None else tuple(float(x) for x in view_direction)
    size = checked_texture_size(texture_size)
    options = _native.CompositeOptions(reference=int(reference), weights=list(w / w.sum()),
                                       warp=tuple(float(x) for x in warp), view_direction=view, texture=bool(texture),
                                       texture_size=size)
    raw = _native.composite(native_faces, template.segment_indices(), supermesh=native_super, options=options,
                            progress=progress)
    if names is not None and len(names) != len(faces):
        raise ValueError(f"names: one per face is needed ({len(faces)}), got {len(names)}")
    return CompositeResult(raw, template, w / w.sum(), names)
