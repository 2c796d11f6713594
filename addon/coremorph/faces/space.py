"""Face space on top of a composite (report ch. 5, 8): PCA, regions, traits, caricature and
symmetry. Pure numpy plus the native PCA; the Blender layer turns these into shape keys."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _native
from .result import CompositeResult

# ----------------------------------------------------------------------------- PCA


@dataclass
class FaceSpace:
    """mean (d,), components (k, d) orthonormal, stddev (k,), explained variance ratio (k,)."""

    mean: np.ndarray
    components: np.ndarray
    stddev: np.ndarray
    explained: np.ndarray

    def project(self, sample) -> np.ndarray:
        return (np.asarray(sample, float).reshape(-1) - self.mean) @ self.components.T

    def reconstruct(self, coefficients) -> np.ndarray:
        return self.mean + np.asarray(coefficients, float) @ self.components


def pca(samples, components: Optional[int] = None) -> FaceSpace:
    """PCA of (n, d) samples; components defaults to n − 1 (the most n samples allow)."""
    x = np.asarray(samples)
    if x.ndim != 2 or len(x) < 2:
        raise ValueError("PCA needs an (n, d) array of at least 2 samples")
    k = len(x) - 1 if components is None else int(components)
    if k < 1 or k > len(x) - 1:
        raise ValueError(f"PCA asked for {k} components, but {len(x)} faces allow 1 to {len(x) - 1}")
    data = x if x.dtype == np.float32 else np.ascontiguousarray(x, dtype=np.float64)
    mean, comps, stddev, explained = _native.pca(data, components=k)
    return FaceSpace(mean, comps, stddev, explained)


class ShapeSketch:
    """PCA that streams and merges: count, mean, total scatter, and rows R whose RᵀR is the
    scatter about the mean, cut to the `rank` largest directions once they pass 2·rank.

    Exact up to 2·rank + 1 samples, or while they span at most `rank` directions; beyond that
    the leading components are those of a rank-`rank` sketch (as incremental PCA keeps them). Merging is the parallel
    update of mean and scatter: the two sketches' rows plus one for the means' difference.
    """

    def __init__(self, count: int, mean: np.ndarray, rows: np.ndarray, scatter: float, rank: int):
        self.count, self.mean, self.rows, self.scatter, self.rank = count, mean, rows, scatter, rank

    @classmethod
    def of(cls, sample, rank: int) -> "ShapeSketch":
        x = np.asarray(sample, float).reshape(-1)
        return cls(1, x.copy(), np.empty((0, len(x))), 0.0, int(rank))

    def merge(self, other: "ShapeSketch") -> "ShapeSketch":
        if len(self.mean) != len(other.mean):
            raise ValueError(f"shape sketches of different sizes ({len(self.mean)} and {len(other.mean)})")
        n = self.count + other.count
        delta = other.mean - self.mean
        f = self.count * other.count / n
        rows = np.vstack([self.rows, other.rows, np.sqrt(f) * delta[None, :]])
        out = ShapeSketch(n, self.mean + delta * (other.count / n), rows,
                          self.scatter + other.scatter + f * float(delta @ delta), max(self.rank, other.rank))
        if len(rows) > 2 * out.rank:
            out.rows = out._leading(out.rank)
        return out

    def _leading(self, k: int) -> np.ndarray:
        _, s, vt = np.linalg.svd(self.rows, full_matrices=False)
        return s[:k, None] * vt[:k]

    def space(self, components: int) -> FaceSpace:
        """The leading components, as pca() gives them (stddev with n − 1, explained of the total)."""
        k = int(components)
        if self.count < 2 or not 1 <= k <= self.count - 1:
            raise ValueError(f"PCA asked for {k} components, but {self.count} faces allow 1 to {self.count - 1}")
        _, s, vt = np.linalg.svd(self.rows, full_matrices=False)
        if len(s) < k:
            raise ValueError(f"the PCA sketch holds {len(s)} directions, fewer than the {k} asked for")
        variance = s[:k] ** 2
        explained = variance / self.scatter if self.scatter > 0 else np.zeros(k)
        return FaceSpace(self.mean, vt[:k], np.sqrt(variance / (self.count - 1)), explained)


def shape_space(result: CompositeResult, components: Optional[int] = None) -> FaceSpace:
    """PCA over the remeshed faces' vertex positions (samples of length 3·V); a streamed
    composite that kept no remeshed faces gives the PCA it computed in its pass."""
    if result.remeshed is None:
        space = result.shape_pca
        if space is None:
            raise ValueError("this composite kept no remeshed faces and made no PCA: stream it with pca=K or keep=['remeshed']")
        if components is not None and int(components) != len(space.components):
            if int(components) > len(space.components):
                raise ValueError(f"the streamed PCA has {len(space.components)} components, fewer than {components}")
            k = int(components)
            return FaceSpace(space.mean, space.components[:k], space.stddev[:k], space.explained[:k])
        return space
    n = len(result.remeshed)
    return pca(result.remeshed.reshape(n, -1), components)


def texture_space(result: CompositeResult, components: Optional[int] = None, size: int = 256) -> FaceSpace:
    """PCA over the warped textures, averaged down to about size×size (float32 samples)."""
    imgs = [downsample(t[..., :3], size) for t in result.warped_textures]
    if not imgs:
        raise ValueError("texture PCA needs a composite made with textures")
    return pca(np.stack([i.reshape(-1) for i in imgs]).astype(np.float32), components)


def downsample(image: np.ndarray, size: int) -> np.ndarray:
    """Box-filtered copy whose larger side is at most `size` (integer factor)."""
    f = max(1, int(np.ceil(max(image.shape[:2]) / size)))
    h, w = image.shape[0] // f * f, image.shape[1] // f * f
    return image[:h, :w].reshape(h // f, f, w // f, f, -1).mean(axis=(1, 3))

# ----------------------------------------------------------------------------- regions


def _segment_distance(points, a, b):
    d = b - a
    t = np.clip(((points - a) @ d) / max(d @ d, 1e-300), 0, 1)
    return np.linalg.norm(points - (a + t[:, None] * d), axis=1)


def region_weights(result: CompositeResult, falloff: float = 0.5) -> Dict[str, np.ndarray]:
    """Per-vertex weights in [0, 1] for the template's regions (eyes, nose, mouth for the
    built-in ones) and "rest", from the composite's landmarks. Each region is 1 within its
    radius of its segments and falls to 0 over `falloff` (× the inter-ocular distance) with a
    smoothstep, so region blends have soft borders. The weights are a partition of unity:
    where borders overlap the regions share in proportion, so every vertex's weights sum to 1
    and setting all of one face's region keys to 1 gives that face."""
    template = result.template
    template.needs("regions", "region weights")
    template.needs("interocular", "region weights")
    lm = result.landmarks
    regions = template.region_segments()
    if any(not np.all(np.isfinite(lm[n])) for segs in regions.values() for pair in segs for n in pair):
        raise ValueError("the composite's landmarks are incomplete; regions need all of them")
    a, b = template.interocular
    iod = float(np.linalg.norm(lm[a] - lm[b]))
    radius = dict(template.region_radius)
    v = result.vertices
    out = {}
    for region, segments in regions.items():
        d = np.min([_segment_distance(v, lm[a], lm[b]) for a, b in segments], axis=0) / iod
        x = np.clip((d - radius.get(region, 0.2)) / max(falloff, 1e-9), 0, 1)
        out[region] = 1 - x * x * (3 - 2 * x)
    # A partition of unity: where the regions ask for more than 1 in all, they share it in
    # proportion (continuous, unlike giving the strongest its full weight); rest takes what
    # is left.
    total = np.sum(list(out.values()), axis=0)
    share = 1.0 / np.maximum(total, 1.0)
    out = {n: w * share for n, w in out.items()}
    out["rest"] = 1.0 - np.minimum(total, 1.0)
    return out


