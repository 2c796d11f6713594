"""Correspondence morphs of similar closed meshes (report app. D): B remeshed onto A's
connectivity through the sphere domain, so that A morphs into B vertex by vertex (two
heads, two animals in the same pose, a base mesh and a sculpt), with A's UVs kept."""

from __future__ import annotations

from dataclasses import dataclass
import numpy as np

from .. import _native


@dataclass
class SimilarMorph:
    """B in A's connectivity. by_landmarks is False when the meshes were aligned by their
    principal axes; flipped counts the triangles the two sphere maps fold (0 expected), and
    distortion is their worst |ln(area share on the sphere / on the mesh)|."""

    source: np.ndarray     # A's vertices (V,3)
    vertices: np.ndarray   # B's surface at A's vertices (V,3)
    triangles: np.ndarray  # A's triangles (F,3)
    by_landmarks: bool
    flipped: int
    distortion: float

    def at(self, t: float) -> np.ndarray:
        """The in-between at t: A at 0, B at 1 (linear, vertex by vertex)."""
        return (1.0 - t) * self.source + t * self.vertices


def _mesh(m, what):
    if isinstance(m, dict):
        if "vertices" not in m or "triangles" not in m:
            raise ValueError(f"{what} must have vertices and triangles")
        return np.asarray(m["vertices"], np.float64), np.asarray(m["triangles"], np.int64), m.get("landmarks")
    try:
        v, f = m
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be (vertices, triangles) or a dict with them") from None
    return np.asarray(v, np.float64), np.asarray(f, np.int64), None


def morph_similar(a, b, landmarks=None, names=("A", "B")) -> SimilarMorph:
    """A correspondence morph of two similar closed genus-0 meshes.

    a, b: (vertices, triangles), or dicts with "vertices", "triangles" and optionally
    "landmarks" ({name: (x, y, z)}). landmarks: None to use the dicts' landmarks of the names
    both have (at least 3), or the principal axes when they have none; a pair of (L,3) arrays;
    or False for the principal axes. names: what errors call the two meshes. Raises ValueError
    for an open mesh, one of genus ≠ 0, or landmarks that do not pair up."""
    va, fa, la = _mesh(a, names[0])
    vb, fb, lb = _mesh(b, names[1])
    if landmarks is False:
        pa = pb = np.zeros((0, 3))
    elif landmarks is not None:
        try:
            pa, pb = (np.asarray(x, np.float64).reshape(-1, 3) for x in landmarks)
        except (TypeError, ValueError):
            raise ValueError("landmarks must be a pair of (L, 3) arrays, None or False") from None
    elif isinstance(la, dict) and isinstance(lb, dict):
        shared = [n for n in la if n in lb]
        if len(shared) < 3:
            raise ValueError(f"{names[0]} and {names[1]} share {len(shared)} landmark names; at least 3 are needed "
                             "(or landmarks=False)")
        pa, pb = np.array([la[n] for n in shared], float), np.array([lb[n] for n in shared], float)
    else:
        pa = pb = np.zeros((0, 3))
    r = _native.remesh_similar((va, fa), (vb, fb), pa, pb, name_a=names[0], name_b=names[1])
    return SimilarMorph(va, r["vertices"], fa, bool(r["by_landmarks"]), int(r["flipped"]), float(r["distortion"]))
