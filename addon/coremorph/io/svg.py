"""Minimal SVG reading (closed outlines, curves flattened) and filmstrip writing."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from typing import List, Optional

import numpy as np

_TOKEN = re.compile(r"[MmLlHhVvCcSsQqTtAaZz]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_CURVE_STEPS = 16
_ARITY = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}


def _bezier(points: np.ndarray, steps: int = _CURVE_STEPS) -> np.ndarray:
    """Points of a Bézier curve (without its first control point), by de Casteljau."""
    ts = np.linspace(0.0, 1.0, steps + 1)[1:]
    out = []
    for t in ts:
        p = points.copy()
        while len(p) > 1:
            p = (1 - t) * p[:-1] + t * p[1:]
        out.append(p[0])
    return np.array(out)


def _arc(p0, rx, ry, phi, large, sweep, p1) -> np.ndarray:
    """Elliptical arc as points (SVG implementation notes, F.6.5), without p0."""
    if rx == 0 or ry == 0:
        return np.array([p1])
    c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))
    dx, dy = (p0[0] - p1[0]) / 2, (p0[1] - p1[1]) / 2
    x1, y1 = c * dx + s * dy, -s * dx + c * dy
    rx, ry = abs(rx), abs(ry)
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1:
        rx, ry = rx * math.sqrt(lam), ry * math.sqrt(lam)
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    f = math.sqrt(max(0.0, num / den)) if den else 0.0
    if large == sweep:
        f = -f
    cx1, cy1 = f * rx * y1 / ry, -f * ry * x1 / rx
    cx = c * cx1 - s * cy1 + (p0[0] + p1[0]) / 2
    cy = s * cx1 + c * cy1 + (p0[1] + p1[1]) / 2
    a0 = math.atan2((y1 - cy1) / ry, (x1 - cx1) / rx)
    a1 = math.atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx)
    da = a1 - a0
    if sweep and da < 0:
        da += 2 * math.pi
    elif not sweep and da > 0:
        da -= 2 * math.pi
    ts = a0 + da * np.linspace(0, 1, _CURVE_STEPS + 1)[1:]
    xs, ys = rx * np.cos(ts), ry * np.sin(ts)
    return np.c_[c * xs - s * ys + cx, s * xs + c * ys + cy]


def parse_path(d: str) -> List[np.ndarray]:
    """Subpaths of SVG path data as (N,2) point arrays, with a flag of closure in order."""
    tokens = _TOKEN.findall(d)
    subpaths, current, closed = [], [], []
    pos = np.zeros(2)
    start = np.zeros(2)
    last_ctrl = None
    cmd = None
    i = 0

    def take(n):
        nonlocal i
        if i + n > len(tokens) or any(t.isalpha() for t in tokens[i:i + n]):
            raise ValueError(f"SVG path data is malformed near token {i}: {' '.join(tokens[i:i + 4])!r}")
        vals = [float(t) for t in tokens[i:i + n]]
        i += n
        return vals

    def finish(is_closed):
        nonlocal current
        if current:
            subpaths.append((np.array(current), is_closed))
        current = []

    while i < len(tokens):
        if tokens[i].isalpha():
            cmd = tokens[i]
            i += 1
        elif cmd is None:
            raise ValueError("SVG path data must start with a command")
        upper, rel = cmd.upper(), cmd.islower()
        base = pos if rel else np.zeros(2)
        if upper == "Z":
            finish(True)
            pos = start.copy()
            last_ctrl = None
            cmd = None
            continue
        vals = take(_ARITY[upper])
        if upper == "M":
            finish(False)
            pos = base + vals
            start = pos.copy()
            current = [pos.copy()]
            cmd = "l" if rel else "L"
            last_ctrl = None
            continue
        if not current:
            current = [pos.copy()]
        if upper == "L":
            pts, last_ctrl = [base + vals], None
        elif upper == "H":
            pts, last_ctrl = [np.array([(pos[0] if rel else 0) + vals[0], pos[1]])], None
        elif upper == "V":
            pts, last_ctrl = [np.array([pos[0], (pos[1] if rel else 0) + vals[0]])], None
        elif upper in "CS":
            if upper == "C":
                c1, c2, end = base + vals[0:2], base + vals[2:4], base + vals[4:6]
            else:
                c1 = 2 * pos - last_ctrl if last_ctrl is not None else pos.copy()
                c2, end = base + vals[0:2], base + vals[2:4]
            pts = list(_bezier(np.array([pos, c1, c2, end])))
            last_ctrl = c2
        elif upper in "QT":
            if upper == "Q":
                c1, end = base + vals[0:2], base + vals[2:4]
            else:
                c1 = 2 * pos - last_ctrl if last_ctrl is not None else pos.copy()
                end = base + vals[0:2]
            pts = list(_bezier(np.array([pos, c1, end])))
            last_ctrl = c1
        else:  # A
            end = base + vals[5:7]
            pts = list(_arc(pos, vals[0], vals[1], vals[2], bool(vals[3]), bool(vals[4]), end))
            last_ctrl = None
        current.extend(pts)
        pos = np.array(pts[-1], dtype=float)
    finish(False)
    return subpaths


def _closed_outlines(path: str):
    """(element, (N,2) points with y pointing up) for every closed subpath of every path,
    polygon and rect of an SVG file, in document order, read as they are asked for."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{path}: not a valid SVG file ({exc})") from None
    for el in root.iter():
        tag = el.tag.rsplit("}", 1)[-1] if isinstance(el.tag, str) else ""
        try:
            with np.errstate(all="ignore"):  # inf/nan in the file: refused below
                if tag == "path":
                    found = [sub for sub, closed in parse_path(el.get("d", ""))
                             if closed or (len(sub) > 2 and np.allclose(sub[0], sub[-1]))]
                else:
                    one = _element_points(tag, el)
                    found = [] if one is None else [one]
        except ValueError as exc:
            raise ValueError(f"{path}: <{tag}> {exc}") from None
        for pts in found:
            if not np.all(np.isfinite(pts)):
                raise ValueError(f"{path}: <{tag}> has a non-finite coordinate")
            if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
                pts = pts[:-1]
            yield el, pts * np.array([1.0, -1.0])  # SVG's y axis points down


