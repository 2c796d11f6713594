"""Textured OBJ files: vertices, triangles, per-corner UVs and the .mtl's diffuse map."""

from __future__ import annotations

import os

import numpy as np

from .. import _native


def read_textured_obj(path: str) -> dict:
    """{"vertices" (V,3), "triangles" (F,3), "corner_uvs" (F,3,2) or None, "image" or None}.

    Polygons are fan-triangulated; corner UVs are None unless every corner has one. The image
    is the first `map_Kd` of the .mtl files named by `mtllib`, relative to the OBJ.
    """
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    v, f, corner_uvs, mtllibs = _native.read_textured_obj(path)  # names the file and the line
    image = None
    base = os.path.dirname(path)
    for lib in mtllibs:
        mtl = os.path.join(base, lib)
        if not os.path.isfile(mtl):
            continue
        with open(mtl, encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.strip().startswith("map_Kd"):
                    img_path = os.path.join(os.path.dirname(mtl), line.strip().split(None, 1)[1].split()[-1])
                    image = _native.read_image(img_path)
                    break
        if image is not None:
            break
    return {"vertices": v, "triangles": f, "corner_uvs": corner_uvs, "image": image}


def write_textured_obj(path: str, vertices, triangles, corner_uvs=None, image=None, name: str = "material") -> None:
    """OBJ with per-corner UVs, plus a .mtl and a PNG texture beside it when an image is given."""
    stem = os.path.splitext(path)[0]
    v = np.asarray(vertices, float)
    f = np.asarray(triangles, np.int64)
    with open(path, "w", encoding="utf-8") as fh:
        if image is not None:
            fh.write(f"mtllib {os.path.basename(stem)}.mtl\nusemtl {name}\n")
        np.savetxt(fh, v, fmt="v %.9g %.9g %.9g")
        if corner_uvs is not None:
            np.savetxt(fh, np.asarray(corner_uvs, float).reshape(-1, 2), fmt="vt %.9g %.9g")
            idx = np.arange(1, 3 * len(f) + 1).reshape(-1, 3)
            rows = np.stack([f + 1, idx], axis=2).reshape(len(f), 6)
            np.savetxt(fh, rows, fmt="f %d/%d %d/%d %d/%d")
        else:
            np.savetxt(fh, f + 1, fmt="f %d %d %d")
    if image is not None:
        png = stem + ".png"
        _native.write_image(png, np.ascontiguousarray(image))
        with open(stem + ".mtl", "w", encoding="utf-8") as fh:
            fh.write(f"newmtl {name}\nKd 1 1 1\nmap_Kd {os.path.basename(png)}\n")
