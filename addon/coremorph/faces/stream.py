"""Streaming composites: faces go one at a time through a fixed CompositeSpace and are summed
with weights, so that memory does not grow with the number of faces.

The same per-face work runs in this process or on a Dask cluster (faces.cluster), whose workers
read the face files themselves. Partial sums merge in any order up to rounding; the cluster
merges them in a tree fixed by the chunks' order, so that any cluster gives the same bytes.
"""

from __future__ import annotations

import os
import uuid
from typing import Callable, Dict, FrozenSet, Optional, Sequence, Tuple

import numpy as np

from . import templates
from .cluster import run_on_cluster
from .inputs import DEFAULT_WARP, checked_weights, face_label, is_face_path, checked_texture_size
from .result import CompositeResult
from .sums import FaceSums, StreamPlan, run_faces, space_of, with_holes_filled

KEEPABLE = ("remeshed", "warped_textures")
# Directions a PCA sketch keeps at the least; it is exact up to twice this many + 1 faces.
DEFAULT_PCA_RANK = 64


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
    """The composite of `faces`, one face at a time: the arguments as faces.composite.composite,
    with bounded memory, here or on a Dask `client` (distributed.Client).

    faces: file paths FACE.obj (landmarks beside it), (FACE.obj, LANDMARKS) pairs, or face
    dicts (not on a cluster). keep: any of "remeshed", "warped_textures" to keep per face.
    groups: {label: face indices or names}: equal-weight group composites from the same pass,
    in result.groups[label] = (vertices, texture). pca: shape components to compute from the
    same pass (result.shape_pca), from a sketch of R = max(pca_rank, 2·pca) directions, exact up
    to 2R + 1 faces. A face that cannot be read or remeshed is skipped and
    listed in result.failed as (name, message), unless strict.
    """
    template = templates.resolve(template)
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
                      texture=bool(texture), texture_size=checked_texture_size(texture_size), keep=frozenset(keep),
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

