"""The determinism test's cases, and its driver: each case runs one public operation on a small
real-shaped input and returns every array of its result by name. Run as a script, it prints
JSON for the cases named on its command line, {"cases": {case: {array name: SHA-256 of
dtype, shape and bytes}}, "threads": …, "package": …}, so that runs in separate processes
(and under other COREMORPH_THREADS) can be compared byte for byte.

    COREMORPH_ADDON_DIR=addon COREMORPH_THREADS=8 python3 tests/determinism_cases.py CASE ...
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import traceback

import numpy as np

if __name__ == "__main__":  # the driver: the package the tests use (see conftest), and these helpers
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.environ.get("COREMORPH_ADDON_DIR", os.path.join(os.path.dirname(_here), "addon")))
    sys.path.insert(0, _here)

from solids3d import CGAL_DATA  # noqa: E402 (after the driver's path)

TIMES = (0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)
FONT = "LiberationSerif-Regular"


def _plain(value):
    """An info value (numbers, strings, lists, dicts) as JSON-able data, floats exactly."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float):
        return float(value).hex()
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, (np.ndarray, np.generic)):
        return _plain(value.tolist())
    raise TypeError(f"cannot digest a {type(value).__name__}")


def digest(value) -> str:
    """SHA-256 of an array's dtype, shape and bytes, or of other data's exact JSON."""
    h = hashlib.sha256()
    if isinstance(value, np.ndarray):
        arr = np.ascontiguousarray(value)
        h.update(f"{arr.dtype.str}{arr.shape}".encode())
        h.update(arr.tobytes())
    else:
        h.update(json.dumps(_plain(value), sort_keys=True).encode())
    return h.hexdigest()


def _info(obj):
    return obj.info.as_dict()


# --- 2D -------------------------------------------------------------------------------------

def _glyph_pair(a="C", b="G"):
    from coremorph.io.glyphs import glyph_polygon

    return glyph_polygon(a, FONT), glyph_polygon(b, FONT)


def _region_arrays(frames, times=TIMES) -> dict:
    return {"triangles": frames.triangles, "pieces": frames.pieces, "parts": frames.parts,
            "frames": frames.sample(times), "info": _info(frames)}


def regions_glyphs(timing="area"):
    """Text-like regions with holes: B grows into R, and 8 into 9 (holes close and open)."""
    import coremorph
    from coremorph.io.glyphs import glyph_contours, text_contours

    out = {}
    for name, (a, b) in {"B→R": (glyph_contours("B", FONT), glyph_contours("R", FONT)),
                         "a8→g9": (text_contours("a8", FONT), text_contours("g9", FONT))}.items():
        for key, value in _region_arrays(coremorph.morph_regions(a, b, timing=timing)).items():
            out[f"{name} {key}"] = value
    return out


def regions_traced():
    """C → G of Liberation Serif printed, scanned with noise and traced back with OpenCV."""
    import coremorph
    from real_outlines import traced_pair

    a, b = traced_pair(*_glyph_pair(), noise_px=1.0, seed=4)
    return _region_arrays(coremorph.morph_regions([a], [b]))


def regions_fine():
    """o → O on a fine mesh: one part of 49k triangles, whose area table is swept on threads."""
    import coremorph
    from coremorph.io.glyphs import glyph_contours

    m = coremorph.morph_regions(glyph_contours("o", FONT), glyph_contours("O", FONT), max_edge=0.003)
    return _region_arrays(m, np.linspace(0, 1, 21))


def polygons(method, **options):
    """The outline morph of C → G, its vertex paths and frames (linear and spline)."""
    import coremorph

    m = coremorph.morph_polygons(*_glyph_pair(), method=method, **options)
    out = {"info": _info(m), "offsets": m.paths.offsets, "points": m.paths.points, "frames": m.sample(TIMES)}
    m.interpolation = "spline"
    out["spline frames"] = m.sample(TIMES)
    return out


# --- 3D -------------------------------------------------------------------------------------

def _mesh_pair(name):
    from coremorph.testing import primitives as P
    from solids3d import metaballs

    if name == "ball → hand":  # CGAL's hand.off, 2.4k triangles, with a ball in its palm
        from solids3d import hand_pair

        return hand_pair()
    if name == "ball → blob":  # a marching-cubes blob with five fingers, as a voxel remesher makes it
        return (P.uv_sphere(0.45, rings=20, segments=40),
                metaballs([(0, 0, 0)] + [(1.1 * np.cos(a), 1.1 * np.sin(a), 0.1) for a in np.linspace(0, 2.4, 5)],
                          [0.5, 0.22, 0.22, 0.22, 0.22, 0.22], resolution=48))
    if name == "cylinder through cone":  # two chains; faces and edges of A and B at equal coordinates
        return P.cylinder(0.4, -1.5, 1.5), P.cone(1.0, -1, 1)
    return P.uv_sphere(rings=20, segments=40), P.sphere_with_horn(rings=20, segments=40)


def meshes(method, pair="ball → blob", **options):
    """Every piece's faces, paths and frames, and the shown surface at several t."""
    import coremorph

    m = coremorph.morph_meshes(*_mesh_pair(pair), method=method, **options)
    out = {"info": _info(m), "repairs": m.repairs}
    for k, piece in enumerate(m.pieces):
        out[f"piece {k} faces"] = piece.faces
        out[f"piece {k} source faces"] = piece.source_faces
        out[f"piece {k} visible"] = list(piece.visible)
        out[f"piece {k} frames"] = piece.sample(TIMES)
        if method != "harmonic":
            out[f"piece {k} topological distance"] = piece.topological_distance
    for t in TIMES:
        vertices, triangles = m.surface_at(t)
        out[f"surface at {t} vertices"], out[f"surface at {t} triangles"] = vertices, triangles
    return out


