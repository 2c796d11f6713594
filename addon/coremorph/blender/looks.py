"""Materials and UVs of 3D morph inputs, carried over to the pieces that show them.

Each piece face lies in one face of its input (piece.source_faces, from corefinement). It takes
that face's material index, and its corners take UVs interpolated in that face at their rest
positions (A for piece 0, B for piece 1), so unsplit faces keep their UVs exactly.

Harmonic growth's piece shows both inputs' skins and the fronts between: each skin face keeps
its own input's material and UVs; a front takes the cap material if one is given, else B's,
and UVs projected from the nearest point of B's surface, so textures run on across it.
"""

from __future__ import annotations

from typing import List, NamedTuple, Optional

import numpy as np

from .mesh_data import floats


class Looks(NamedTuple):
    """What an input mesh looks like, per triangle of its evaluated world-space triangulation."""

    materials: List  # the object's material slots (entries may be None)
    material_index: np.ndarray  # (F,) int
    corner_uvs: Optional[np.ndarray]  # (F,3,2) of the active UV map, or None
    uv_name: Optional[str]
    vertices: np.ndarray  # (V,3) world space, the triangles' corners
    triangles: np.ndarray  # (F,3)


def read(obj, mesh, vertices: np.ndarray, triangles: np.ndarray) -> Looks:
    """The looks of evaluated `mesh` (its loop triangles computed) of object `obj`."""
    n = len(mesh.loop_triangles)
    material_index = np.empty(n, np.int32)
    mesh.loop_triangles.foreach_get("material_index", material_index)
    uv_layer = mesh.uv_layers.active
    corner_uvs = None
    if uv_layer is not None:
        loops = np.empty(3 * n, np.int64)
        mesh.loop_triangles.foreach_get("loops", loops)
        uv = np.empty(2 * len(mesh.loops))
        uv_layer.data.foreach_get("uv", uv)
        corner_uvs = uv.reshape(-1, 2)[loops].reshape(n, 3, 2)
    return Looks([slot.material for slot in obj.material_slots], material_index, corner_uvs,
                 uv_layer.name if uv_layer is not None else None, vertices, triangles)


def plain(vertices: np.ndarray, triangles: np.ndarray, materials=()) -> Looks:
    """Looks of a mesh without UVs (a voxel-repaired copy): its materials, all on index 0."""
    return Looks(list(materials), np.zeros(len(triangles), np.int32), None, None, vertices, triangles)


