"""The per-face work of a streamed composite and its sums: a fixed CompositeSpace per process,
each face remeshed and warped into it, and weighted sums that merge in any grouping.

The same work runs in this process or on a Dask cluster's workers (faces.cluster), which read
the face files themselves.
"""

from __future__ import annotations

import os
from collections import OrderedDict
from dataclasses import dataclass
from typing import Callable, Dict, FrozenSet, Optional, Sequence, Tuple

import numpy as np

from .. import _native
from ..io.face_files import read_supermesh_file
from .inputs import face_label, load_face, native_face
from .space import ShapeSketch
from .templates import FaceTemplate

@dataclass(frozen=True)
class StreamPlan:
    """What every face's work needs: small, and pickled with each task to the workers."""

    token: str  # names this composite's CompositeSpace in each process's cache
    reference: object  # a face spec (a path on a cluster)
    reference_index: int
    template: FaceTemplate
    supermesh: object  # a face spec, or None: the reference's layout
    warp: Tuple[float, float, float]
    view: Optional[Tuple[float, float, float]]
    texture: bool
    texture_size: Tuple[int, int]
    keep: FrozenSet[str]
    groups: Tuple[Tuple[str, FrozenSet[int]], ...]
    pca_rank: int  # 0: no shape PCA


_SPACES: "OrderedDict[str, object]" = OrderedDict()  # token → CompositeSpace, in this process


def space_of(plan: StreamPlan):
    """The plan's CompositeSpace, built once per process (a worker reads the reference once)."""
    space = _SPACES.get(plan.token)
    if space is None:
        name = face_label(plan.reference, plan.reference_index)
        ref = native_face(load_face(plan.reference), plan.template, f"reference {name}", plan.texture)
        sup = None
        if plan.supermesh is not None:
            spec = plan.supermesh
            raw = spec if isinstance(spec, dict) else read_supermesh_file(spec)
            sup = native_face(raw, plan.template, "supermesh", False)
        options = _native.CompositeOptions(reference=plan.reference_index, warp=plan.warp, view_direction=plan.view,
                                           texture=plan.texture, texture_size=plan.texture_size)
        space = _native.CompositeSpace(ref, plan.template.segment_indices(), supermesh=sup, options=options)
        _SPACES[plan.token] = space
        while len(_SPACES) > 2:
            _SPACES.popitem(last=False)
    return space


class FaceSums:
    """Weighted sums of remeshed faces and warped textures, with what each face left behind.

    merge() is associative and commutative up to rounding, so partial sums from any split of
    the faces combine into the same composite; face_cluster.MergeTree fixes the grouping, and with it the
    rounding.
    """

    def __init__(self):
        self.weight = 0.0
        self.vertices: Optional[np.ndarray] = None  # Σ w·vertices (V,3) float64
        self.coverage: Optional[np.ndarray] = None  # Σ w over the faces found at each vertex (V,) float64
        self.texture: Optional[TexelSum] = None
        self.faces: Dict[int, tuple] = {}  # index → (name, weight, aligned landmarks, placed share, share in holes)
        self.failed: Dict[int, Tuple[str, str]] = {}  # index → (name, message)
        self.remeshed: Dict[int, np.ndarray] = {}
        self.warped: Dict[int, tuple] = {}  # index → (warped image, its coverage or None)
        self.groups: Dict[str, list] = {}  # label → [count, Σ vertices, TexelSum or None]: equal weights
        self.sketch: Optional[ShapeSketch] = None

    def add(self, plan: StreamPlan, index: int, name: str, weight: float, face: dict) -> None:
        """Adds what CompositeSpace.face returned for one face."""
        # Sums in place: a face's frame-sized temporaries are what a worker's memory peaks on.
        vertices, warped, coverage = face["vertices"], face["warped"], face["coverage"]
        self.weight += weight
        self.vertices = _accumulate(self.vertices, vertices, weight, np.float64)
        self.coverage = _accumulate(self.coverage, face["on_scan"], weight, np.float64)
        if warped is not None:
            self.texture = self.texture or TexelSum()
            self.texture.add(warped, weight, coverage)
        self.faces[index] = (name, weight, face["aligned"], face["placed"], face["in_holes"])
        if "remeshed" in plan.keep:
            self.remeshed[index] = vertices
        if "warped_textures" in plan.keep and warped is not None:
            self.warped[index] = (warped, coverage)
        for label, members in plan.groups:
            if index in members:
                g = self.groups.setdefault(label, [0, None, None])
                g[0] += 1
                g[1] = _accumulate(g[1], vertices, 1.0, np.float64)
                if warped is not None:
                    g[2] = g[2] or TexelSum()
                    g[2].add(warped, 1.0, coverage)
        if plan.pca_rank:
            one = ShapeSketch.of(vertices.reshape(-1), plan.pca_rank)
            self.sketch = one if self.sketch is None else self.sketch.merge(one)

    def merge(self, other: "FaceSums") -> "FaceSums":
        out = FaceSums()
        out.weight = self.weight + other.weight
        out.vertices = _plus(self.vertices, other.vertices)
        out.coverage = _plus(self.coverage, other.coverage)
        out.texture = TexelSum.merged(self.texture, other.texture)
        for field in ("faces", "failed", "remeshed", "warped"):
            setattr(out, field, {**getattr(self, field), **getattr(other, field)})
        for label in list(self.groups) + [label for label in other.groups if label not in self.groups]:
            a, b = self.groups.get(label, [0, None, None]), other.groups.get(label, [0, None, None])
            out.groups[label] = [a[0] + b[0], _plus(a[1], b[1]), TexelSum.merged(a[2], b[2])]
        if self.sketch is None or other.sketch is None:
            out.sketch = self.sketch if other.sketch is None else other.sketch
        else:
            out.sketch = self.sketch.merge(other.sketch)
        return out


