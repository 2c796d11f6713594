"""3D growth morphs of closed triangle meshes (no bpy): pieces of fixed faces whose vertices
move along paths, a thin facade over the native core.

Determinism: the same inputs and options give the same output bytes (vertices, faces, frames,
info) in every run and process and under any COREMORPH_THREADS, for every 2D and 3D method,
as for regions and composites; see docs/architecture.md.
"""

from __future__ import annotations

from typing import Callable, Optional

import numpy as np

from .. import _native
from .inputs import as_mesh, as_times, check_choice, positive_length
from .options import DEFAULT_INTERPOLATION, DEFAULT_METHOD_3D, DEFAULT_TIMING_3D, INTERPOLATIONS, METHODS_2D, METHODS_3D, TIMINGS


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
        return self._native.sample(as_times(times), interpolation=self.interpolation)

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
    check_choice("3D growth method", method, METHODS_3D)
    check_choice("interpolation", interpolation, INTERPOLATIONS)
    check_choice("harmonic timing", timing, TIMINGS)
    a = as_mesh("source", source)
    b = as_mesh("target", target)
    edge_length = positive_length("edge_length", edge_length)
    cell_size = positive_length("cell_size", cell_size)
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
