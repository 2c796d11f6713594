"""Closed-mesh pairs made the way users' meshes are made, and per-frame measures of 3D growth.

Sources: CGAL's sample meshes (Debian's libcgal-demo ships them in data.tar.gz), marching-cubes
blobs (scikit-image, as a voxel remesher or a metaball tool makes them) and the primitives."""

import os
import tarfile

import numpy as np

from coremorph.testing import measure
from coremorph.testing import primitives as P
from coremorph import read_mesh

CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
_cache = {}


def cgal_mesh(name: str, tmpdir: str = "/tmp/coremorph-cgal-data"):
    """data/meshes/NAME from CGAL's sample data, read through coremorph.read_mesh."""
    if name not in _cache:
        path = os.path.join(tmpdir, name)
        if not os.path.exists(path):
            os.makedirs(tmpdir, exist_ok=True)
            with tarfile.open(CGAL_DATA) as tar:
                member = tar.extractfile(f"data/meshes/{name}")
                with open(path + ".part", "wb") as out:
                    out.write(member.read())
            os.replace(path + ".part", path)
        _cache[name] = read_mesh(path)
    return _cache[name]


def fitted(mesh, size=2.0, center=(0, 0, 0)):
    """The mesh scaled so that its bounding box's longest side is `size`, centred at `center`."""
    v, f = mesh
    v = np.asarray(v, float)
    lo, hi = v.min(0), v.max(0)
    return (v - 0.5 * (lo + hi)) * (size / (hi - lo).max()) + np.asarray(center, float), f


