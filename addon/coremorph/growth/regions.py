"""Growth between planar regions (no bpy): any number of contours per side, filled by the
even-odd rule, so that text grows into text. The design is in native region_morph.hpp: a
triangulation of A∪B whose part triangles show the sublevel sets of a harmonic field per part.
"""

from __future__ import annotations

from typing import List, NamedTuple, Optional

import numpy as np

from .. import _native
from .inputs import as_points, as_times, check_choice, positive_length
from .options import DEFAULT_TIMING, FILL_RULES, TIMINGS


class Region(NamedTuple):
    """A planar region: closed contours, each (N, 2), no repeated last point needed. Filled by
    the even-odd rule (a contour inside another is a hole, one inside that hole an island), as
    Blender fills 2D curves and text, or by the nonzero rule (SVG's default)."""

    contours: List[np.ndarray]
    fill_rule: str = "evenodd"


def shown_triangles(vertices, triangles, tol: float = 0.0) -> np.ndarray:
    """The triangles (F,3) of a region frame whose area in `vertices` (V,2) is above tol: the
    frame's region is their union (the others have collapsed)."""
    v = np.asarray(vertices, float)
    t = np.asarray(triangles)
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    return t[area > tol]


def as_region(value, name: str = "region") -> Region:
    """A Region from a Region, a list of (N,2) contours, one (N,2) array, or a dict
    {"contours": [...]} (as the CLI's JSON). Raises ValueError naming the bad contour."""
    if isinstance(value, Region):
        check_choice(f"{name} fill rule", value.fill_rule, FILL_RULES)
        return value
    fill_rule = "evenodd"
    if isinstance(value, dict):
        if "contours" not in value:
            raise ValueError(f'{name}: a dict region needs a "contours" key')
        fill_rule = check_choice(f"{name} fill rule", value.get("fill_rule", "evenodd"), FILL_RULES)
        value = value["contours"]
    if isinstance(value, np.ndarray) and value.ndim == 2:
        value = [value]
    try:
        items = list(value)
    except TypeError:
        raise ValueError(f"{name} must be a list of (N, 2) contours or one (N, 2) array") from None
    if items and np.ndim(items[0]) == 1:  # one contour given as a list of points
        items = [items]
    contours = [as_points(f"{name} contour {k}", c, 2) for k, c in enumerate(items)]
    if not contours:
        raise ValueError(f"{name} is empty: it has no contours")
    return Region(contours, fill_rule)


class RegionFrames:
    """A 2D region growth: `vertex_count` vertices that move with t, fixed `triangles` (F,3),
    counter-clockwise. A frame's region is the union of its non-degenerate triangles; at t=0 it
    is A, at t=1 it is B.

    pieces: (F,) per triangle, 0 core, 1 absorbed (of A only), 2 grown (of B only).
    info: core_components, absorbed_parts, grown_parts, seeded_parts, topology_events,
        mesh_vertices, mesh_triangles, repairs (`info.as_dict()` for a dict).
    """

    def __init__(self, native, timing: str):
        self._native = native
        self.timing = timing
        self.triangles = native.triangles
        self.pieces = native.pieces
        self.parts = native.parts

    @property
    def vertex_count(self) -> int:
        return self._native.vertex_count

    @property
    def info(self):
        return self._native.info

    @property
    def repairs(self) -> List[str]:
        return list(self._native.info.repairs)

    def at(self, t: float) -> np.ndarray:
        """Vertex positions at t in [0, 1] (clamped): (V, 2)."""
        return self.sample([t])[0]

    def sample(self, times) -> np.ndarray:
        """Vertex positions at the given times: (T, V, 2)."""
        return self._native.sample(as_times(times))

    def shown(self, vertices: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """The triangles with area above tol in a frame's vertices: (F', 3)."""
        return shown_triangles(vertices, self.triangles, tol)

    def __repr__(self) -> str:
        return f"<RegionFrames V={self.vertex_count} F={len(self.triangles)} {self.info}>"


def morph_regions(source, target, timing: str = DEFAULT_TIMING, max_edge: Optional[float] = None) -> RegionFrames:
    """Growth from region `source` to region `target` (see as_region for the forms taken).

    The core A∩B, the parts of A∖B and of B∖A may have any number of components, with holes;
    islands of one side grow from, or shrink to, a seed; holes close and open.
    timing: "area" — each part shows the share t of its area at t (even growth); "level" — the
        front is the level u = 1 - t of the part's harmonic field.
    max_edge: the mesh's longest edge (default: from the regions' size and stroke width).
    Even-odd contours that cross are filled by the nonzero rule instead, listed in `.repairs`.
    Raises ValueError naming the problem for bad input.
    """
    check_choice("timing", timing, TIMINGS)
    a = as_region(source, "source")
    b = as_region(target, "target")
    max_edge = positive_length("max_edge", max_edge)
    native = _native.morph_regions(a.contours, b.contours, timing=timing, max_edge=max_edge or 0.0,
                                   source_fill=a.fill_rule, target_fill=b.fill_rule)
    return RegionFrames(native, timing)
