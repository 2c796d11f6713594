"""Face scans on disk: a textured OBJ with its landmarks, read into the composite's face dict."""

from __future__ import annotations

import os
from typing import Optional

import numpy as np

from .landmarks import read_landmarks, sidecar_path, write_landmarks
from .textured_obj import read_textured_obj, write_textured_obj


def read_face_file(path: str, landmark_path: Optional[str] = None) -> dict:
    """{vertices, triangles, uvs, image, landmarks} of FACE.obj (UVs and a .mtl texture needed).

    Landmarks come from landmark_path, else FACE.landmarks.json, FACE.pts or FACE.pp beside it.
    Raises ValueError naming the file.
    """
    path = os.fspath(path)
    mesh = read_textured_obj(path)
    landmark_path = landmark_path or sidecar_path(path)
    if landmark_path is None:
        stem = os.path.basename(os.path.splitext(path)[0])
        raise ValueError(f"{path}: no landmarks (give --landmarks, or put {stem}.landmarks.json or {stem}.pts beside it)")
    if mesh["corner_uvs"] is None:
        raise ValueError(f"{path} has no UVs")
    if mesh["image"] is None:
        raise ValueError(f"{path} has no texture (no map_Kd in its .mtl)")
    return {"vertices": mesh["vertices"], "triangles": mesh["triangles"], "uvs": mesh["corner_uvs"],
            "image": mesh["image"], "landmarks": read_landmarks(landmark_path)}


def read_supermesh_file(path: str) -> dict:
    """A supermesh: OBJ with UVs and FACE.landmarks.json (or .pts, .pp) beside it; no image needed."""
    path = os.fspath(path)
    mesh = read_textured_obj(path)
    landmark_path = sidecar_path(path)
    if landmark_path is None:
        raise ValueError(f"{path}: a supermesh needs landmarks beside it (.landmarks.json)")
    return {"vertices": mesh["vertices"], "triangles": mesh["triangles"], "uvs": mesh["corner_uvs"],
            "landmarks": read_landmarks(landmark_path)}


def write_face_file(path: str, face: dict) -> None:
    """FACE.obj/.mtl/.png and FACE.landmarks.json of a face dict (synthetic faces, tests)."""
    uvs = np.asarray(face["uvs"], float)
    tris = np.asarray(face["triangles"], np.int64)
    corner = uvs[tris] if uvs.ndim == 2 else uvs
    write_textured_obj(path, face["vertices"], tris, corner, face.get("image"),
                       name=os.path.basename(os.path.splitext(path)[0]))
    write_landmarks(os.path.splitext(path)[0] + ".landmarks.json", face["landmarks"])
