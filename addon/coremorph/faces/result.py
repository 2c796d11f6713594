"""The result of a composite, in memory or streamed."""

from __future__ import annotations

from typing import Dict, List, Optional, Tuple

import numpy as np

from .templates import FaceTemplate


class CompositeResult:
    """The average face: mesh, UVs, texture, and every input remeshed into its topology.

    A streamed composite keeps remeshed faces and warped textures only when asked (remeshed
    is then None and warped_textures empty); it lists the faces it skipped in `failed`, its
    group composites in `groups` and its PCA in `shape_pca`.
    """

    def __init__(self, raw: dict, template: FaceTemplate, weights: np.ndarray, names=None):
        self.vertices: np.ndarray = raw["vertices"]
        self.supermesh_vertices: np.ndarray = raw["supermesh_vertices"]  # the supermesh, aligned
        self.triangles: np.ndarray = raw["triangles"].astype(np.int64)
        self.uvs: np.ndarray = raw["corner_uvs"]  # (F,3,2) per corner
        self.texture: Optional[np.ndarray] = raw["texture"]
        self.remeshed: Optional[np.ndarray] = None if raw["remeshed"] is None else np.stack(raw["remeshed"])  # (n, V, 3)
        self.aligned_landmarks: np.ndarray = np.stack(raw["aligned_landmarks"])  # (n, L, 3)
        self.warped_textures: List[np.ndarray] = list(raw["warped_textures"])
        self.landmarks: Dict[str, np.ndarray] = dict(zip(template.landmarks, raw["landmarks"]))
        self.placed: np.ndarray = np.asarray(raw["placed"])  # share of supermesh vertices found on each face
        self.in_holes: np.ndarray = np.asarray(raw["in_holes"])  # share of supermesh vertices in each face's holes
        # per supermesh vertex, the weight of the faces found there: 0 where no face covers it
        self.coverage: np.ndarray = np.asarray(raw["coverage"])
        # closed inputs (through the sphere domain): each sphere map's flipped triangles and
        # worst |ln area ratio|; empty for open scans
        self.sphere_flipped: List[int] = list(raw.get("sphere_flipped", []))
        self.sphere_distortion: List[float] = list(raw.get("sphere_distortion", []))
        self.weights = weights
        self.template = template
        self.names: List[str] = list(names) if names is not None else [f"face{i}" for i in range(len(self.placed))]
        self.failed: List[Tuple[str, str]] = []  # (name, message) of each face a stream skipped
        self.groups: Dict[str, Tuple[np.ndarray, Optional[np.ndarray]]] = {}  # label → (vertices, texture)
        self.shape_pca = None  # a face_space.FaceSpace, when a stream was asked for one

    def __repr__(self) -> str:
        return f"<CompositeResult V={len(self.vertices)} faces={len(self.placed)} texture={None if self.texture is None else self.texture.shape}>"
