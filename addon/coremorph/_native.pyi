"""Type stub for the compiled coremorph._native module (see native/python/).

Use the coremorph package (morph.py, face_composite.py, face_space.py): it validates and documents."""

from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

class InputError(ValueError): ...

# Options: names in enum order and defaults, owned by the native code ---------------------
GROWTH_METHODS_2D: Tuple[str, ...]
GROWTH_METHODS_3D: Tuple[str, ...]
HARMONIC_TIMINGS: Tuple[str, ...]
INTERPOLATIONS: Tuple[str, ...]
DEFAULT_METHOD_2D: str
DEFAULT_METHOD_3D: str
DEFAULT_TIMING: str
DEFAULT_INTERPOLATION: str

class testing:
    """Test and benchmark hooks; not part of the API."""
    @staticmethod
    def crash() -> None: ...
    @staticmethod
    def boolean_operations_seconds(source: "Mesh", target: "Mesh") -> float: ...

class _Record:
    def as_dict(self) -> dict: ...
    def __getitem__(self, field: str): ...

# 2D growth morph ------------------------------------------------------------------------
class PolygonMorphInfo(_Record):
    core_components: int
    absorbed_parts: int
    grown_parts: int
    contained: bool
    harmonic_fallbacks: int
    harmonic_fallback_reasons: dict  # reason name -> count

class PolygonMorph:
    @property
    def vertex_count(self) -> int: ...
    @property
    def info(self) -> PolygonMorphInfo: ...
    def sample(self, times: np.ndarray, interpolation: str = "linear") -> np.ndarray:
        """Frames at the given times: (T, K, 2) float64."""
    def paths(self) -> Tuple[np.ndarray, np.ndarray]:
        """(offsets (K+1,) int64, points (P, 2) float64)."""

def morph_polygons(
    source: np.ndarray, target: np.ndarray, method: str = "harmonic", spacing: Optional[float] = None,
    timing: str = "area",
) -> PolygonMorph: ...
def silhouette(points: np.ndarray, triangles: np.ndarray, resolution: int = 512, tolerance: float = 0.5) -> np.ndarray: ...

# 3D growth morph ------------------------------------------------------------------------
Mesh = Tuple[np.ndarray, np.ndarray]  # vertices (V,3) float64, triangles (F,3) int64

class MeshPiece:
    faces: np.ndarray  # (F,3) int32
    source_faces: np.ndarray  # (F,) int32: the input face each lies in, -1 after remeshing or on a front
    source_inputs: np.ndarray  # (F,) int8: each face's input, 0 (A) or 1 (B); empty for a one-input piece
    rest_positions: np.ndarray  # (K,3): where each vertex lies while its face is shown whole; (0,3) if the input's
    visible: Tuple[float, float]
    vertex_count: int
    topological_distance: np.ndarray  # (K,) int32
    def sample(self, times: np.ndarray, interpolation: str = "linear") -> np.ndarray:
        """Positions (T, K, 3) float64."""

class MeshMorphInfo(_Record):
    chain_vertices: int
    absorbed_parts: int
    grown_parts: int
    contained: bool

class MeshMorph:
    pieces: List[MeshPiece]
    repairs: List[str]
    info: MeshMorphInfo

def morph_meshes(source: Mesh, target: Mesh, method: str = "perimeter", edge_length: Optional[float] = None,
                 progress: Optional[Callable[[float], None]] = None) -> MeshMorph: ...
def read_mesh(path: str) -> Mesh: ...
def closest_points(mesh: Mesh, queries: np.ndarray) -> np.ndarray: ...
def closest_on_surface(mesh: Mesh, queries: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(faces (Q,) int32, barycentric coordinates (Q,3))."""
def points_inside(mesh: Mesh, queries: np.ndarray) -> np.ndarray: ...
def self_intersecting_pairs(mesh: Mesh) -> int: ...

# Face composites ------------------------------------------------------------------------
def composite(faces: list, segments: Sequence[Tuple[int, int]], supermesh: Optional[dict], reference: int,
              weights: Sequence[float], warp: Tuple[float, float, float], view: Optional[Tuple[float, float, float]],
              texture: bool, progress: Optional[Callable[[float], None]]) -> dict: ...
def warp_image(image: np.ndarray, src_segments: Sequence[Tuple[float, float, float, float]],
               dst_segments: Sequence[Tuple[float, float, float, float]], width: int, height: int,
               warp: Tuple[float, float, float], field_step: int = 0) -> np.ndarray: ...
def similarity(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """(3, 4) [sR | t]."""
def vertex_field_in_uv(triangles: np.ndarray, corner_uvs: np.ndarray, values: np.ndarray, width: int,
                       height: int) -> np.ndarray:
    """(height, width[, k]) float32, top row first; NaN outside every triangle."""
def read_image(path: str) -> np.ndarray: ...
def write_image(path: str, image: np.ndarray) -> None: ...
def pca(samples: np.ndarray, components: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(mean (d,), components (k, d), stddev (k,), explained (k,))."""
