"""Growth morphs, the plain-Python API (no bpy): 2D and 3D, thin facades over the native core.

Determinism: the same inputs and options give the same output bytes (vertices, faces, frames,
info) in every run and process and under any COREMORPH_THREADS, for every 2D and 3D method,
as for regions and composites; see docs/architecture.md.
"""

from __future__ import annotations

from typing import Callable, NamedTuple, Optional

import numpy as np

from . import _native

# The options' names and defaults are the native module's (one owner for each).
METHODS_2D = _native.GROWTH_METHODS_2D
METHODS_3D = _native.GROWTH_METHODS_3D
TIMINGS = _native.HARMONIC_TIMINGS
INTERPOLATIONS = _native.INTERPOLATIONS
DEFAULT_METHOD_2D = _native.DEFAULT_METHOD_2D
DEFAULT_METHOD_3D = _native.DEFAULT_METHOD_3D
DEFAULT_TIMING = _native.DEFAULT_TIMING
DEFAULT_TIMING_3D = _native.DEFAULT_TIMING_3D
DEFAULT_INTERPOLATION = _native.DEFAULT_INTERPOLATION


class VertexPaths(NamedTuple):
    """Vertex paths in CSR form: path k is points[offsets[k]:offsets[k+1]]."""

    offsets: np.ndarray  # (K+1,) int64
    points: np.ndarray  # (P, d) float64


