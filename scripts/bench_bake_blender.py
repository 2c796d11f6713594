"""Run by `scripts/bench.py grow3d` in background Blender: the time to write a 3D morph into
Blender (objects, 32 shape keys over the morph, their Growth drivers), Perimeter growing (about
200,000 vertices in all) and Harmonic growing (the growth surface holds most of its keys)."""

import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))

import coremorph  # noqa: E402
from coremorph.testing import primitives  # noqa: E402
from coremorph.blender import bake  # noqa: E402

bpy.ops.wm.read_homefile(use_empty=True)
a = primitives.uv_sphere(1.0, rings=224, segments=448)
b = primitives.uv_sphere(1.0, center=(0.3, 0.1, 0.0), rings=224, segments=448)
for method in ("perimeter", "harmonic"):
    morph = coremorph.morph_meshes(a, b, method=method)
    vertices = sum(p.vertex_count for p in morph.pieces)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        objs = bake.bake_mesh_morph("bench", morph, 32, 1, 33, bpy.context.scene.collection)
        best = min(best, time.perf_counter() - t0)
        keys = [len(o.data.shape_keys.key_blocks) - 1 for o in objs]
        for o in objs + [objs[0].parent]:  # the pieces, then the empty that holds their growth
            bake.remove_object(o)
    print(f"BAKE method={method} vertices={vertices} keys_per_piece={keys} seconds={best:.3f}")