def region_masks(result: CompositeResult, falloff: float = 0.5, shape: Optional[Tuple[int, int]] = None) -> Dict[str, np.ndarray]:
    """The region weights in texture space: {region: (H, W) float32}, at the composite
    texture's size unless `shape` is given. Each texel inside a triangle mixes its corners'
    weights as the renderer interpolates them, so the texture mask follows the shape mask;
    texels outside every UV island copy the nearest covered one, so filtering across seams
    stays in the region. They sum to 1 at every texel."""
    if shape is None:
        if result.texture is None:
            raise ValueError("region masks need a composite with a texture, or a shape (H, W)")
        shape = result.texture.shape[:2]
    weights = region_weights(result, falloff)
    names = list(weights)
    field = _native.vertex_field_in_uv(result.triangles, result.uvs, np.stack([weights[n] for n in names], axis=1),
                                       width=int(shape[1]), height=int(shape[0]))
    outside = np.isnan(field[..., 0])
    if outside.all():
        raise ValueError("the composite's UVs cover no texel of the texture")
    if outside.any():
        iy, ix = _native.nearest_set_pixels(~outside)
        field = field[iy, ix]
    return {n: field[..., k] for k, n in enumerate(names)}


def region_blend(result: CompositeResult, values, falloff: float = 0.5):
    """The composite with faces blended in by region, as the region keys do in Blender:
    values is {face (index or name): {region: value}}. Each face moves the shape by
    value × weight × (face − composite) and the texture by value × mask × (face texture −
    composite texture). All of one face's regions at 1 give that face, in shape and texture.
    Returns (vertices (V,3), texture (H,W,3) uint8 or None)."""
    if result.remeshed is None:
        raise ValueError("region blends need the remeshed faces: keep=['remeshed', 'warped_textures'] when streaming")
    weights = region_weights(result, falloff)
    textured = result.texture is not None and len(result.warped_textures) == len(result.remeshed)
    masks = region_masks(result, falloff) if textured else None
    vertices = result.vertices.astype(np.float64).copy()
    base = result.texture[..., :3].astype(np.float64) if textured else None
    texture = base.copy() if textured else None
    for face, by_region in values.items():
        i = _face_index(result, face)
        for region, value in by_region.items():
            if region not in weights:
                raise ValueError(f"unknown region {region!r}; this template has {', '.join(weights)}")
            value = float(value)
            if not np.isfinite(value):
                raise ValueError(f"the value of {result.names[i]} [{region}] is not finite")
            vertices += (value * weights[region])[:, None] * (result.remeshed[i] - result.vertices)
            if textured:
                texture += (value * masks[region])[..., None] * (result.warped_textures[i][..., :3] - base)
    if textured:
        texture = np.clip(np.rint(texture), 0, 255).astype(np.uint8)
    return vertices, texture