def _as_points(name: str, value, dim: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an (N, {dim}) array of numbers: {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ValueError(f"{name} must be an (N, {dim}) array of coordinates, got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def _times(times) -> np.ndarray:
    ts = np.asarray(times, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(ts)):
        raise ValueError("times must be finite numbers")
    return ts


def _check_choice(name: str, value: str, choices) -> str:
    if value not in choices:
        raise ValueError(f"unknown {name} {value!r} (expected one of: {', '.join(choices)})")
    return value


class PolygonMorph:
    """A 2D growth morph: K vertex paths whose frame at t=0 is the source, at t=1 the target."""

    def __init__(self, native, method: str, interpolation: str):
        self._native = native
        self.method = method
        self.interpolation = interpolation
        self._paths: Optional[VertexPaths] = None

    @property
    def vertex_count(self) -> int:
        """K, the number of vertices of the superpolygon."""
        return self._native.vertex_count

    @property
    def info(self) -> "_native.PolygonMorphInfo":
        """What the decomposition found, as attributes: core_components, absorbed_parts,
        grown_parts, contained, harmonic_fallbacks (parts that harmonic growing could not mesh or
        trace: Projection used) and harmonic_fallback_reasons (that count by reason: degenerate,
        sliver, tiny_feature, chains_cross, refinement_cap, boundary_lost, solver, streamline).
        `info.as_dict()` gives a plain dict; `info["name"]` also works."""
        return self._native.info

    @property
    def paths(self) -> VertexPaths:
        """Every vertex's path in CSR form (computed on first use; Perimeter paths can be long)."""
        if self._paths is None:
            self._paths = VertexPaths(*self._native.paths())
        return self._paths

    def at(self, t: float) -> np.ndarray:
        """The frame at time t in [0, 1] (clamped): (K, 2)."""
        return self.sample([t])[0]

    def sample(self, times) -> np.ndarray:
        """Frames at the given times: (T, K, 2). Each vertex moves at constant speed on its path."""
        return self._native.sample(_times(times), interpolation=self.interpolation)

    def __repr__(self) -> str:
        return f"<PolygonMorph {self.method} K={self.vertex_count} {self.info}>"


def morph_polygons(
    source,
    target,
    method: str = DEFAULT_METHOD_2D,
    spacing: Optional[float] = None,
    interpolation: str = DEFAULT_INTERPOLATION,
    timing: str = DEFAULT_TIMING,
) -> PolygonMorph:
    """Growth morph from simple polygon `source` (N,2) to simple polygon `target` (M,2).

    method: "harmonic" (the default: streamlines of a harmonic field, so the front is a level curve
        that never folds, never uncovers the core and never leaves A∪B) | "perimeter" |
        "midpoint" | "projection" (the report's three, §4.2.1).
    spacing: optional equidistant resampling; edges are split into pieces no longer than this.
    interpolation: "linear" | "spline" (centripetal Catmull–Rom through the path points).
    timing (harmonic): "area" — each part's front is the level curve that has swept the share t
        of the part's area, so parts grow evenly; "level" — the front is u = 1 - t exactly.
    Raises ValueError naming the problem for bad input.
    """
    _check_choice("growth method", method, METHODS_2D)
    _check_choice("harmonic timing", timing, TIMINGS)
    _check_choice("interpolation", interpolation, INTERPOLATIONS)
    a = _as_points("source", source, 2)
    b = _as_points("target", target, 2)
    if spacing is not None:
        spacing = float(spacing)
        if not np.isfinite(spacing) or spacing <= 0:
            raise ValueError(f"spacing must be a positive number, got {spacing}")
    return PolygonMorph(_native.morph_polygons(a, b, method=method, spacing=spacing, timing=timing), method, interpolation)


def _as_mesh(name: str, mesh):
    try:
        vertices, triangles = mesh
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (vertices (V,3), triangles (F,3)) pair") from None
    v = _as_points(f"{name} vertices", vertices, 3)
    try:
        f = np.asarray(triangles)
    except (TypeError, ValueError):
        raise ValueError(f"{name} triangles must be an (F, 3) array of vertex indices") from None
    if f.ndim != 2 or f.shape[1] != 3 or (f.size and not np.issubdtype(f.dtype, np.integer)):
        raise ValueError(f"{name} triangles must be an (F, 3) array of integer vertex indices, got shape {f.shape}")
    return v, np.ascontiguousarray(f, dtype=np.int64)


class MeshPiece:
    """One mesh of a 3D growth morph: fixed faces, vertices that move along vertex paths.

    visible: (t0, t1), the closed time interval in which the piece is shown.
    source_faces: (F,) the face of its input that each face lies in, so that materials and UVs
        carry over; -1 where unknown (after remeshing) or none (a growth front).
    source_inputs: (F,) each face's input, 0 (A) or 1 (B), for a piece made of both (harmonic
        growth); None for a piece of one input (A for piece 0, B for piece 1).
    rest_positions: (K,3) where each vertex lies while its face is shown whole (harmonic growth),
        for carrying UVs over; None where that is the input's own vertices.
    """

    def __init__(self, native, interpolation: str):
        self._native = native
        self.interpolation = interpolation
        self.faces = native.faces  # (F,3) int32
        self.source_faces = native.source_faces  # (F,) int32
        inputs, rest = native.source_inputs, native.rest_positions
        self.source_inputs = inputs if len(inputs) else None
        self.rest_positions = rest if len(rest) else None
        self.visible = tuple(native.visible)

    @property
    def vertex_count(self) -> int:
        return self._native.vertex_count

    @property
    def topological_distance(self) -> np.ndarray:
        """(K,) BFS steps from the chains: > 0 on C_out, < 0 on C_in, 0 on chains (Perimeter)."""
        return self._native.topological_distance

    def at(self, t: float) -> np.ndarray:
        """Vertex positions at time t: (K, 3). Outside `visible` the piece rests at its ends."""
        return self.sample([t])[0]

    def sample(self, times) -> np.ndarray:
        """Vertex positions at the given times: (T, K, 3)."""
        return self._native.sample(_times(times), interpolation=self.interpolation)

    def is_visible(self, t: float) -> bool:
        return self.visible[0] <= t <= self.visible[1]

    def __repr__(self) -> str:
        return f"<MeshPiece K={self.vertex_count} F={len(self.faces)} visible={self.visible}>"


class MeshMorph:
    """A 3D growth morph: `pieces`, what validation `repairs`ed, and decomposition `info`
    (chain_vertices, absorbed_parts, grown_parts, contained; `info.as_dict()` for a dict)."""

    def __init__(self, native, method: str, interpolation: str):
        self.method = method
        self.pieces = [MeshPiece(p, interpolation) for p in native.pieces]
        self.repairs = list(native.repairs)
        self.info = native.info

    def visible_pieces(self, t: float):
        return [p for p in self.pieces if p.is_visible(t)]

    def surface_at(self, t: float):
        """All pieces visible at t as one triangle soup: (vertices (V,3), triangles (F,3))."""
        vs, fs, offset = [], [], 0
        for p in self.visible_pieces(t):
            vs.append(p.at(t))
            fs.append(p.faces.astype(np.int64) + offset)
            offset += p.vertex_count
        return np.vstack(vs), np.vstack(fs)

    def __repr__(self) -> str:
        return f"<MeshMorph {self.method} pieces={len(self.pieces)} {self.info}>"


def morph_meshes(
    source,
    target,
    method: str = DEFAULT_METHOD_3D,
    edge_length: Optional[float] = None,
    interpolation: str = DEFAULT_INTERPOLATION,
    progress: Optional[Callable[[float], None]] = None,
    timing: str = DEFAULT_TIMING_3D,
    cell_size: Optional[float] = None,
) -> MeshMorph:
    """Growth morph from closed triangle mesh `source` to `target`, each a (V,3), (F,3) pair.

    method: "harmonic" (the default: each part of A∖B and B∖A is tetrahedralised with the
        inputs' own triangles as its boundary, and shrinks or grows by the level sets of a
        harmonic field, so every frame is a closed surface between the core and A∪B that shows
        the inputs' own skins wherever the growth has reached; three pieces: A at t = 0, the
        growth, B at t = 1) | "perimeter" (two pieces that swap at t=½) | "projection" (two
        pieces, straight paths). Perimeter and Projection frames are not closed surfaces in
        between (see docs).
    edge_length: optional isotropic remeshing of both inputs first.
    timing (harmonic): "speed" (the default) — each part's front moves at an even pace, so it
        never jumps; "area" — each part shows the share t of its volume; "level" — the front
        is the level u = t.
    cell_size (harmonic): the spacing of the points that fill the parts' insides (the fronts are
        that smooth there; near the surfaces their own triangles' size rules); default a
        fortieth of the diagonal.
    progress: called with a fraction in [0, 1] while the native code runs (GIL released).
    Raises ValueError naming the problem for bad input; safe repairs are listed in .repairs.
    """
    if method in METHODS_2D and method not in METHODS_3D:
        raise ValueError(f"{method} growing is 2D only so far; use one of: {', '.join(METHODS_3D)}")
    _check_choice("3D growth method", method, METHODS_3D)
    _check_choice("interpolation", interpolation, INTERPOLATIONS)
    _check_choice("harmonic timing", timing, TIMINGS)
    a = _as_mesh("source", source)
    b = _as_mesh("target", target)
    if edge_length is not None:
        edge_length = float(edge_length)
        if not np.isfinite(edge_length) or edge_length <= 0:
            raise ValueError(f"edge_length must be a positive number, got {edge_length}")
    if cell_size is not None:
        cell_size = float(cell_size)
        if not np.isfinite(cell_size) or cell_size <= 0:
            raise ValueError(f"cell_size must be a positive number, got {cell_size}")
    try:
        native = _native.morph_meshes(a, b, method=method, edge_length=edge_length, progress=progress, timing=timing,
                                      cell_size=cell_size)
    except MemoryError:
        raise MemoryError(f"morph_meshes ran out of memory on {len(a[1])} + {len(b[1])} triangles; nothing was "
                          f"kept (try a coarser mesh, or free memory)") from None
    return MeshMorph(native, method, interpolation)


def read_mesh(path: str):
    """A triangle mesh from OFF, OBJ, PLY or STL: (vertices (V,3), triangles (F,3))."""
    import os

    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    v, f = _native.read_mesh(path)
    return v, f.astype(np.int64)
