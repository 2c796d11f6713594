"""Reading 2D polygons (JSON, text, SVG) and writing sampled morph frames."""

from __future__ import annotations

import json
import os
import re

import numpy as np

from .svg import read_svg_polygon, read_svg_region

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf", re.IGNORECASE)


def _points(value, path: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{path}: points must be a list of [x, y] pairs") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{path}: points must be a list of [x, y] pairs, got shape {arr.shape}")
    return arr


def _read_text(path: str) -> str:
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None


def _read_json(path: str, text: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: invalid JSON ({exc})") from None


def _is_json(path: str, text: str) -> bool:
    return os.path.splitext(path)[1].lower() == ".json" or text.lstrip().startswith(("{", "["))


def read_region(path: str):
    """A region from JSON ({"contours": [[[x,y],...],...], "fill_rule": "evenodd"|"nonzero"},
    or any polygon form), text (one contour) or SVG (every closed subpath, its fill-rule)."""
    from ..growth.regions import Region, as_region

    if os.path.splitext(path)[1].lower() == ".svg":
        if not os.path.isfile(path):
            raise ValueError(f"{path}: no such file")
        contours, rule = read_svg_region(path)
        return Region(contours, rule)
    text = _read_text(path)
    if _is_json(path, text):
        data = _read_json(path, text)
        if isinstance(data, dict) and "contours" in data:
            return as_region(data, path)
    return as_region([read_polygon(path)], path)


def read_polygon(path: str) -> np.ndarray:
    """A polygon as (N,2) from JSON ({"points": [[x,y],...]} or [[x,y],...]), text or SVG."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    if os.path.splitext(path)[1].lower() == ".svg":
        return read_svg_polygon(path)
    text = _read_text(path)
    if _is_json(path, text):
        data = _read_json(path, text)
        if isinstance(data, dict):
            if "points" not in data:
                raise ValueError(f'{path}: JSON object has no "points" key')
            data = data["points"]
        return _points(data, path)
    rows = []
    for lineno, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        nums = _NUMBER.findall(line)
        if len(nums) != 2:
            raise ValueError(f"{path}:{lineno}: expected 'x y' or 'x,y', got {line!r}")
        rows.append([float(v) for v in nums])
    return _points(rows, path) if rows else _points(np.zeros((0, 2)), path)


def write_region_frames_json(path: str, times, frames, triangles, info) -> None:
    """{"method": "harmonic", "format": "mesh", "times": [...], "info": {...}, "frames":
    [{"vertices": [[x,y],...], "triangles": [[i,j,k],...]}, ...]}: each frame's region is the union
    of its triangles (only the non-degenerate ones are listed; vertices keep one numbering)."""
    from ..growth.regions import shown_triangles

    out = [{"vertices": f.tolist(), "triangles": shown_triangles(f, triangles).tolist()} for f in np.asarray(frames)]
    doc = {"method": "harmonic", "format": "mesh", "times": [float(t) for t in times], "info": info, "frames": out}
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(doc, fh)


def write_frames_json(path: str, method: str, times, frames) -> None:
    """{"method": M, "times": [...], "frames": [[[x,y],...], ...]}."""
    doc = {
        "method": method,
        "times": [float(t) for t in times],
        "frames": np.asarray(frames).tolist(),
    }
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(doc, fh)
