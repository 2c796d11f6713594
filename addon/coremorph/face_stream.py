"""Streaming composites: faces go one at a time through a fixed CompositeSpace and are summed
with weights, so that memory does not grow with the number of faces.

The same per-face work runs in this process or on a Dask cluster (face_cluster), whose workers
read the face files themselves. Partial sums merge in any order up to rounding; the cluster
merges them in a tree fixed by the chunks' order, so that any cluster gives the same bytes.
"""

from __future__ import annotations

import os
import uuid
from collections import OrderedDict
from dataclasses import dataclass
from typing import Callable, Dict, FrozenSet, Optional, Sequence, Tuple

import numpy as np

from . import _native
from .face_composite import CompositeResult, _native_face, checked_weights
from .face_space import FaceSpace, ShapeSketch
from .face_templates import FaceTemplate
from .io.face_files import read_face_file, read_supermesh_file

KEEPABLE = ("remeshed", "warped_textures")
# Directions a PCA sketch keeps at the least; it is exact up to twice this many + 1 faces.
DEFAULT_PCA_RANK = 64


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
        ref = _native_face(load_face(plan.reference), plan.template, f"reference {name}", plan.texture)
        sup = None
        if plan.supermesh is not None:
            spec = plan.supermesh
            raw = spec if isinstance(spec, dict) else read_supermesh_file(spec)
            sup = _native_face(raw, plan.template, "supermesh", False)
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


def _failure(exc: BaseException) -> str:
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
            face = _native_face(load_face(spec), plan.template, name, plan.texture)
            is_reference = index == plan.reference_index
            done = space.face(face, is_reference=is_reference, texture=plan.texture)
        except Exception as exc:  # noqa: BLE001 -- any face's failure is its own, reported by name
            sums.failed[index] = (name, _failure(exc))
        else:
            sums.add(plan, index, name, weight, done)
        del face
        if progress is not None:
            progress(1)
    return sums


def composite_stream(
    faces: Sequence,
    reference: int = 0,
    weights=None,
    template=None,
    supermesh=None,
    progress: Optional[Callable[[float], None]] = None,
    warp=None,
    view_direction=None,
    texture: bool = True,
    names: Optional[Sequence[str]] = None,
    texture_size=None,
    client=None,
    keep: Sequence[str] = (),
    groups: Optional[Dict[str, Sequence]] = None,
    pca: Optional[int] = None,
    pca_rank: Optional[int] = None,
    strict: bool = False,
    chunk_size: Optional[int] = None,
) -> CompositeResult:
    """The composite of `faces`, one face at a time: see face_composite.composite(stream=True).

    faces: file paths FACE.obj (landmarks beside it), (FACE.obj, LANDMARKS) pairs, or face
    dicts (not on a cluster). keep: any of "remeshed", "warped_textures" to keep per face.
    groups: {label: face indices or names}: equal-weight group composites from the same pass,
    in result.groups[label] = (vertices, texture). pca: shape components to compute from the
    same pass (result.shape_pca), from a sketch of R = max(pca_rank, 2·pca) directions, exact up
    to 2R + 1 faces. A face that cannot be read or remeshed is skipped and
    listed in result.failed as (name, message), unless strict.
    """
    from . import face_templates
    from .face_composite import DEFAULT_WARP, _texture_size

    template = face_templates.resolve(template)
    faces = list(faces)
    n = len(faces)
    if n < 2:
        raise ValueError(f"a composite needs at least 2 faces, got {n}")
    w = checked_weights(n, reference, weights)
    if names is not None and len(names) != n:
        raise ValueError(f"names: one per face is needed ({n}), got {len(names)}")
    labels = list(names) if names is not None else [face_label(f, i) for i, f in enumerate(faces)]
    unknown = set(keep) - set(KEEPABLE)
    if unknown:
        raise ValueError(f"keep: unknown {', '.join(sorted(unknown))} (known: {', '.join(KEEPABLE)})")
    if pca is not None and not 1 <= int(pca) <= n - 1:
        raise ValueError(f"PCA asked for {pca} components, but {n} faces allow 1 to {n - 1}")
    rank = 0 if pca is None else max(int(pca_rank or DEFAULT_PCA_RANK), 2 * int(pca))
    for i, f in enumerate(faces):
        if not (isinstance(f, dict) or is_face_path(f)):
            raise ValueError(f"face {i} must be a face dict, a FACE.obj path or a (FACE.obj, LANDMARKS) pair")
        if client is not None and not is_face_path(f):
            raise ValueError(f"face {i}: on a cluster, faces are file paths, so that the workers read them themselves")
    if client is not None and supermesh is not None and not isinstance(supermesh, (str, os.PathLike)):
        raise ValueError("on a cluster, the supermesh is a file path")
    plan = StreamPlan(token=uuid.uuid4().hex, reference=faces[int(reference)], reference_index=int(reference),
                      template=template, supermesh=supermesh, warp=tuple(float(x) for x in (warp or DEFAULT_WARP)),
                      view=None if view_direction is None else tuple(float(x) for x in view_direction),
                      texture=bool(texture), texture_size=_texture_size(texture_size), keep=frozenset(keep),
                      groups=_group_members(groups, labels), pca_rank=rank)
    items = [(i, f, float(w[i]), labels[i]) for i, f in enumerate(faces)]
    space = space_of(plan)  # here too: checks the reference before any work, and finishes the sums
    if client is None:
        count = [0]

        def step(k):
            count[0] += k
            if progress is not None:
                progress(count[0] / n)

        sums = run_faces(plan, items, progress=step)
    else:
        from .face_cluster import run_on_cluster

        sums = run_on_cluster(client, plan, items, chunk_size, progress)
    return _finish(plan, space, sums, labels, pca, strict)


