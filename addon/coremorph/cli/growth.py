"""The growth commands: `grow2d` (regions or outlines, through growth.planar) and `grow3d`."""

from __future__ import annotations

import sys

import numpy as np

from ..growth import planar
from ..growth.meshes import morph_meshes, read_mesh
from ..growth.options import (DEFAULT_INTERPOLATION, DEFAULT_METHOD_2D, DEFAULT_METHOD_3D, DEFAULT_TIMING, DEFAULT_TIMING_3D,
                              INTERPOLATIONS, METHODS_2D, METHODS_3D, TIMINGS)
from .progress import ProgressLine


def add_parsers(sub) -> None:
    _add_grow2d(sub)
    _add_grow3d(sub)


def _add_grow2d(sub) -> None:
    g2 = sub.add_parser("grow2d", help="2D growth morph between two regions (text, shapes with holes)",
                        description="Grow region SOURCE into region TARGET. Inputs: JSON "
                        "({\"contours\": [[[x,y],...],...]}, filled even-odd, or one contour as "
                        "{\"points\": [[x,y],...]} or [[x,y],...]), text ('x y' per line) or SVG (every closed "
                        "subpath, with its fill-rule). Harmonic (the default) writes each frame as a filled "
                        "mesh {\"vertices\", \"triangles\"}; the other methods, and --outline, take one "
                        "simple polygon per side (the first closed path of an SVG) and write outlines.")
    g2.add_argument("source")
    g2.add_argument("target")
    g2.add_argument("--method", choices=METHODS_2D, default=DEFAULT_METHOD_2D,
                    help=f"default {DEFAULT_METHOD_2D}. harmonic: fronts are level curves of a harmonic field; "
                    "perimeter, midpoint, projection: the report's methods")
    g2.add_argument("--frames", type=int, default=30, help="frames from t=0 to t=1 inclusive")
    g2.add_argument("--out", required=True, help="output JSON with times and frames")
    g2.add_argument("--spacing", type=float, default=None, help="equidistant resampling spacing (harmonic regions: the mesh's longest edge)")
    g2.add_argument("--interpolation", choices=INTERPOLATIONS, default=DEFAULT_INTERPOLATION)
    g2.add_argument("--timing", choices=TIMINGS, default=DEFAULT_TIMING,
                    help="harmonic: fronts that sweep even areas (area) or u = 1 - t (level)")
    g2.add_argument("--svg", default=None, help="also write a filmstrip of the frames")
    g2.add_argument("--outline", action="store_true",
                    help="harmonic: the outline morph of one simple polygon per side (frames as outlines)")
    g2.set_defaults(run=_grow2d)


def _add_grow3d(sub) -> None:
    g3 = sub.add_parser("grow3d", help="3D growth morph between two closed triangle meshes",
                        description="Grow closed mesh SOURCE into closed mesh TARGET (OBJ, OFF, PLY or STL). "
                        "Writes DIR/frame_0000.obj … (the surface visible at each time) and DIR/morph.json.")
    g3.add_argument("source")
    g3.add_argument("target")
    g3.add_argument("--method", choices=METHODS_3D, default=DEFAULT_METHOD_3D)
    g3.add_argument("--frames", type=int, default=24)
    g3.add_argument("--out", required=True, help="output directory")
    g3.add_argument("--edge-length", type=float, default=None, help="isotropic remeshing edge length")
    g3.add_argument("--interpolation", choices=INTERPOLATIONS, default=DEFAULT_INTERPOLATION)
    g3.add_argument("--timing", choices=TIMINGS, default=DEFAULT_TIMING_3D,
                    help="harmonic: speed (an even pace, the default), area (even volume) or level (u = t)")
    g3.add_argument("--cell-size", type=float, default=None,
                    help="harmonic: the spacing of the parts' interior points (default: a 40th of the diagonal)")
    g3.set_defaults(run=_grow3d)


def _grow2d(args) -> int:
    if args.frames < 2:
        raise ValueError(f"--frames must be at least 2, got {args.frames}")
    if planar.frame_form(args.method, args.outline) == planar.REGIONS:
        return _grow_regions(args)
    return _grow_outlines(args)


def _grow_regions(args) -> int:
    """Region growth: every contour, mesh frames."""
    from ..io.polygons import read_region, write_region_frames_json

    source, target = read_region(args.source), read_region(args.target)
    morph = planar.grow_planar(source, target, args.method, spacing=args.spacing, timing=args.timing)
    times = np.linspace(0.0, 1.0, args.frames)
    frames = morph.sample(times)
    info = morph.info.as_dict()
    write_region_frames_json(args.out, times, frames, morph.triangles, info)
    if args.svg:
        from ..io.svg import write_region_filmstrip

        write_region_filmstrip(args.svg, frames, morph.triangles, times, source.contours, target.contours)
    for repair in morph.repairs:
        print(f"warning: {repair}", file=sys.stderr)
    print(f"{args.out}: {args.frames} frames of {morph.vertex_count} vertices and {len(morph.triangles)} triangles "
          f"({info['absorbed_parts']} parts absorbed, {info['grown_parts']} grown, {info['core_components']} core "
          f"component(s), {info['topology_events']} topology events)", file=sys.stderr)
    return 0


def _grow_outlines(args) -> int:
    """Outline growth: one simple polygon per side, frames as outlines."""
    from ..io.polygons import read_polygon, write_frames_json

    source = read_polygon(args.source)
    target = read_polygon(args.target)
    morph = planar.grow_planar(source, target, args.method, outline=True, spacing=args.spacing, timing=args.timing,
                               interpolation=args.interpolation)
    times = np.linspace(0.0, 1.0, args.frames)
    frames = morph.sample(times)
    write_frames_json(args.out, args.method, times, frames)
    if args.svg:
        from ..io.svg import write_filmstrip

        write_filmstrip(args.svg, frames, times, source, target)
    info = morph.info
    print(f"{args.out}: {args.frames} frames of {morph.vertex_count} vertices "
          f"({info.absorbed_parts} parts absorbed, {info.grown_parts} grown, "
          f"{info.core_components} core component(s))", file=sys.stderr)
    return 0


def _grow3d(args) -> int:
    from ..io.meshes import write_mesh_frames

    if args.frames < 2:
        raise ValueError(f"--frames must be at least 2, got {args.frames}")
    source, target = read_mesh(args.source), read_mesh(args.target)
    bar = ProgressLine("grow3d")
    try:
        morph = morph_meshes(source, target, method=args.method, edge_length=args.edge_length,
                             interpolation=args.interpolation, progress=bar, timing=args.timing,
                             cell_size=args.cell_size)
    finally:
        bar.done()
    times = np.linspace(0.0, 1.0, args.frames)
    write_mesh_frames(args.out, morph, times)
    for r in morph.repairs:
        print(f"repaired: {r}", file=sys.stderr)
    print(f"{args.out}: {args.frames} frames, {len(morph.pieces)} pieces "
          f"({morph.info.absorbed_parts} parts absorbed, {morph.info.grown_parts} grown)", file=sys.stderr)
    return 0
