"""Landmark files: JSON {"landmarks": {name: [x,y,z]}}, MeshLab PickedPoints (.pp), dlib/iBUG
.pts, and sidecars."""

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


def read_pts(path: str) -> np.ndarray:
    """The points of a dlib/iBUG .pts file: (N, 2), or (N, 3) where a z column exists.

    The format: "version: 1", "n_points: N", then "{", N lines of coordinates, "}".
    Raises ValueError naming the line for a missing header or brace, a wrong count or a
    coordinate that is not a finite number."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such landmark file")
    with open(path, encoding="utf-8", errors="replace") as fh:
        lines = [(k + 1, line.strip()) for k, line in enumerate(fh) if line.strip()]
    count, body, opened = None, [], None
    for number, line in lines:
        if opened is None:
            key, _, value = line.partition(":")
            if line == "{":
                opened = number
            elif key.strip() == "n_points":
                try:
                    count = int(value)
                except ValueError:
                    raise ValueError(f"{path}: line {number}: n_points must be a whole number, got {value.strip()!r}") from None
            elif key.strip() != "version":
                raise ValueError(f"{path}: line {number}: expected 'version:', 'n_points:' or '{{', got {line!r}")
        elif line == "}":
            break
        else:
            body.append((number, line))
    else:
        if opened is None:
            raise ValueError(f"{path}: no '{{' opens the points")
        raise ValueError(f"{path}: no '}}' closes the points opened on line {opened}")
    if count is None:
        raise ValueError(f"{path}: no 'n_points:' line")
    if len(body) != count:
        raise ValueError(f"{path}: n_points says {count}, but {len(body)} points are given")
    rows = []
    for number, line in body:
        try:
            row = [float(x) for x in line.split()]
        except ValueError:
            raise ValueError(f"{path}: line {number}: coordinates must be numbers, got {line!r}") from None
        if len(row) not in (2, 3) or (rows and len(row) != len(rows[0])) or not all(np.isfinite(row)):
            raise ValueError(f"{path}: line {number}: expected 2 or 3 finite coordinates like the others, got {line!r}")
        rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(count, -1)


def write_pts(path: str, points) -> None:
    """Writes (N, 2) or (N, 3) points as a dlib/iBUG .pts file."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3) or not np.all(np.isfinite(pts)):
        raise ValueError(f"a .pts file holds (N, 2) or (N, 3) finite points, got shape {pts.shape}")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"version: 1\nn_points: {len(pts)}\n{{\n")
        for p in pts:
            fh.write(" ".join(repr(float(x)) for x in p) + "\n")
        fh.write("}\n")


def pts_names(count: int):
    """The landmark names of the points of a .pts file, p00 … (as the ibug68 template's)."""
    return [f"p{k:02d}" for k in range(count)]


def read_landmarks(path: str) -> Dict[str, np.ndarray]:
    """{name: (3,)} from JSON, MeshLab .pp or dlib/iBUG .pts (named p00 …, z = 0 for 2D files);
    refuses duplicate names and malformed points."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such landmark file")
    if path.lower().endswith(".pts"):
        pts = read_pts(path)
        pts3 = np.c_[pts, np.zeros(len(pts))] if pts.shape[1] == 2 else pts
        return dict(zip(pts_names(len(pts3)), pts3))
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


SIDECAR_ENDINGS = (".landmarks.json", ".pts", ".pp")


def sidecar_path(mesh_path: str) -> Optional[str]:
    """FACE.landmarks.json (else FACE.pts, else FACE.pp) beside FACE.obj or a photograph, if it
    exists."""
    for ending in SIDECAR_ENDINGS:
        path = os.path.splitext(mesh_path)[0] + ending
        if os.path.isfile(path):
            return path
    return None
