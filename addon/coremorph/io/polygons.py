"""Reading 2D polygons (JSON, text, SVG) and writing sampled morph frames."""

from __future__ import annotations

import json
import os
import re

import numpy as np

from .svg import read_svg_polygon

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf", re.IGNORECASE)


def _points(value, path: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{path}: points must be a list of [x, y] pairs") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{path}: points must be a list of [x, y] pairs, got shape {arr.shape}")
    return arr


def read_polygon(path: str) -> np.ndarray:
    """A polygon as (N,2) from JSON ({"points": [[x,y],...]} or [[x,y],...]), text or SVG."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    ext = os.path.splitext(path)[1].lower()
    if ext == ".svg":
        return read_svg_polygon(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    if ext == ".json" or text.lstrip().startswith(("{", "[")):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: invalid JSON ({exc})") from None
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


def write_frames_json(path: str, method: str, times, frames) -> None:
    """{"method": M, "times": [...], "frames": [[[x,y],...], ...]}."""
    doc = {
        "method": method,
        "times": [float(t) for t in times],
        "frames": np.asarray(frames).tolist(),
    }
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(doc, fh)
