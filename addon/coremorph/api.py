"""The plain-Python API: thin facades over the native core. No bpy here."""

from __future__ import annotations

from typing import NamedTuple, Optional

import numpy as np

from . import _native

METHODS_2D = ("perimeter", "midpoint", "projection")
INTERPOLATIONS = ("linear", "spline")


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
    def info(self) -> dict:
        """What the decomposition found: core_components, absorbed_parts, grown_parts, contained."""
        return dict(self._native.info)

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
        ts = np.asarray(times, dtype=np.float64).reshape(-1)
        if not np.all(np.isfinite(ts)):
            raise ValueError("times must be finite numbers")
        return self._native.sample(ts, self.interpolation)

    def __repr__(self) -> str:
        return f"<PolygonMorph {self.method} K={self.vertex_count} {self.info}>"


def morph_polygons(
    source,
    target,
    method: str = "perimeter",
    spacing: Optional[float] = None,
    interpolation: str = "linear",
) -> PolygonMorph:
    """Growth morph from simple polygon `source` (N,2) to simple polygon `target` (M,2).

    method: "perimeter" | "midpoint" | "projection" (report §4.2.1).
    spacing: optional equidistant resampling; edges are split into pieces no longer than this.
    interpolation: "linear" | "spline" (centripetal Catmull–Rom through the path points).
    Raises ValueError naming the problem for bad input.
    """
    _check_choice("growth method", method, METHODS_2D)
    _check_choice("interpolation", interpolation, INTERPOLATIONS)
    a = _as_points("source", source, 2)
    b = _as_points("target", target, 2)
    if spacing is not None:
        spacing = float(spacing)
        if not np.isfinite(spacing) or spacing <= 0:
            raise ValueError(f"spacing must be a positive number, got {spacing}")
    return PolygonMorph(_native.morph_polygons(a, b, method, spacing), method, interpolation)
