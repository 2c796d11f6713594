"""Landmark files: JSON {"landmarks": {name: [x,y,z]}}, MeshLab PickedPoints (.pp), sidecars."""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from typing import Dict, Optional

import numpy as np


def _point(value, where: str) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be three numbers") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{where} must be three finite numbers, got {value!r}")
    return p


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate landmark name {key!r}")
        out[key] = value
    return out


def read_landmarks(path: str) -> Dict[str, np.ndarray]:
    """{name: (3,)} from JSON or MeshLab .pp; refuses duplicate names and malformed points."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such landmark file")
    if path.lower().endswith(".pp"):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as exc:
            raise ValueError(f"{path}: corrupt PickedPoints file ({exc})") from None
        out = {}
        for el in root.iter("point"):
            name = el.get("name")
            if name is None:
                raise ValueError(f"{path}: a point has no name")
            if name in out:
                raise ValueError(f"{path}: duplicate landmark name {name!r}")
            try:
                out[name] = _point([float(el.get(k)) for k in ("x", "y", "z")], f"{path}: landmark {name!r}")
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{path}: landmark {name!r} is not three numbers") from exc
        if not out:
            raise ValueError(f"{path}: no points")
        return out
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: corrupt landmark JSON ({exc})") from None
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("landmarks"), dict):
        raise ValueError(f'{path}: expected {{"landmarks": {{"name": [x, y, z], ...}}}}')
    return {name: _point(p, f"{path}: landmark {name!r}") for name, p in doc["landmarks"].items()}


def write_landmarks(path: str, landmarks: Dict[str, np.ndarray]) -> None:
    with open(path, "w", encoding="utf-8") as fh:
        json.dump({"landmarks": {k: [float(x) for x in v] for k, v in landmarks.items()}}, fh, indent=1)


def sidecar_path(mesh_path: str) -> Optional[str]:
    """FACE.landmarks.json beside FACE.obj, if it exists."""
    path = os.path.splitext(mesh_path)[0] + ".landmarks.json"
    return path if os.path.isfile(path) else None
