"""The one door for planar growth: which engine a method uses, and in which form its frames come.

Every caller (the Python API, the CLI and the Blender operator) asks here, so that a method name
means the same engine everywhere:
- "harmonic" grows regions (any contours, holes, islands, words; fixed triangles whose vertices
  move), unless the caller asks for outlines: then one simple polygon per side, frames as K
  vertex paths (the outline form of the same harmonic field);
- "perimeter", "midpoint" and "projection" (the report's three) always give outlines.
"""

from __future__ import annotations

from typing import Optional, Union

from .. import _native
from .inputs import as_points, check_choice, positive_length
from .options import DEFAULT_INTERPOLATION, DEFAULT_METHOD_2D, DEFAULT_TIMING, INTERPOLATIONS, METHODS_2D, TIMINGS
from . import regions
from .polygons import PolygonMorph
from .regions import RegionFrames

REGIONS, OUTLINES = "regions", "outlines"


def frame_form(method: str, outline: bool = False) -> str:
    """REGIONS or OUTLINES: what `grow_planar` makes for this method (so that a caller knows
    which inputs to gather: every contour of a shape, or its one simple polygon)."""
    check_choice("growth method", method, METHODS_2D)
    return REGIONS if method == "harmonic" and not outline else OUTLINES


def grow_planar(
    source,
    target,
    method: str = DEFAULT_METHOD_2D,
    *,
    outline: bool = False,
    spacing: Optional[float] = None,
    timing: str = DEFAULT_TIMING,
    interpolation: str = DEFAULT_INTERPOLATION,
) -> Union[RegionFrames, PolygonMorph]:
    """Growth from planar shape `source` to `target`, by `method`, in the form frame_form gives.

    Regions take any form growth.regions.as_region takes; outlines take one (N, 2) simple polygon
    per side. spacing: regions, the mesh's longest edge; outlines, equidistant resampling.
    interpolation applies to outlines (region vertices move on their own paths).
    Raises ValueError naming the problem for bad input.
    """
    check_choice("harmonic timing", timing, TIMINGS)
    check_choice("interpolation", interpolation, INTERPOLATIONS)
    spacing = positive_length("spacing", spacing)
    if frame_form(method, outline) == REGIONS:
        return regions.morph_regions(source, target, timing=timing, max_edge=spacing)
    a = as_points("source", source, 2)
    b = as_points("target", target, 2)
    return PolygonMorph(_native.morph_polygons(a, b, method=method, spacing=spacing, timing=timing), method,
                        interpolation)


def morph_polygons(
    source,
    target,
    method: str = DEFAULT_METHOD_2D,
    spacing: Optional[float] = None,
    interpolation: str = DEFAULT_INTERPOLATION,
    timing: str = DEFAULT_TIMING,
) -> PolygonMorph:
    """Growth morph from simple polygon `source` (N,2) to simple polygon `target` (M,2), as outlines.

    method: "harmonic" (the default: streamlines of a harmonic field, so the front is a level curve
        that never folds, never uncovers the core and never leaves A∪B) | "perimeter" |
        "midpoint" | "projection" (the report's three, §4.2.1). For shapes with holes or several
        contours (text), use morph_regions, or grow_planar.
    spacing: optional equidistant resampling; edges are split into pieces no longer than this.
    interpolation: "linear" | "spline" (centripetal Catmull–Rom through the path points).
    timing (harmonic): "area" — each part's front is the level curve that has swept the share t
        of the part's area, so parts grow evenly; "level" — the front is u = 1 - t exactly.
    Raises ValueError naming the problem for bad input.
    """
    return grow_planar(source, target, method, outline=True, spacing=spacing, timing=timing, interpolation=interpolation)