def barycentric(points: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(N,3) barycentric coordinates of points (N,3) in triangles (N,3,3), projected to their planes."""
    a = corners[:, 0]
    e1, e2, d = corners[:, 1] - a, corners[:, 2] - a, points - a
    d11, d12, d22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    p1, p2 = (d * e1).sum(1), (d * e2).sum(1)
    det = d11 * d22 - d12 * d12
    det = np.where(det > 0, det, 1.0)  # a degenerate source face: the first corner's UV
    v = (d22 * p1 - d12 * p2) / det
    w = (d11 * p2 - d12 * p1) / det
    return np.stack([1.0 - v - w, v, w], axis=1)


def apply(mesh, looks: Looks, faces: np.ndarray, source_faces: np.ndarray, rest: np.ndarray) -> None:
    """Gives a piece's new mesh its input's materials, material indices and UVs.

    faces (F,3) and rest (K,3): the piece's triangles and rest positions; source_faces (F,):
    the input triangle each lies in (-1: unknown, material 0 and UV (0, 0)).
    """
    for material in looks.materials:
        mesh.materials.append(material)
    known = source_faces >= 0
    src = np.where(known, source_faces, 0)
    if looks.materials:
        index = np.where(known, looks.material_index[src], 0).astype(np.int32)
        mesh.polygons.foreach_set("material_index", index)
    if looks.corner_uvs is None:
        return
    corners = rest[np.asarray(faces).reshape(-1)]  # (3F,3), in loop order
    owner = np.repeat(src, 3)
    weights = barycentric(corners, looks.vertices[looks.triangles[owner]])
    uv = (weights[:, :, None] * looks.corner_uvs[owner]).sum(axis=1)
    uv[~np.repeat(known, 3)] = 0.0
    layer = mesh.uv_layers.new(name=looks.uv_name or "UVMap")
    layer.data.foreach_set("uv", floats(uv))


def _corner_uvs(looks: Looks, faces, rest, corners: np.ndarray) -> np.ndarray:
    """(3F,2) UVs of the corners of faces (F,3) lying in the input faces `corners` (3F,)."""
    points = rest[np.asarray(faces).reshape(-1)]
    weights = barycentric(points, looks.vertices[looks.triangles[corners]])
    return (weights[:, :, None] * looks.corner_uvs[corners]).sum(axis=1)


def _uv_scale(looks: Looks) -> float:
    """The median ratio of UV edge length to edge length over the input's faces."""
    corners = looks.vertices[looks.triangles]
    lengths = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    uv_lengths = np.linalg.norm(looks.corner_uvs - np.roll(looks.corner_uvs, 1, axis=1), axis=2)
    ratio = uv_lengths[lengths > 0] / lengths[lengths > 0]
    return float(np.median(ratio)) if len(ratio) else 0.0


def _cap_uvs(looks: Looks, corners: np.ndarray, nearest: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(C,3,2) UVs of cap faces with corners (C,3,3), each corner's nearest face of the input
    and its barycentric weights there (3C,). Corners near each other may lie nearest to faces
    of different UV islands: such a face would smear the texture across the map, so it takes
    the UVs of its centroid's nearest face instead, extended over the face linearly."""
    from .. import _native

    uv = (weights[:, :, None] * looks.corner_uvs[nearest]).sum(axis=1).reshape(-1, 3, 2)
    lengths = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    uv_lengths = np.linalg.norm(uv - np.roll(uv, 1, axis=1), axis=2)
    torn = (uv_lengths > 4.0 * _uv_scale(looks) * lengths + 1e-6).any(axis=1)
    if torn.any():
        centre, _ = _native.closest_on_surface((looks.vertices, looks.triangles), corners[torn].mean(axis=1))
        face = np.repeat(centre.astype(np.int64), 3)
        w = barycentric(corners[torn].reshape(-1, 3), looks.vertices[looks.triangles[face]])
        uv[torn] = (w[:, :, None] * looks.corner_uvs[face]).sum(axis=1).reshape(-1, 3, 2)
    return uv


def _growth_material_indices(looks_a: Looks, looks_b: Looks, inputs, sources, cap, cap_nearest, cap_material):
    """Per face of the growth: its slot among A's materials, then B's, then the cap material."""
    index = np.zeros(len(sources), np.int32)
    from_a, from_b = ~cap & (inputs == 0), ~cap & (inputs == 1)
    if looks_a.materials:
        index[from_a] = looks_a.material_index[sources[from_a]]
    if looks_b.materials:
        index[from_b] = len(looks_a.materials) + looks_b.material_index[sources[from_b]]
        index[cap] = len(looks_a.materials) + looks_b.material_index[cap_nearest[0::3]]
    if cap_material is not None:
        index[cap] = len(looks_a.materials) + len(looks_b.materials)
    return index


def _distinct_rows(points: np.ndarray):
    """(first, inverse): the first occurrence of each distinct row, in the rows' order (so that
    queries keep their neighbours close, which the closest-point search runs a third faster
    on), and each row's place among them. Rows are compared by their bytes, which sorts far
    faster than np.unique's axis=0; a position written as −0.0 and as 0.0 is then two rows."""
    rows = np.ascontiguousarray(points, dtype=np.float64)
    keys = rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return first[order], rank[inverse.ravel()]


def apply_growth(mesh, looks_a: Looks, looks_b: Looks, piece, cap_material=None) -> None:
    """Gives harmonic growth's new mesh the materials and UVs of the inputs its faces come from
    (piece.source_inputs, source_faces, rest_positions); fronts (source_faces −1) take
    cap_material, or B's material and UVs at the nearest point of B's surface."""
    from .. import _native

    faces, rest = np.asarray(piece.faces), np.asarray(piece.rest_positions)
    inputs, sources = np.asarray(piece.source_inputs), np.asarray(piece.source_faces)
    cap = sources < 0
    # Each front corner's nearest point on B: its face and barycentric coordinates there.
    cap_nearest, cap_weights = np.zeros(0, np.int64), np.zeros((0, 3))
    if cap.any():
        # Neighbouring caps share corners, and the growth's faces share positions rather than
        # vertices: each distinct position is looked up once (a seventh of the corners).
        corners = rest[faces[cap].reshape(-1)]
        first, where = _distinct_rows(corners)
        found, weights = _native.closest_on_surface((looks_b.vertices, looks_b.triangles), corners[first])
        cap_nearest, cap_weights = found.astype(np.int64)[where], weights[where]
    for material in list(looks_a.materials) + list(looks_b.materials) + ([cap_material] if cap_material else []):
        mesh.materials.append(material)
    if len(mesh.materials):
        index = _growth_material_indices(looks_a, looks_b, inputs, sources, cap, cap_nearest, cap_material)
        mesh.polygons.foreach_set("material_index", index)
    if looks_a.corner_uvs is None and looks_b.corner_uvs is None:
        return
    uv = np.zeros((len(faces), 3, 2))
    for which, looks in ((0, looks_a), (1, looks_b)):
        if looks.corner_uvs is None:
            continue
        mine = ~cap & (inputs == which)
        if mine.any():
            uv[mine] = _corner_uvs(looks, faces[mine], rest, np.repeat(sources[mine], 3)).reshape(-1, 3, 2)
    if cap.any() and looks_b.corner_uvs is not None:
        uv[cap] = _cap_uvs(looks_b, rest[faces[cap]], cap_nearest, cap_weights)
    layer = mesh.uv_layers.new(name=looks_b.uv_name or looks_a.uv_name or "UVMap")
    layer.data.foreach_set("uv", floats(uv))


def borrow_missing_materials(both: List[Looks]) -> List[Looks]:
    """Looks of A and B, where an input without materials takes the other's first, as 2D
    results do: then the swap between pieces shows no change of colour."""
    out = list(both)
    for i, j in ((0, 1), (1, 0)):
        if not both[i].materials and both[j].materials:
            out[i] = both[i]._replace(materials=[both[j].materials[0]])
    return out