def read_svg_polygon(path: str) -> np.ndarray:
    """The first closed path, polygon or rect of an SVG file, as (N,2) with y pointing up."""
    for _el, pts in _closed_outlines(path):
        return pts
    raise ValueError(f"{path}: no closed path, polygon or rect found")


def _fill_rule(el) -> str:
    """An element's fill-rule, from its attribute or style; SVG's default is nonzero."""
    rule = el.get("fill-rule")
    for item in el.get("style", "").split(";"):
        key, _, value = item.partition(":")
        if key.strip() == "fill-rule":
            rule = value.strip()
    return "evenodd" if rule == "evenodd" else "nonzero"


def read_svg_region(path: str):
    """Every closed subpath of every path, polygon and rect of an SVG file, y pointing up, as
    (contours, fill rule): even-odd when every element says so, else nonzero (SVG's default)."""
    contours, rules = [], set()
    for el, pts in _closed_outlines(path):
        contours.append(pts)
        rules.add(_fill_rule(el))
    if not contours:
        raise ValueError(f"{path}: no closed path, polygon or rect found")
    return contours, ("evenodd" if rules == {"evenodd"} else "nonzero")


def _element_points(tag: str, el) -> Optional[np.ndarray]:
    """The outline of one polygon or rect element, or None (other tags; paths have subpaths)."""
    with np.errstate(all="ignore"):  # inf/nan in the file: refused by the caller
        pts = None
        if tag == "polygon":
            nums = [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", el.get("points", ""))]
            if len(nums) >= 6 and len(nums) % 2 == 0:
                pts = np.array(nums).reshape(-1, 2)
        elif tag == "rect":
            x, y = float(el.get("x", 0)), float(el.get("y", 0))
            w, h = float(el.get("width", 0)), float(el.get("height", 0))
            pts = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])
        return pts


