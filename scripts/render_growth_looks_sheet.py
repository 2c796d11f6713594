"""docs/growth_looks.png: 3D harmonic growth through the Growth Morph operator, rendered in Cycles at
t = 0, 0.1, 0.25, 0.5, 0.75, 0.9 and 1 (left to right), one row per pair:

- sphere → sphere with horn, with a cap material (green) that shows where the fronts are;
- a ball → CGAL's hand, the caps in the hand's material (the default);
- CGAL's bunny → armadillo, each with Smart UV Project UVs and its own checker texture, the caps
  taking the armadillo's texture projected from its nearest surface point (the default);
- CGAL's bear → bear_bis, textured the same way, with a cap material.

With `--rows held-out` it renders the looks report's held-out pairs instead (CGAL creatures no
setting was chosen on, `solids3d.held_out_pairs()`), each textured the same way with caps in B's
texture, to OUT/growth_looks_held_out.png.

    blender -b --factory-startup --python scripts/render_growth_looks_sheet.py -- --out docs \
        [--pixels-per-unit 90] [--samples 16] [--rows report|held-out]

A seam, a tear or a smear in the checkers shows a wrong UV; a jump between neighbouring frames
shows a pop. Single frames go to OUT/frames_growth_looks (OUT/frames_growth_looks_held_out).
"""

import math
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path[:0] = [os.path.join(ROOT, "addon"), os.path.join(ROOT, "tests"), HERE]

import render_sheet  # noqa: E402
import solids3d  # noqa: E402

TIMES = (0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)
KEYS = 20  # shape keys at t = k / 20: every time above is a key, not a blend of two
WIDTH = 3.6  # of a tile, in scene units: the horn's bend fits
GAP = 0.35  # between rows


def smart_uvs(obj):
    """Gives obj a UV map by Blender's Smart UV Project (its defaults)."""
    for o in bpy.context.view_layer.objects:
        o.select_set(o is obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project()
    bpy.ops.object.mode_set(mode="OBJECT")


# Checker colours of the held-out rows' inputs, A's then B's, row by row.
HELD_OUT_COLOURS = ((0.2, 0.5, 0.9), (0.85, 0.15, 0.1), (0.1, 0.5, 0.3),
                    (0.55, 0.3, 0.1), (0.8, 0.6, 0.1), (0.3, 0.2, 0.7))


def held_out_rows():
    """pair_rows' rows for solids3d.held_out_pairs(), checkers on both inputs, caps in B's texture."""
    rows = []
    for k, (name, (a, b)) in enumerate(solids3d.held_out_pairs().items()):
        look = [("checker", HELD_OUT_COLOURS[(2 * k + i) % len(HELD_OUT_COLOURS)], (0.95, 0.92, 0.85)) for i in (0, 1)]
        rows.append((name, a, b, look[0], look[1], None, True))
    return rows


def pair_rows():
    """(name, A, B, A's look, B's look, cap material name or "", y-up model) per row."""
    built = solids3d.built_pairs()
    rows = [("horn", *built["sphere → sphere with horn"], ("plain", (0.25, 0.45, 0.8)),
             ("plain", (0.8, 0.45, 0.2)), (0.35, 0.75, 0.3), False)]
    if os.path.exists(solids3d.CGAL_DATA):
        cgal = solids3d.cgal_pairs()
        rows += [("hand", *cgal["ball → hand (CGAL hand.off)"], ("plain", (0.25, 0.45, 0.8)),
                  ("plain", (0.85, 0.6, 0.45)), None, False),
                 ("bunny", *cgal["bunny → armadillo (CGAL samples)"],
                  ("checker", (0.85, 0.15, 0.1), (0.95, 0.9, 0.85)), ("checker", (0.1, 0.2, 0.8), (0.95, 0.85, 0.3)),
                  None, True),
                 ("bear", *cgal["bear → bear_bis (CGAL samples)"],
                  ("checker", (0.55, 0.3, 0.1), (0.95, 0.9, 0.8)), ("checker", (0.1, 0.5, 0.3), (0.9, 0.9, 0.9)),
                  (0.8, 0.2, 0.6), True)]
    return rows


def upright(mesh, y_up):
    """The mesh turned about x by 90° where it stands on y (the sample meshes), as Blender's up is z."""
    v, f = mesh
    return (np.c_[v[:, 0], -v[:, 2], v[:, 1]] if y_up else np.asarray(v, float)), f


def input_object(name, mesh, location, look):
    obj = render_sheet.mesh_object(name, mesh, location)
    if look[0] == "plain":
        obj.data.materials.append(render_sheet.principled(name, look[1]))
    else:
        smart_uvs(obj)
        obj.data.materials.append(render_sheet.checker_material(name, look[1], look[2], squares=32, size=256))
    return obj


def build_scene(rows):
    """The pairs grown by the operator, stacked downward from z = 0; returns (scene, lowest z)."""
    scene = render_sheet.fresh_scene(1, 1 + KEYS)
    top = 0.0
    for name, a, b, look_a, look_b, cap, y_up in rows:
        a, b = upright(a, y_up), upright(b, y_up)
        both = np.vstack([a[0], b[0]])
        location = (0, 0, top - both[:, 2].max())
        top -= np.ptp(both[:, 2]) + GAP
        src = input_object(f"{name} A", a, location, look_a)
        tgt = input_object(f"{name} B", b, location, look_b)
        options = {}
        if cap is not None:
            options["cap_material"] = render_sheet.principled(f"{name} cap", cap).name
        render_sheet.grow(src, tgt, method="harmonic", shape_keys=KEYS, hide_inputs=True, **options)
    return scene, top + GAP


def light_and_camera(scene, bottom):
    """The sun and white world of the other sheets; an orthographic camera a little from the
    right and above, so that the horn's bend and the creatures' faces show."""
    height = -bottom + GAP
    render_sheet.sun_and_front_camera(scene, ortho_scale=height, location=(0, 0, 0))
    cam = scene.camera
    azimuth, elevation, distance = math.radians(25), math.radians(8), 20.0
    cam.location = (distance * math.sin(azimuth) * math.cos(elevation), -distance * math.cos(azimuth) * math.cos(elevation),
                    0.5 * bottom + distance * math.sin(elevation))
    cam.rotation_euler = (math.radians(90) - elevation, 0, azimuth)
    return height


def main():
    args, out = render_sheet.script_args(pixels_per_unit=90, samples=16, rows="report")
    if args.rows not in ("report", "held-out"):
        raise SystemExit(f"--rows must be report or held-out, not {args.rows!r}")
    held_out = args.rows == "held-out"
    rows = held_out_rows() if held_out else pair_rows()
    if not rows:
        raise SystemExit(f"no rows: the held-out pairs need CGAL's sample meshes ({solids3d.CGAL_DATA})")
    scene, bottom = build_scene(rows)
    name = "growth_looks_held_out" if held_out else "growth_looks"
    height = light_and_camera(scene, bottom)
    render_sheet.setup_cycles(scene, width=round(WIDTH * args.pixels_per_unit),
                              height=round(height * args.pixels_per_unit), samples=args.samples)
    frames = [1 + round(t * KEYS) for t in TIMES]
    render_sheet.render_contact_sheet(scene, frames, os.path.join(out, f"{name}.png"),
                                      os.path.join(out, f"frames_{name}"))


main()