def rotated(mesh, degrees, axis=2):
    v, f = mesh
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    i, j = [k for k in range(3) if k != axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    mid = 0.5 * (v.min(0) + v.max(0))
    return (v - mid) @ r.T + mid, f


def metaballs(centers, radii, resolution=48, level=1.0):
    """A closed marching-cubes surface of the field Σ r²/|x − c|² = level (a metaball blob)."""
    from skimage.measure import marching_cubes  # Debian: python3-skimage

    centers = np.asarray(centers, float)
    radii = np.asarray(radii, float)
    lo = centers.min(0) - 2 * radii.max()
    hi = centers.max(0) + 2 * radii.max()
    axes = [np.linspace(lo[k], hi[k], resolution) for k in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    field = np.zeros_like(X)
    for c, r in zip(centers, radii):
        field += r * r / ((X - c[0]) ** 2 + (Y - c[1]) ** 2 + (Z - c[2]) ** 2 + 1e-12)
    spacing = tuple((hi - lo) / (resolution - 1))
    v, f, _, _ = marching_cubes(field, level, spacing=spacing)
    v = v + lo
    f = f[:, ::-1]  # outward for a field that is high inside
    return np.ascontiguousarray(v), np.ascontiguousarray(f, dtype=np.int64)


def hand_pair():
    """A ball in the palm of CGAL's hand (fingers are thin parts far from the ball)."""
    hand = fitted(cgal_mesh("hand.off"), 2.0)
    v = hand[0]
    palm = np.median(v, axis=0)
    return P.uv_sphere(0.35, center=tuple(palm), rings=24, segments=48), hand


def built_pairs():
    """Marching-cubes blobs and primitives."""
    return {
        "blob → blob (metaballs, marching cubes)": (
            metaballs([(0, 0, 0), (0.7, 0.2, 0)], [0.5, 0.4]),
            metaballs([(0.2, 0, 0.1), (-0.5, 0.4, 0.2), (0.3, -0.6, 0.1)], [0.5, 0.35, 0.3])),
        "ball → five-fingered blob (metaballs)": (
            P.uv_sphere(0.45, rings=20, segments=40),
            metaballs([(0, 0, 0)] + [(1.1 * np.cos(a), 1.1 * np.sin(a), 0.1) for a in np.linspace(0, 2.4, 5)],
                      [0.5, 0.22, 0.22, 0.22, 0.22, 0.22], resolution=64)),
        "sphere → sphere with horn": (P.uv_sphere(rings=20, segments=40), P.sphere_with_horn(rings=20, segments=40)),
        "cylinder through cone": (P.cylinder(0.4, -1.5, 1.5), P.cone(1.0, -1, 1)),
        "box → torus": (P.box((-0.8, -0.8, -0.5), (0.8, 0.8, 0.5)), P.torus(1.0, 0.3)),
        "offset tori": (P.torus(1, 0.35), P.torus(1, 0.35, center=(0.6, 0.2, 0.1))),
        "nested spheres": (P.uv_sphere(0.5), P.uv_sphere(1.0, rings=20, segments=40)),
    }


def cgal_pairs():
    """CGAL's sample meshes (libcgal-demo): empty where its data is not installed."""
    if not os.path.exists(CGAL_DATA):
        return {}
    knot = fitted(cgal_mesh("knot1.off"), 2.0)
    return {
        "ball → hand (CGAL hand.off)": hand_pair(),
        "knot → knot turned 25° (CGAL knot1.off)": (knot, rotated(knot, 25)),
        "elephant → dino (CGAL samples)": (fitted(cgal_mesh("elephant.off"), 2.0), fitted(cgal_mesh("dino.off"), 2.0)),
        "bunny → armadillo (CGAL samples)": (fitted(cgal_mesh("bunny00.off"), 2.0),
                                             fitted(cgal_mesh("armadillo.off"), 2.0)),
        "bear → bear_bis (CGAL samples)": (fitted(cgal_mesh("bear.off"), 2.0), fitted(cgal_mesh("bear_bis.off"), 2.0)),
        "homer → bunny (CGAL samples)": (fitted(cgal_mesh("homer.off"), 2.0), fitted(cgal_mesh("bunny00.off"), 2.0)),
        "triceratops → elephant (CGAL samples)": (fitted(cgal_mesh("triceratops.off"), 2.0),
                                                  fitted(cgal_mesh("elephant.off"), 2.0)),
        # As they lie: the two overlap unscaled, as the shared test data uses them.
        "blobby → eight (CGAL samples)": (cgal_mesh("blobby.off"), cgal_mesh("eight.off")),
    }


def held_out_pairs():
    """More of CGAL's sample creatures, which no option or weight was chosen on: the looks
    report's check that its figures hold beyond the pairs they were tuned on (empty where
    libcgal-demo's data is not installed)."""
    if not os.path.exists(CGAL_DATA):
        return {}
    mesh = {name: fitted(cgal_mesh(f"{name}.off"), 2.0)
            for name in ("armadillo", "elephant", "triceratops", "dino", "bear", "homer", "cactus")}
    return {
        "armadillo → armadillo turned 25°": (mesh["armadillo"], rotated(mesh["armadillo"], 25)),
        "elephant → elephant turned 30°": (mesh["elephant"], rotated(mesh["elephant"], 30)),
        "triceratops → dino": (mesh["triceratops"], mesh["dino"]),
        "dino → bear": (mesh["dino"], mesh["bear"]),
        "homer → armadillo": (mesh["homer"], mesh["armadillo"]),
        "cactus → cactus turned 40°": (mesh["cactus"], rotated(mesh["cactus"], 40)),
    }


def pairs():
    """name → (A, B): CGAL's sample meshes, marching-cubes blobs, primitives."""
    return {**cgal_pairs(), **built_pairs()}


def open_edges(v, f):
    """Directed edges of a frame without an equal count of reverse edges, after welding equal
    positions (a closed surface has none; collapsed faces are left out)."""
    _, weld = np.unique(np.asarray(v), axis=0, return_inverse=True)
    w = weld.ravel()[np.asarray(f)]
    w = w[(w[:, 0] != w[:, 1]) & (w[:, 1] != w[:, 2]) & (w[:, 0] != w[:, 2])]
    n = np.int64(weld.max() + 1)
    edges = np.concatenate([w[:, k] * n + w[:, (k + 1) % 3] for k in range(3)])
    keys, counts = np.unique(edges, return_counts=True)
    if len(keys) == 0:
        return 0
    reverse = (keys % n) * n + keys // n
    at = np.searchsorted(keys, reverse).clip(0, len(keys) - 1)
    back = np.where(keys[at] == reverse, counts[at], 0)
    return int(np.count_nonzero(back != counts))


def frame_figures(morph, a, b, t, core_points, diag):
    """Per-frame measures of the surface shown at t: core points not enclosed (winding < ½),
    vertices farther than 0.5 % of the diagonal outside A∪B, crossing faces and open edges per
    piece."""
    shown = morph.visible_pieces(t)
    vs, fs, off, crossing, faces, opened = [], [], 0, 0, 0, 0
    for p in shown:
        v = p.at(t)
        f = p.faces.astype(np.int64)
        vs.append(v)
        fs.append(f + off)
        off += len(v)
        crossing += measure.soup_crossing_faces(v, f)
        opened += open_edges(v, f)
        faces += len(f)
    v, f = np.vstack(vs), np.vstack(fs)
    w = measure.winding_numbers(v, f, core_points)
    used = np.unique(f[_area(v, f) > 0].ravel())
    outside = measure.share_outside_union(v[used], a, b, 0.005 * diag) if len(used) else 0.0
    return {"uncovered core": float(np.mean(w < 0.5)), "outside": outside,
            "crossing": crossing / max(faces, 1), "open edges": opened, "vertices": v, "faces": f}


def _area(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def core_samples(a, b, count=600, seed=0):
    """Points inside both A and B (the core), from a uniform sample of the bounding box."""
    rng = np.random.default_rng(seed)
    pts = np.vstack([a[0], b[0]])
    lo, hi = pts.min(0), pts.max(0)
    found = []
    for _ in range(50):
        q = lo + (hi - lo) * rng.random((20 * count, 3))
        q = q[measure.points_inside(a, q) & measure.points_inside(b, q)]
        found.append(q)
        if sum(len(x) for x in found) >= count:
            break
    return np.vstack(found)[:count]


def shown_surface(piece, t):
    """A piece's surface at t without its collapsed faces and unused corners: (vertices, faces)."""
    v = piece.at(t)
    f = piece.faces.astype(np.int64)
    f = f[_area(v, f) > 0]
    used, f = np.unique(f, return_inverse=True)
    return v[used], f.reshape(-1, 3)


def shown_volume(v, f):
    return float(np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6)


def jump(morph, t, eps=1e-9, samples=4000):
    """Hausdorff distance between the surfaces shown just before and just after t."""
    def surface(s):
        vs, fs, off = [], [], 0
        for p in morph.visible_pieces(s):
            vs.append(p.at(s))
            fs.append(p.faces.astype(np.int64) + off)
            off += p.vertex_count
        v, f = np.vstack(vs), np.vstack(fs)
        f = f[_area(v, f) > 0]
        used, f = np.unique(f, return_inverse=True)  # collapsed corners rest anywhere: leave them out
        return v[used], f.reshape(-1, 3)
    return measure.hausdorff(surface(max(t - eps, 0.0)), surface(min(t + eps, 1.0)), samples)
