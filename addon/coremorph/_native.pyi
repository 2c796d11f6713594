"""Type stub for the compiled coremorph._native module (see native/python/).

Use the coremorph package: it validates and documents. Arguments after the leading data
(meshes, polygons, images, landmarks) are keyword-only; a misspelled keyword raises a
TypeError naming it. tests/test_native_stub.py checks this stub against the built module."""

from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

class InputError(ValueError): ...

_Mesh = Tuple[np.ndarray, np.ndarray]  # vertices (V,3) float64, triangles (F,3) int64
_Progress = Optional[Callable[[float], None]]
_Triple = Tuple[float, float, float]

# Options: names in enum order and defaults, owned by the native code ---------------------
GROWTH_METHODS_2D: Tuple[str, ...]
GROWTH_METHODS_3D: Tuple[str, ...]
HARMONIC_TIMINGS: Tuple[str, ...]
INTERPOLATIONS: Tuple[str, ...]
FILL_RULES: Tuple[str, ...]
DEFAULT_METHOD_2D: str
DEFAULT_METHOD_3D: str
DEFAULT_TIMING: str
DEFAULT_TIMING_3D: str
DEFAULT_INTERPOLATION: str

class testing:
    """Test and benchmark hooks (a submodule); not part of the API."""
    @staticmethod
    def crash() -> None:
        """Raises SIGSEGV in the native code."""
    @staticmethod
    def boolean_operations_seconds(source: _Mesh, target: _Mesh) -> float: ...

class _Record:
    """A read-only record: attributes, mapping access by field name, == and a repr."""
    def as_dict(self) -> dict: ...
    def __getitem__(self, key: str): ...

# 2D growth morph ------------------------------------------------------------------------
class PolygonMorphInfo(_Record):
    core_components: int
    absorbed_parts: int
    grown_parts: int
    contained: bool
    harmonic_fallbacks: int
    harmonic_fallback_reasons: Dict[str, int]

class PolygonMorph:
    vertex_count: int
    info: PolygonMorphInfo
    def sample(self, times: np.ndarray, *, interpolation: str = "linear") -> np.ndarray:
        """Frames at the given times: (T, K, 2) float64."""
    def paths(self) -> Tuple[np.ndarray, np.ndarray]:
        """(offsets (K+1,) int64, points (P, 2) float64)."""

def morph_polygons(source: np.ndarray, target: np.ndarray, *, method: str = "harmonic",
                   spacing: Optional[float] = None, timing: str = "area") -> PolygonMorph: ...
def silhouette(points: np.ndarray, triangles: np.ndarray, *, resolution: int = 512,
               tolerance: float = 0.5) -> np.ndarray:
    """Largest outer outline (N, 2), counter-clockwise, of the union of 2D triangles."""

# 2D region growth -----------------------------------------------------------------------
class RegionMorphInfo(_Record):
    core_components: int
    absorbed_parts: int
    grown_parts: int
    seeded_parts: int
    topology_events: int
    mesh_vertices: int
    mesh_triangles: int
    repairs: List[str]

class RegionMorph:
    vertex_count: int
    info: RegionMorphInfo
    triangles: np.ndarray  # (F, 3) int32, counter-clockwise
    pieces: np.ndarray  # (F,) int8: 0 core, 1 absorbed, 2 grown
    parts: np.ndarray  # (F,) int32: each triangle's part, -1 for the core
    def sample(self, times: np.ndarray) -> np.ndarray:
        """Vertex positions (T, V, 2) float64."""

def morph_regions(source: List[np.ndarray], target: List[np.ndarray], *, timing: str = "area", max_edge: float = 0.0,
                  source_fill: str = "evenodd", target_fill: str = "evenodd") -> RegionMorph: ...

# 3D growth morph ------------------------------------------------------------------------
class MeshPiece:
    faces: np.ndarray  # (F,3) int32
    source_faces: np.ndarray  # (F,) int32: the input face each lies in, -1 after remeshing or on a front
    source_inputs: np.ndarray  # (F,) int8: each face's input, 0 (A) or 1 (B); empty for a one-input piece
    rest_positions: np.ndarray  # (K,3): where each vertex lies while its face is shown whole; (0,3) if the input's
    visible: Tuple[float, float]
    vertex_count: int
    topological_distance: np.ndarray  # (K,) int32
    def sample(self, times: np.ndarray, *, interpolation: str = "linear") -> np.ndarray:
        """Positions (T, K, 3) float64."""

class MeshMorphInfo(_Record):
    chain_vertices: int
    absorbed_parts: int
    grown_parts: int
    contained: bool
    tetrahedra: int
    seeded_parts: int
    fanned_parts: int

class MeshMorph:
    pieces: List[MeshPiece]
    repairs: List[str]
    info: MeshMorphInfo

def morph_meshes(source: _Mesh, target: _Mesh, *, method: str = "harmonic", edge_length: Optional[float] = None,
                 progress: _Progress = None, timing: str = "speed", cell_size: Optional[float] = None) -> MeshMorph: ...