def _face_index(result: CompositeResult, face) -> int:
    if isinstance(face, str):
        if face not in result.names:
            raise ValueError(f"no face named {face!r} in this composite")
        return result.names.index(face)
    i = int(face)
    if not 0 <= i < len(result.names):
        raise ValueError(f"face index {i} is out of range for {len(result.names)} faces")
    return i

# ----------------------------------------------------------------------------- traits


def read_scores(path: str, names: Sequence[str]) -> Dict[str, Dict[str, float]]:
    """{trait: {face name: score}} from a CSV whose first column names the faces."""
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise ValueError(f"{path}: cannot read ({exc})") from None
    if len(rows) < 2 or len(rows[0]) < 2:
        raise ValueError(f"{path}: expected a header (face, trait, …) and one row per face")
    traits = [t.strip() for t in rows[0][1:]]
    known = set(names)
    scores = {t: {} for t in traits}
    for lineno, row in enumerate(rows[1:], 2):
        if not row or not row[0].strip():
            continue
        face = row[0].strip()
        if face not in known:
            raise ValueError(f"{path}:{lineno}: unknown face {face!r} (known: {', '.join(names)})")
        for t, k in zip(traits, range(1, len(traits) + 1)):
            cell = row[k].strip() if k < len(row) else ""
            if cell == "":
                raise ValueError(f"{path}:{lineno}: face {face!r} has no {t!r} score")
            try:
                scores[t][face] = float(cell)
            except ValueError:
                raise ValueError(f"{path}:{lineno}: {t!r} score of {face!r} is not a number: {cell!r}") from None
    return scores


