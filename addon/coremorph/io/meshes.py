"""Triangle-mesh files: reading through the native readers (OFF, OBJ, PLY, STL), writing OBJ."""

from __future__ import annotations

import json
import os

import numpy as np


def write_obj(path: str, vertices, triangles, comment: str = "") -> None:
    """A plain OBJ with 1-based faces."""
    v = np.asarray(vertices, float)
    f = np.asarray(triangles, np.int64) + 1
    with open(path, "w", encoding="utf-8") as fh:
        if comment:
            fh.write(f"# {comment}\n")
        np.savetxt(fh, v, fmt="v %.9g %.9g %.9g")
        np.savetxt(fh, f, fmt="f %d %d %d")


def write_mesh_frames(out_dir: str, morph, times) -> None:
    """DIR/frame_0000.obj … (all pieces visible at each time) and DIR/morph.json."""
    os.makedirs(out_dir, exist_ok=True)
    for k, t in enumerate(times):
        v, f = morph.surface_at(float(t))
        write_obj(os.path.join(out_dir, f"frame_{k:04d}.obj"), v, f, comment=f"coremorph {morph.method} t={t:.6f}")
    doc = {
        "method": morph.method,
        "times": [float(t) for t in times],
        "pieces": [{"faces": int(len(p.faces)), "vertices": int(p.vertex_count), "visible": list(p.visible)}
                   for p in morph.pieces],
        "repairs": morph.repairs,
        "info": morph.info.as_dict(),
    }
    with open(os.path.join(out_dir, "morph.json"), "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=1)