# --- composites -----------------------------------------------------------------------------

def _faces():
    """Four built-in faces, two of them scans with holes and vertex noise."""
    from coremorph.faces import synthetic

    return ([synthetic.face(s, subdivisions=2) for s in (0, 1)]
            + [synthetic.scan(s, noise=0.02, subdivisions=2) for s in (2, 3)])


def _composite_arrays(r) -> dict:
    out = {name: getattr(r, name) for name in ("vertices", "supermesh_vertices", "triangles", "uvs", "texture",
                                               "aligned_landmarks", "placed", "in_holes", "coverage", "weights")}
    out["remeshed"] = r.remeshed
    for k, image in enumerate(r.warped_textures):
        out[f"warped texture {k}"] = image
    out["landmarks"] = np.array([r.landmarks[n] for n in sorted(r.landmarks)])
    return {k: v for k, v in out.items() if v is not None}


def composite_faces():
    from coremorph.faces import composite as face_composite

    return _composite_arrays(face_composite.composite(_faces(), weights=[1.0, 2.0, 1.5, 0.5]))


def composite_streamed():
    """The same faces streamed, with groups and a shape PCA from the one pass."""
    from coremorph.faces.stream import composite_stream

    r = composite_stream(_faces(), weights=[1.0, 2.0, 1.5, 0.5], keep=("remeshed",),
                         groups={"even": [0, 2], "odd": [1, 3]}, pca=2)
    out = _composite_arrays(r)
    for label, (vertices, texture) in sorted(r.groups.items()):
        out[f"group {label} vertices"], out[f"group {label} texture"] = vertices, texture
    space = r.shape_pca
    out.update({"pca mean": space.mean, "pca components": space.components, "pca stddev": space.stddev})
    return out


def composite_heads():
    """Closed heads, through the sphere domain."""
    from coremorph.faces import composite as face_composite
    from coremorph.faces import synthetic

    heads = [synthetic.head(s, subdivisions=4) for s in range(3)]
    return _composite_arrays(face_composite.composite(heads))


def similar_heads():
    """The correspondence morph: one head remeshed onto another's connectivity."""
    import coremorph
    from coremorph.faces import synthetic

    m = coremorph.morph_similar(synthetic.head(0, subdivisions=4), synthetic.head(1, subdivisions=4))
    return {"vertices": m.vertices, "flipped": m.flipped, "distortion": m.distortion, "by landmarks": m.by_landmarks}


def photographs(warp):
    from coremorph.faces import photos as photo_composite
    from coremorph.faces import synthetic

    photos = [synthetic.photo(s, 384) for s in range(4)]
    r = photo_composite.composite_images([p[0] for p in photos], [p[1] for p in photos], weights=[1, 2, 1, 3], warp=warp)
    out = {"image": r.image, "landmarks": r.landmarks, "aligned": r.aligned_landmarks, "group": r.group([1, 2])}
    for k, image in enumerate(r.warped):
        out[f"warped {k}"] = image
    return out


CASES = {
    "2D regions: glyphs (area timing)": lambda: regions_glyphs("area"),
    "2D regions: glyphs (level timing)": lambda: regions_glyphs("level"),
    "2D regions: traced noisy C→G": regions_traced,
    "2D regions: o→O on a fine mesh": regions_fine,
    **{f"2D outline: C→G {m}": (lambda m=m: polygons(m)) for m in ("harmonic", "perimeter", "midpoint", "projection")},
    "2D outline: C→G harmonic (level timing)": lambda: polygons("harmonic", timing="level"),
    "2D outline: C→G perimeter (resampled)": lambda: polygons("perimeter", spacing=0.01),
    **{f"3D {m}: ball → blob": (lambda m=m: meshes(m)) for m in ("harmonic", "perimeter", "projection")},
    **({f"3D {m}: ball → CGAL's hand": (lambda m=m: meshes(m, "ball → hand")) for m in ("harmonic", "perimeter", "projection")}
       if os.path.exists(CGAL_DATA) else {}),
    "3D harmonic: sphere → sphere with horn (level timing)": lambda: meshes("harmonic", "horn", timing="level"),
    **{f"3D {m}: cylinder through cone": (lambda m=m: meshes(m, "cylinder through cone")) for m in ("perimeter", "projection")},
    "3D perimeter: sphere → sphere with horn (remeshed)": lambda: meshes("perimeter", "horn", edge_length=0.08),
    "composite: four faces": composite_faces,
    "composite: four faces streamed": composite_streamed,
    "composite: three closed heads": composite_heads,
    "correspondence: head → head": similar_heads,
    "photographs: triangles warp": lambda: photographs("triangles"),
    "photographs: Beier–Neely warp": lambda: photographs("beier_neely"),
}


def run(names) -> dict:
    """{case: {array: digest}}, or {case: {"error": traceback}} for a case that raised."""
    out = {}
    for name in names:
        try:
            out[name] = {key: digest(value) for key, value in CASES[name]().items()}
        except Exception:  # noqa: BLE001 -- reported per case, so that the other cases still run
            out[name] = {"error": traceback.format_exc()}
    return out


if __name__ == "__main__":
    import coremorph

    json.dump({"cases": run(sys.argv[1:] or list(CASES)), "threads": os.environ.get("COREMORPH_THREADS"),
               "package": os.path.dirname(os.path.abspath(coremorph.__file__))}, sys.stdout)