def trait_groups(scores: Dict[str, float], names: Sequence[str], k: Optional[int] = None,
                 quantile: Optional[float] = None) -> Tuple[List[int], List[int]]:
    """Indices of the high and low groups: the top and bottom k faces, or a quantile."""
    scored = [i for i, n in enumerate(names) if n in scores]
    order = sorted(scored, key=lambda i: scores[names[i]])
    if quantile is not None:
        if not 0 < quantile <= 0.5:
            raise ValueError("quantile must be in (0, 0.5]")
        k = max(1, int(round(quantile * len(order))))
    k = k if k is not None else max(2, len(order) // 3)
    if k > len(order):
        raise ValueError(f"k = {k} is larger than the number of scored faces ({len(order)})")
    if k < 2:
        raise ValueError(f"a trait group needs at least 2 faces, got {k}")
    if 2 * k > len(order):
        raise ValueError(f"the high and low groups of {k} faces overlap: {len(order)} faces are scored")
    return order[-k:][::-1], order[:k]


def trait_group_sets(scores: Dict[str, Dict[str, float]], names: Sequence[str], k: Optional[int] = None,
                     quantile: Optional[float] = None) -> Dict[str, List[int]]:
    """{"TRAIT_high": indices, "TRAIT_low": indices} for every trait of read_scores(): the groups
    a streamed composite sums in its one pass (composite(..., groups=...))."""
    out = {}
    for trait, table in scores.items():
        high, low = trait_groups(table, names, k=k, quantile=quantile)
        out[f"{trait}_high"], out[f"{trait}_low"] = high, low
    return out


def group_composite(result: CompositeResult, indices: Sequence[int]):
    """(vertices (V,3), texture or None) of the equal-weight composite of some inputs."""
    if result.remeshed is None:
        raise ValueError("this composite kept no remeshed faces: stream it with groups={...}, or keep=['remeshed', 'warped_textures']")
    idx = list(indices)
    shape = result.remeshed[idx].mean(axis=0)
    tex = None
    if result.warped_textures:
        tex = np.rint(np.mean([result.warped_textures[i][..., :3].astype(np.float64) for i in idx], axis=0)).astype(np.uint8)
    return shape, tex

# ----------------------------------------------------------------------------- symmetry

def mirror_plane(landmarks: Dict[str, np.ndarray], mirror_pairs) -> Tuple[np.ndarray, np.ndarray]:
    """(point, unit normal) of the face's mirror plane, from its (left, right) landmark pairs."""
    pairs = [(landmarks[a], landmarks[b]) for a, b in mirror_pairs if a in landmarks and b in landmarks]
    dirs = [(l - r) / np.linalg.norm(l - r) for l, r in pairs if np.linalg.norm(l - r) > 0]
    if len(dirs) < 2:
        raise ValueError("the mirror plane cannot be estimated: fewer than 2 distinct left/right landmark pairs")
    n = np.mean(dirs, axis=0)
    if np.linalg.norm(n) < 0.5:
        raise ValueError("the mirror plane cannot be estimated: the left/right pairs disagree on its direction")
    n = n / np.linalg.norm(n)
    point = np.mean([(l + r) / 2 for l, r in pairs], axis=0)
    return point, n


def reflect(points, plane) -> np.ndarray:
    point, n = plane
    p = np.asarray(points, float)
    return p - 2 * ((p - point) @ n)[:, None] * n


def mirror_map(result: CompositeResult, tol: float = 1e-6):
    """For each supermesh vertex, its mirror partner: (indices (V,k), weights (V,k), exact).
    On a symmetric supermesh (the canonical face) the partners are exact vertex pairs;
    otherwise each is interpolated from the three nearest vertices."""
    rest = result.supermesh_vertices
    size = float(np.linalg.norm(rest.max(0) - rest.min(0)))
    # A first plane from the landmarks, then refitted to the vertex pairs it finds, so that a
    # symmetric supermesh gets its exact symmetry plane.
    result.template.needs("mirror_pairs", "symmetry")
    plane = mirror_plane(_landmarks_on(result, rest), result.template.mirror_pairs)
    for _ in range(3):
        j = _native.nearest_neighbours(rest, reflect(rest, plane), k=1)[1][:, 0]
        gap = rest - rest[j]
        far = np.linalg.norm(gap, axis=1) > 1e-3 * size
        if far.sum() < 3:
            break
        dirs = gap[far] / np.linalg.norm(gap[far], axis=1, keepdims=True)
        dirs *= np.sign(dirs @ plane[1])[:, None]
        n = dirs.mean(0)
        plane = ((rest + rest[j]).mean(0) / 2, n / np.linalg.norm(n))
    d, i = _native.nearest_neighbours(rest, reflect(rest, plane), k=min(3, len(rest)))
    if np.all(d[:, 0] <= tol * size) and np.array_equal(i[:, 0][i[:, 0]], np.arange(len(rest))):
        return i[:, :1], np.ones((len(rest), 1)), True
    w = 1.0 / np.maximum(d, 1e-12 * size)
    return i, w / w.sum(1, keepdims=True), False


def _landmarks_on(result: CompositeResult, vertices):
    """The composite's landmarks carried onto another shape of the same topology (nearest vertex)."""
    out = {}
    for name, p in result.landmarks.items():
        k = int(np.argmin(np.linalg.norm(result.vertices - p, axis=1)))
        out[name] = vertices[k] + (p - result.vertices[k])
    return out


def symmetrize(result: CompositeResult, vertices=None, return_plane: bool = False):
    """A shape (default: the composite) averaged with its mirror image: (V,3). The mirror
    plane comes from the shape's landmarks. On a symmetric supermesh (exact vertex pairs) the
    result is exactly symmetric about that plane; return_plane=True also returns it."""
    shape = result.vertices if vertices is None else np.asarray(vertices, float)
    idx, w, _ = mirror_map(result)
    plane = mirror_plane(_landmarks_on(result, shape), result.template.mirror_pairs)
    partner = (shape[idx] * w[..., None]).sum(1)
    sym = 0.5 * (shape + reflect(partner, plane))
    return (sym, plane) if return_plane else sym


def caricature(result: CompositeResult, vertices, factor: float):
    """Extrapolates a shape away from the composite (factor > 1) or toward it (< 1)."""
    return result.vertices + float(factor) * (np.asarray(vertices, float) - result.vertices)


def trait_blend(result: CompositeResult, high: Sequence[int], low: Sequence[int], value: float):
    """The trait slider at value v in [−1, 1]: basis + v·A + |v|·B, with A = (high − low)/2 and
    B = (high + low)/2 − composite, so that v = +1 is the high-group composite, v = −1 the
    low-group one and v = 0 the composite. Returns (vertices, texture or None)."""
    hs, ht = group_composite(result, high)
    ls, lt = group_composite(result, low)
    v = float(value)
    shape = result.vertices + v * (hs - ls) / 2 + abs(v) * ((hs + ls) / 2 - result.vertices)
    tex = None
    if ht is not None:
        base = result.texture[..., :3].astype(float)
        tex = base + v * (ht.astype(float) - lt.astype(float)) / 2 + abs(v) * ((ht.astype(float) + lt.astype(float)) / 2 - base)
        tex = np.clip(np.rint(tex), 0, 255).astype(np.uint8)
    return shape, tex