def write_region_filmstrip(path: str, frames: np.ndarray, triangles: np.ndarray, times, source=(), target=()) -> None:
    """An SVG strip of region frames (T,V,2) over fixed triangles (F,3): each frame's shown
    triangles filled, the source and target contours (lists of (N,2)) as grey outlines."""
    from ..growth.regions import shown_triangles

    frames = np.asarray(frames)
    pts = np.vstack([frames.reshape(-1, 2)] + [np.asarray(c) for c in list(source) + list(target)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = max(hi - lo) or 1.0
    cell, pad = 120.0, 10.0
    scale = (cell - 2 * pad) / size
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{cell * len(frames):.0f}" height="{cell + 20:.0f}">',
             '<rect width="100%" height="100%" fill="white"/>']

    def xy(p, ox):
        return f"{ox + pad + (p[0] - lo[0]) * scale:.2f},{pad + (hi[1] - p[1]) * scale:.2f}"

    for k, (frame, t) in enumerate(zip(frames, times)):
        ox = k * cell
        for ghosts in (source, target):
            if len(ghosts):
                d = " ".join("M" + " L".join(xy(p, ox) for p in c) + " Z" for c in ghosts)
                parts.append(f'<path d="{d}" fill="none" stroke="#bbb" stroke-width="0.7"/>')
        d = " ".join("M" + " L".join(xy(p, ox) for p in frame[t3]) + " Z" for t3 in shown_triangles(frame, triangles))
        # A hairline stroke of the fill's colour closes the seams between triangles.
        parts.append(f'<path d="{d}" fill="#3a7bd5" stroke="#3a7bd5" stroke-width="0.3" fill-rule="nonzero"/>')
        parts.append(f'<text x="{ox + cell / 2:.1f}" y="{cell + 14:.1f}" font-size="12" text-anchor="middle" font-family="sans-serif">t={t:.2f}</text>')
    parts.append("</svg>")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(parts) + "\n")


def write_filmstrip(path: str, frames: np.ndarray, times, source=None, target=None) -> None:
    """An SVG strip of frames (T,K,2) side by side, each labelled with its time."""
    frames = np.asarray(frames)
    lo = frames.reshape(-1, 2).min(axis=0)
    hi = frames.reshape(-1, 2).max(axis=0)
    size = max(hi - lo) or 1.0
    cell, pad = 120.0, 10.0
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{cell * len(frames):.0f}" height="{cell + 20:.0f}">',
        '<rect width="100%" height="100%" fill="white"/>',
    ]
    scale = (cell - 2 * pad) / size

    def path_d(poly, ox):
        pts = [(ox + pad + (x - lo[0]) * scale, pad + (hi[1] - y) * scale) for x, y in poly]
        return "M" + " L".join(f"{x:.2f},{y:.2f}" for x, y in pts) + " Z"

    for k, (frame, t) in enumerate(zip(frames, times)):
        ox = k * cell
        for ghost in (source, target):
            if ghost is not None:
                parts.append(f'<path d="{path_d(ghost, ox)}" fill="none" stroke="#bbb" stroke-width="0.7"/>')
        parts.append(f'<path d="{path_d(frame, ox)}" fill="#3a7bd5" fill-opacity="0.8" fill-rule="nonzero" stroke="#123" stroke-width="0.8"/>')
        parts.append(f'<text x="{ox + cell / 2:.1f}" y="{cell + 14:.1f}" font-size="12" text-anchor="middle" font-family="sans-serif">t={t:.2f}</text>')
    parts.append("</svg>")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(parts) + "\n")
