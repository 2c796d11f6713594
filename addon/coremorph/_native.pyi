"""Type stub for the compiled coremorph._native module (see native/python/)."""

from typing import Optional, Tuple

import numpy as np

class InputError(ValueError): ...

class PolygonMorph:
    @property
    def vertex_count(self) -> int: ...
    @property
    def info(self) -> dict: ...
    def sample(self, times: np.ndarray, interpolation: str = "linear") -> np.ndarray:
        """Frames at the given times: (T, K, 2) float64."""
    def paths(self) -> Tuple[np.ndarray, np.ndarray]:
        """(offsets (K+1,) int64, points (P, 2) float64)."""

def morph_polygons(
    source: np.ndarray, target: np.ndarray, method: str = "perimeter", spacing: Optional[float] = None
) -> PolygonMorph: ...
