"""Stimulus sets fanned out over a Dask LocalCluster: one background Blender per (face key,
view), and one manifest listing every PNG with its parameters."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from coremorph.faces import stimuli

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ADDON = os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon"))

MAKE_BLEND = """
import sys
sys.path.insert(0, {addon!r})
import bpy, coremorph
from coremorph.faces import synthetic
from coremorph.blender import face_objects
bpy.ops.wm.read_homefile(use_empty=True)
coremorph.register()
faces = [face_objects.create_face_object(f"Face{{k}}", synthetic.face(k, strength=1.5), bpy.context.scene.collection)
         for k in range(4)]
bpy.context.view_layer.update()  # newly linked objects join the view layer on an update
for o in bpy.context.view_layer.objects:
    o.select_set(o in faces)
bpy.context.view_layer.objects.active = faces[0]
assert bpy.ops.coremorph.composite() == {{"FINISHED"}}
bpy.ops.file.pack_all()
bpy.ops.wm.save_as_mainfile(filepath={blend!r})
"""


@pytest.fixture(scope="module")
def composite_blend(tmp_path_factory):
    assert shutil.which("blender"), "blender is not installed (scripts/setup.sh installs it)"
    blend = str(tmp_path_factory.mktemp("blend") / "composite.blend")
    r = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr",
                        MAKE_BLEND.format(addon=ADDON, blend=blend)], capture_output=True, text=True)
    assert r.returncode == 0 and os.path.isfile(blend), r.stdout[-2000:] + r.stderr[-2000:]
    return blend


def test_two_keys_by_three_views_fan_out_over_two_workers(composite_blend, tmp_path):
    import distributed
    from coremorph import _native

    keys = {"mean": {}, "PC1 plus": {"PC1": 1.5}}
    views = ["front", "left30", "profile"]
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    seen = []
    with distributed.Client(cluster) as client:
        manifest = stimuli.render_stimuli_on_cluster(composite_blend, str(tmp_path), keys, views, client=client,
                                                     size=32, samples=2, progress=seen.append)
        ran_on = client.run(os.getpid)
    cluster.close()
    assert len(ran_on) == 2 and seen[-1] == 1.0
    saved = json.loads((tmp_path / "manifest.json").read_text())
    assert saved == manifest
    rows = saved["stimuli"]
    assert [(r["key"], r["name"]) for r in rows] == [(k, v) for k in keys for v in views]
    assert len({r["file"] for r in rows}) == 6
    for r in rows:
        img = _native.read_image(str(tmp_path / r["file"]))
        assert img.shape[:2] == (32, 32) and np.ptp(img[..., :3]) > 0  # a face on the grey background
        assert r["yaw_deg"] == stimuli.VIEWS[r["name"]] and r["camera"]["type"] == "ORTHO"
    assert rows[3]["shape_keys"]["PC1"] == 1.5 and rows[0]["shape_keys"]["PC1"] == 0.0
    assert saved["lights"] and saved["samples"] == 2 and saved["resolution"] == [32, 32]
    with distributed.Client(distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                                     dashboard_address=":0")) as client:
        with pytest.raises(RuntimeError, match="(?s)stimulus 'broken', view 'front'.*has no shape key 'nose'"):
            stimuli.render_stimuli_on_cluster(composite_blend, str(tmp_path / "b"), {"broken": {"nose": 1.0}},
                                              ["front"], client=client, size=16, samples=1)


def test_stimulus_requests_are_checked(composite_blend, tmp_path):
    with pytest.raises(ValueError, match="unknown view"):
        stimuli.render_stimuli_on_cluster(composite_blend, str(tmp_path), {"a": {}}, ["sideways"])
    with pytest.raises(ValueError, match="no such .blend"):
        stimuli.render_stimuli_on_cluster(str(tmp_path / "none.blend"), str(tmp_path), {"a": {}}, ["front"])
    with pytest.raises(RuntimeError, match="has no shape key 'nose'"):
        stimuli.render_stimuli_on_cluster(composite_blend, str(tmp_path), {"a": {"nose": 1}}, ["front"], size=16, samples=1)