def read_mesh(path: str) -> _Mesh: ...
def read_textured_obj(path: str) -> Tuple[np.ndarray, np.ndarray, Optional[np.ndarray], List[str]]:
    """(vertices (V,3), triangles (F,3), corner UVs (F,3,2) or None, mtllib names)."""
def closest_points(mesh: _Mesh, queries: np.ndarray) -> np.ndarray: ...
def closest_on_surface(mesh: _Mesh, queries: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(faces (Q,) int32, barycentric coordinates (Q,3))."""
def points_inside(mesh: _Mesh, queries: np.ndarray) -> np.ndarray: ...
def self_intersecting_pairs(mesh: _Mesh) -> int: ...
def soup_crossing_faces(soup: _Mesh) -> int: ...
def winding_numbers(soup: _Mesh, queries: np.ndarray) -> np.ndarray:
    """Generalised winding numbers (Q,) of a triangle soup's surface."""
def closed_genus(mesh: _Mesh, *, what: str = "mesh") -> int: ...
def sphere_map(mesh: _Mesh, *, what: str = "mesh") -> dict:
    """{points (V,3) on the unit sphere, flipped, worst_area_distortion, iterations}."""
def remesh_similar(a: _Mesh, b: _Mesh, landmarks_a: np.ndarray, landmarks_b: np.ndarray, *, name_a: str = "A",
                   name_b: str = "B") -> dict:
    """{vertices (V_A,3): B on A's connectivity, by_landmarks, flipped, distortion}."""

# Face composites ------------------------------------------------------------------------
class CompositeOptions:
    reference: int
    weights: List[float]
    warp: _Triple
    view_direction: Optional[_Triple]
    texture: bool
    texture_size: Tuple[int, int]  # (width, height); (0, 0): the reference image's
    def __init__(self, *, reference: int = 0, weights: Sequence[float] = [], warp: _Triple = (0.001, 2.0, 0.5),
                 view_direction: Optional[_Triple] = None, texture: bool = True,
                 texture_size: Tuple[int, int] = (0, 0)) -> None: ...

def composite(faces: List[dict], segments: Sequence[Tuple[int, int]], *, supermesh: Optional[dict] = None,
              options: CompositeOptions = CompositeOptions(), progress: _Progress = None) -> dict: ...

class CompositeSpace:
    supermesh_vertices: np.ndarray
    triangles: np.ndarray
    corner_uvs: np.ndarray  # (F, 3, 2)
    texture_shape: Tuple[int, int, int]  # (H, W, C)
    def __init__(self, reference: dict, segments: Sequence[Tuple[int, int]], *, supermesh: Optional[dict] = None,
                 options: CompositeOptions = CompositeOptions()) -> None: ...
    def face(self, face: dict, *, is_reference: bool, texture: bool) -> dict:
        """{vertices, aligned, placed, in_holes, on_scan, warped, coverage}."""
    def average_texture(self, sum: np.ndarray, texel_weight: Optional[np.ndarray], *, weight: float) -> np.ndarray: ...
    def landmarks_on(self, vertices: np.ndarray) -> np.ndarray: ...
    def to_composite_uv(self, image: np.ndarray) -> np.ndarray: ...

def warp_image(image: np.ndarray, src_segments: Sequence[Tuple[float, float, float, float]],
               dst_segments: Sequence[Tuple[float, float, float, float]], *, width: int, height: int,
               warp: _Triple = (0.001, 2.0, 0.5), field_step: int = 0) -> np.ndarray: ...
def warp_image_triangles(image: np.ndarray, src_points: np.ndarray, dst_points: np.ndarray, triangles: np.ndarray, *,
                         width: int, height: int) -> np.ndarray:
    """Piecewise-affine warp; points (N,2) in pixels, triangles (T,3) on the target points."""
def similarity(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """(3, 4) [sR | t]."""
def vertex_field_in_uv(triangles: np.ndarray, corner_uvs: np.ndarray, values: np.ndarray, *, width: int,
                       height: int) -> np.ndarray:
    """(height, width[, k]) float32, top row first; NaN outside every triangle."""
def read_image(path: str) -> np.ndarray: ...
def write_image(path: str, image: np.ndarray) -> None: ...
def pca(samples: np.ndarray, *, components: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(mean (d,), components (k, d), stddev (k,), explained (k,))."""

# Point queries --------------------------------------------------------------------------
def delaunay_triangles(points: np.ndarray) -> np.ndarray:
    """(T, 3) int32, counter-clockwise, each from its smallest index, sorted."""
def nearest_neighbours(sites: np.ndarray, queries: np.ndarray, *, k: int = 1) -> Tuple[np.ndarray, np.ndarray]:
    """(distances (Q, k), indices (Q, k)), nearest first."""
def nearest_set_pixels(mask: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(rows, cols) (H, W) of the nearest True pixel of an (H, W) bool mask."""