def _group_members(groups, labels) -> Tuple[Tuple[str, FrozenSet[int]], ...]:
    if not groups:
        return ()
    index_of = {name: i for i, name in enumerate(labels)}
    out = []
    for label, members in groups.items():
        idx = set()
        for m in members:
            if isinstance(m, str):
                if m not in index_of:
                    raise ValueError(f"group {label!r}: unknown face {m!r}")
                idx.add(index_of[m])
            elif isinstance(m, (int, np.integer)) and 0 <= int(m) < len(labels):
                idx.add(int(m))
            else:
                raise ValueError(f"group {label!r}: {m!r} is neither a face name nor a face index")
        if len(idx) < 2:
            raise ValueError(f"group {label!r} needs at least 2 faces, got {len(idx)}")
        out.append((str(label), frozenset(idx)))
    return tuple(out)


def _finish(plan: StreamPlan, space, sums: FaceSums, labels, pca, strict) -> CompositeResult:
    failed = [sums.failed[i] for i in sorted(sums.failed)]
    if failed and strict:
        name, message = failed[0]
        raise ValueError(f"{name}: {message}")
    if len(sums.faces) < 2:
        what = "; ".join(f"{name}: {message}" for name, message in failed)
        raise ValueError(f"a composite needs at least 2 faces, and only {len(sums.faces)} could be used ({what})")
    if sums.weight <= 0:
        raise ValueError("the weights of the faces that could be used are all zero")
    order = sorted(sums.faces)
    vertices = sums.vertices / sums.weight
    texture = average = None
    if plan.texture:
        average = sums.texture.average(space)
        texture = space.to_composite_uv(average)
    raw = {"vertices": vertices, "supermesh_vertices": space.supermesh_vertices, "triangles": space.triangles,
           "corner_uvs": space.corner_uvs, "texture": texture,
           "remeshed": [sums.remeshed[i] for i in order] if "remeshed" in plan.keep else None,
           "aligned_landmarks": [sums.faces[i][2] for i in order],
           # kept and summed in the reference's UV space, handed out in the composite's
           "warped_textures": [space.to_composite_uv(with_holes_filled(*sums.warped[i], average))
                               for i in order if i in sums.warped],
           "landmarks": space.landmarks_on(vertices), "placed": [sums.faces[i][3] for i in order],
           "in_holes": [sums.faces[i][4] for i in order], "coverage": sums.coverage / sums.weight}
    weights = np.array([sums.faces[i][1] for i in order]) / sums.weight
    result = CompositeResult(raw, plan.template, weights, [sums.faces[i][0] for i in order])
    result.failed = failed
    for label, (count, vsum, tsum) in sums.groups.items():
        result.groups[label] = (vsum / count, None if tsum is None else space.to_composite_uv(tsum.average(space)))
    if pca is not None:
        result.shape_pca = sums.sketch.space(int(pca))
    return result

