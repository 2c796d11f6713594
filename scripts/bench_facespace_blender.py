"""Run by `scripts/bench.py facespace` in background Blender: the time to evaluate the
Composite (about 40,000 vertices, 15 face keys, 10 PC keys, region keys) for one frame after
a slider moves."""

import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))

import coremorph  # noqa: E402
from coremorph.faces import synthetic  # noqa: E402
from coremorph.blender import face_objects  # noqa: E402

bpy.ops.wm.read_homefile(use_empty=True)
coremorph.register()
coll = bpy.context.scene.collection
faces = [face_objects.create_face_object(f"Face{k:02d}", synthetic.face(k, subdivisions=10, texture_size=256), coll)
         for k in range(15)]
for o in bpy.context.view_layer.objects:
    o.select_set(o in faces)
bpy.context.view_layer.objects.active = faces[0]
t0 = time.perf_counter()
assert bpy.ops.coremorph.composite(pca_components=10) == {"FINISHED"}
build = time.perf_counter() - t0
comp = bpy.data.objects["Composite"]
keys = comp.data.shape_keys.key_blocks
active = [kb for kb in keys if kb.name.startswith("face: ") and "[" not in kb.name]
active += [keys[f"PC{k}"] for k in range(1, 11)]
regions = [keys[f"face: Face01 [{r}]"] for r in ("eyes", "nose", "mouth", "rest")]
for kb in active + regions:
    kb.value = 0.1
depsgraph = bpy.context.evaluated_depsgraph_get()
times = []
for step in range(20):
    keys["PC1"].value = 0.1 + 0.05 * (step % 7)  # a slider moves
    t0 = time.perf_counter()
    depsgraph.update()
    ev = comp.evaluated_get(depsgraph)
    n = len(ev.data.vertices)
    times.append(time.perf_counter() - t0)
times.sort()
print(f"FACESPACE vertices={n} keys={len(keys) - 1} nonzero={len(active) + len(regions)} "
      f"median_ms={1e3 * times[len(times) // 2]:.2f} build_s={build:.1f}")
