"""Textured OBJ files: vertices, triangles, per-corner UVs and the .mtl's diffuse map."""

from __future__ import annotations

import os

import numpy as np

from .. import _native


def read_textured_obj(path: str) -> dict:
    """{"vertices" (V,3), "triangles" (F,3), "corner_uvs" (F,3,2) or None, "image" or None}.

    Polygons are fan-triangulated. The image is the first `map_Kd` of the .mtl files named by
    `mtllib`, relative to the OBJ.
    """
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    verts, uvs, tris, tri_uv, mtllibs = [], [], [], [], []
    has_uv = True
    with open(path, encoding="utf-8", errors="replace") as fh:
        for lineno, line in enumerate(fh, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                if parts[0] == "v":
                    if len(parts) < 4:
                        raise ValueError
                    verts.append([float(x) for x in parts[1:4]])
                elif parts[0] == "vt":
                    if len(parts) < 3:
                        raise ValueError
                    uvs.append([float(x) for x in parts[1:3]])
                elif parts[0] == "f":
                    corners = [c.split("/") for c in parts[1:]]
                    vi = [int(c[0]) for c in corners]
                    ti = [int(c[1]) if len(c) > 1 and c[1] else None for c in corners]
                    if any(t is not None and abs(t) > 2**31 for t in ti):
                        raise ValueError
                    if any(abs(i) > 2**31 for i in vi):  # would overflow the index array
                        raise ValueError
                    vi = [i - 1 if i > 0 else len(verts) + i for i in vi]
                    if any(t is None for t in ti):
                        has_uv = False
                        ti = [0] * len(vi)
                    ti = [t - 1 if t > 0 else len(uvs) + t for t in ti]
                    for k in range(1, len(vi) - 1):
                        tris.append([vi[0], vi[k], vi[k + 1]])
                        tri_uv.append([ti[0], ti[k], ti[k + 1]])
                elif parts[0] == "mtllib":
                    mtllibs.append(line.split(None, 1)[1].strip())
            except (ValueError, IndexError):
                raise ValueError(f"{path}:{lineno}: malformed line {line.strip()!r}") from None
    if not verts or not tris:
        raise ValueError(f"{path}: no vertices or faces")
    v = np.array(verts, float)
    f = np.array(tris, np.int64)
    if f.min() < 0 or f.max() >= len(v):
        raise ValueError(f"{path}: a face refers to a missing vertex")
    corner_uvs = None
    if has_uv and uvs:
        t = np.array(tri_uv, np.int64)
        if t.min() < 0 or t.max() >= len(uvs):
            raise ValueError(f"{path}: a face refers to a missing texture coordinate")
        corner_uvs = np.array(uvs, float)[t]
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