class TexelSum:
    """Σ w·c·image (H,W,C) float32 and Σ w·c (H,W) float32, c being how much a face covers each
    texel (0 in its holes). A face without holes covers all: the map is made only once a face
    with holes arrives, and until then every texel weighs `weight`."""

    def __init__(self):
        self.sum: Optional[np.ndarray] = None
        self.texel_weight: Optional[np.ndarray] = None
        self.weight = 0.0

    def add(self, image, weight: float, coverage=None) -> None:
        if coverage is None:
            self.sum = _accumulate(self.sum, image, weight, np.float32)
            if self.texel_weight is not None:
                self.texel_weight += np.float32(weight)
        else:
            if self.texel_weight is None:
                self.texel_weight = np.full(image.shape[:2], self.weight, np.float32)
            c = np.multiply(coverage, np.float32(weight / 255.0), dtype=np.float32)
            scaled = np.multiply(image, c[..., None], dtype=np.float32)
            if self.sum is None:
                self.sum = scaled
            else:
                self.sum += scaled
            self.texel_weight += c
        self.weight += weight

    def weights(self) -> np.ndarray:
        return self.texel_weight if self.texel_weight is not None else np.full(self.sum.shape[:2], self.weight, np.float32)

    @staticmethod
    def merged(a: Optional["TexelSum"], b: Optional["TexelSum"]) -> Optional["TexelSum"]:
        if a is None or b is None:
            one = a if b is None else b
            if one is None:
                return None
            a, b = one, TexelSum()
        out = TexelSum()
        out.sum = _plus(a.sum, b.sum)
        out.weight = a.weight + b.weight
        if a.texel_weight is not None or b.texel_weight is not None:
            out.texel_weight = a.weights() + (b.weights() if b.sum is not None else 0)
        return out

    def average(self, space) -> np.ndarray:
        """The average in the reference's UV space (texels no face covers inpainted)."""
        return space.average_texture(self.sum, self.texel_weight, weight=self.weight)


def with_holes_filled(warped: np.ndarray, coverage: Optional[np.ndarray], average: np.ndarray) -> np.ndarray:
    """A face's warped texture showing the average's colour in its holes, as the native
    composite hands it out."""
    if coverage is None:
        return warped
    c = coverage.astype(np.uint32)[..., None]
    return ((c * warped + (255 - c) * average + 127) // 255).astype(np.uint8)


def _accumulate(total, values, weight, dtype):
    """total += weight · values, in place (a new array of `dtype` for the first)."""
    scaled = np.multiply(values, dtype(weight), dtype=dtype)
    if total is None:
        return scaled
    total += scaled
    return total


def _plus(a, b):
    """a + b as a new array (sums are added into in place, so none may be shared)."""
    if a is None or b is None:
        return None if a is None and b is None else (a if b is None else b).copy()
    return a + b


def failure_message(exc: BaseException) -> str:
    text = str(exc) or type(exc).__name__
    return text if isinstance(exc, (ValueError, OSError)) else f"{type(exc).__name__}: {text}"


def _share_cores_on_worker() -> None:
    """On a Dask worker, native loops use the worker's threads, not every core of the machine."""
    if os.environ.get("COREMORPH_THREADS"):
        return
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return
    state = getattr(worker, "state", None)  # Worker.state.nthreads since distributed 2022.11
    threads = getattr(state, "nthreads", None) if state is not None else getattr(worker, "nthreads", None)
    if threads:
        os.environ["COREMORPH_THREADS"] = str(int(threads))


def run_faces(plan: StreamPlan, items: Sequence[tuple], progress: Optional[Callable[[int], None]] = None) -> FaceSums:
    """Reads, aligns, remeshes and warps the faces of items [(index, spec, weight, name)], one
    at a time, into running sums. A face that fails is recorded by name and skipped."""
    _share_cores_on_worker()
    space = space_of(plan)
    sums = FaceSums()
    for index, spec, weight, name in items:
        face = None
        try:
            face = native_face(load_face(spec), plan.template, name, plan.texture)
            is_reference = index == plan.reference_index
            done = space.face(face, is_reference=is_reference, texture=plan.texture)
        except Exception as exc:  # noqa: BLE001 -- any face's failure is its own, reported by name
            sums.failed[index] = (name, failure_message(exc))
        else:
            sums.add(plan, index, name, weight, done)
        del face
        if progress is not None:
            progress(1)
    return sums


