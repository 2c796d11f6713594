"""Checks of what a growth call is given: points, meshes, times, choices and lengths. Each
raises ValueError naming the argument and the problem, before any native work starts."""

from __future__ import annotations

from typing import Optional

import numpy as np


def as_points(name: str, value, dim: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an (N, {dim}) array of numbers: {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ValueError(f"{name} must be an (N, {dim}) array of coordinates, got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def as_times(values) -> np.ndarray:
    ts = np.asarray(values, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(ts)):
        raise ValueError("times must be finite numbers")
    return ts


def check_choice(name: str, value: str, choices) -> str:
    if value not in choices:
        raise ValueError(f"unknown {name} {value!r} (expected one of: {', '.join(choices)})")
    return value


def as_mesh(name: str, mesh):
    try:
        vertices, triangles = mesh
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (vertices (V,3), triangles (F,3)) pair") from None
    v = as_points(f"{name} vertices", vertices, 3)
    try:
        f = np.asarray(triangles)
    except (TypeError, ValueError):
        raise ValueError(f"{name} triangles must be an (F, 3) array of vertex indices") from None
    if f.ndim != 2 or f.shape[1] != 3 or (f.size and not np.issubdtype(f.dtype, np.integer)):
        raise ValueError(f"{name} triangles must be an (F, 3) array of integer vertex indices, got shape {f.shape}")
    return v, np.ascontiguousarray(f, dtype=np.int64)


def positive_length(name: str, value) -> Optional[float]:
    """None, or value as a positive finite float."""
    if value is None:
        return None
    length = float(value)
    if not np.isfinite(length) or length <= 0:
        raise ValueError(f"{name} must be a positive number, got {length}")
    return length
