"""Outline morphs of two simple polygons: K vertex paths, whose frame at t=0 is the source and
at t=1 the target (the report's Perimeter, Midpoint and Projection methods, and the outline form
of harmonic growth). Made by growth.planar, the one door for planar growth."""

from __future__ import annotations

from typing import NamedTuple, Optional

import numpy as np

from .. import _native
from .inputs import as_times


class VertexPaths(NamedTuple):
    """Vertex paths in CSR form: path k is points[offsets[k]:offsets[k+1]]."""

    offsets: np.ndarray  # (K+1,) int64
    points: np.ndarray  # (P, d) float64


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
        return self._native.sample(as_times(times), interpolation=self.interpolation)

    def __repr__(self) -> str:
        return f"<PolygonMorph {self.method} K={self.vertex_count} {self.info}>"


