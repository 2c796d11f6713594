"""Stimulus sets at scale: one background Blender per (face key, view), fanned out over a Dask
cluster (or run here one after another), and a single manifest at the end.

A face key is a named set of shape-key values of the face object in a saved .blend, for
example {"PC1+": {"PC1": 1.5}, "warm": {"trait: warmth": 1.0}}. The output directory must be
one the workers can write (a shared file system on a real cluster).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import tempfile
import uuid
from typing import Dict, List, Optional, Sequence

# View name → yaw of the camera about the face's up axis, in degrees.
VIEWS = {"front": 0.0, "left30": 30.0, "right30": -30.0, "profile": 90.0, "left45": 45.0, "right45": -45.0}
RENDER_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "blender", "stimulus_render.py")


def _safe(label: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", label).strip("_") or "key"


def render_one(blend: str, object_name: str, label: str, key_values: Dict[str, float], view: str, out: str,
               size: int, samples: int, blender: str = "blender") -> dict:
    """Renders one stimulus in its own background Blender; its manifest entry. Raises
    RuntimeError with Blender's last words when the render fails."""
    with tempfile.TemporaryDirectory(prefix="coremorph-stimulus-") as tmp:
        part = os.path.join(tmp, "manifest.json")
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", RENDER_SCRIPT, "--",
               "--blend", blend, "--object", object_name, "--views", view, "--size", str(size),
               "--samples", str(samples), "--out", out, "--label", _safe(label), "--manifest", part]
        for name, value in key_values.items():
            cmd += ["--key", f"{name}={float(value)!r}"]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0 or not os.path.isfile(part):
            tail = "\n".join((run.stdout + run.stderr).strip().splitlines()[-5:])
            raise RuntimeError(f"stimulus {label!r}, view {view!r}: Blender failed ({run.returncode}): {tail}")
        with open(part, encoding="utf-8") as fh:
            doc = json.load(fh)
    (view_doc,) = doc.pop("views")
    return {"key": label, "shape_keys": doc.pop("shape_keys"), "camera": doc.pop("camera"), **view_doc, "scene": doc}


def render_stimuli_on_cluster(blend: str, out: str, keys: Dict[str, Dict[str, float]], views: Sequence[str],
                              client=None, object_name: str = "Composite", size: int = 512, samples: int = 32,
                              blender: str = "blender", progress=None) -> dict:
    """Renders every (face key, view) of the face object in `blend` into `out`, one background
    Blender per stimulus: on the Dask `client`'s workers, or here one after another. Writes
    OUT/manifest.json listing every PNG with its shape keys, view, camera and lights."""
    if not os.path.isfile(blend):
        raise ValueError(f"{blend}: no such .blend file")
    if not keys:
        raise ValueError("give at least one face key ({label: {shape key: value}})")
    unknown = [v for v in views if v not in VIEWS]
    if unknown or not views:
        raise ValueError(f"unknown view(s) {', '.join(unknown) or '(none given)'} (known: {', '.join(VIEWS)})")
    labels = [_safe(k) for k in keys]
    if len(set(labels)) != len(labels):
        raise ValueError(f"face keys must differ in their file names: {', '.join(keys)}")
    blend, out = os.path.abspath(blend), os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    jobs = [(label, dict(values), view) for label, values in keys.items() for view in views]
    entries: List[Optional[dict]] = [None] * len(jobs)
    if client is None:
        for k, (label, values, view) in enumerate(jobs):
            entries[k] = render_one(blend, object_name, label, values, view, out, size, samples, blender)
            if progress is not None:
                progress((k + 1) / len(jobs))
    else:
        from distributed import as_completed

        token = uuid.uuid4().hex
        futures = {client.submit(render_one, blend, object_name, label, values, view, out, size, samples, blender,
                                 key=f"coremorph-stimulus-{token}-{k}"): k
                   for k, (label, values, view) in enumerate(jobs)}
        try:
            for done, fut in enumerate(as_completed(futures), 1):
                entries[futures[fut]] = fut.result()  # a failed render raises here, naming its key and view
                if progress is not None:
                    progress(done / len(jobs))
        finally:
            client.cancel([f for f in futures if not f.done()])
    # What every render shares (engine, samples, seed, background, lights) once; per stimulus its
    # key, shape keys, view, file and camera.
    manifest = {"blend": blend, **entries[0]["scene"], "stimuli": [{k: v for k, v in e.items() if k != "scene"} for e in entries]}
    with open(os.path.join(out, "manifest.json"), "w", encoding="utf-8") as fh:
        json.dump(manifest, fh, indent=1)
    return manifest
