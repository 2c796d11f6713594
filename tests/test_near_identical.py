"""Near-identical inputs: an outline and a copy of it with tiny noise, as a duplicated and nudged
object or rounding in a transform makes them. They cut into dozens of sliver parts thinner than
double precision can mesh; every method must still give exact ends, or a clear ValueError.
(The default 2D method once crashed its host on these.)"""

import os

import numpy as np
import pytest

import coremorph
from coremorph.growth import options as api
from coremorph.testing import measure
from coremorph.testing import primitives
from conftest import SHARED_DATA
from coremorph.io.glyphs import glyph_polygon
from polygon_metrics import diag, hausdorff

NOISE = [1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5]
SCALES = [1e-6, 1e-3, 1.0, 1e3, 1e6]
END_TOLERANCE = 1e-6  # of the pair's diagonal


def trefoil_flower(noise):
    """200 points on r = 1 + 0.3 sin 3θ, and that outline plus Gaussian noise (numpy seed 5)."""
    th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    r = 1 + 0.3 * np.sin(3 * th)
    a = np.c_[r * np.cos(th), r * np.sin(th)]
    np.random.seed(5)
    return a, a + np.random.normal(0, noise, a.shape)


def reversed_star(noise):
    """A random 51-point star-shaped polygon, and its reversed copy with relative noise."""
    rng = np.random.default_rng(1)
    th = np.sort(rng.uniform(0, 2 * np.pi, 51))
    r = rng.uniform(0.5, 1.5, 51)
    a = np.c_[r * np.cos(th), r * np.sin(th)]
    return a, a[::-1] * (1 + rng.normal(0, noise, a.shape))


def check_ends_or_value_error(make, method, noise, scale):
    a, b = make(noise)
    a, b = a * scale, b * scale
    try:
        morph = coremorph.morph_polygons(a, b, method=method)
    except ValueError as exc:
        # The only refusal such a pair may get: equal within the tolerance of the decomposition.
        assert "the same shape" in str(exc)
        assert noise <= 1e-10
        return None
    frames = morph.sample([0.0, 0.5, 1.0])
    assert np.isfinite(frames).all()
    d = diag(a, b)
    assert hausdorff(frames[0], a) <= END_TOLERANCE * d
    assert hausdorff(frames[-1], b) <= END_TOLERANCE * d
    info = morph.info
    assert info.harmonic_fallbacks == sum(info.harmonic_fallback_reasons.values())
    return info


@pytest.mark.parametrize("make", [trefoil_flower, reversed_star])
@pytest.mark.parametrize("method", api.METHODS_2D)
def test_near_identical_outlines_morph_with_exact_ends(make, method):
    fell_back = 0
    for noise in NOISE:
        for scale in SCALES:
            info = check_ends_or_value_error(make, method, noise, scale)
            if info is not None:
                fell_back += info.harmonic_fallbacks
    if method != "harmonic":
        assert fell_back == 0
    # Harmonic growing gives the slivers up for a named reason, never silently.


def test_sliver_parts_fall_back_for_a_named_reason():
    a, b = trefoil_flower(1e-9)
    info = coremorph.morph_polygons(a, b, method="harmonic").info
    reasons = info.harmonic_fallback_reasons
    assert info.absorbed_parts + info.grown_parts > 50
    assert reasons["sliver"] > 0
    assert info.harmonic_fallbacks <= info.absorbed_parts + info.grown_parts


def test_intersection_vertices_lie_on_both_outlines():
    # CGAL's to_double on an exact number rounds to 1e-5 of its value: the crossings of
    # near-parallel edges came back 1e-7 off both outlines, and the ends off by as much.
    a, b = trefoil_flower(1e-7)
    morph = coremorph.morph_polygons(a, b, method="perimeter")
    frames = morph.sample([0.0, 1.0])
    d = diag(a, b)
    assert hausdorff(frames[0], a) <= 1e-12 * d
    assert hausdorff(frames[1], b) <= 1e-12 * d


@pytest.mark.parametrize("glyph, font", [("G", "DejaVuSerif"), ("S", "DejaVuSans"), ("3", "DejaVuSerif")])
def test_a_glyph_and_its_nudged_copy_morph_with_exact_ends(glyph, font):
    # What an artist makes by duplicating a text object and nudging it: the glyph's outline
    # against a noisy copy of itself, as it is and reversed with a shifted start.
    a = glyph_polygon(glyph, font)
    rng = np.random.default_rng(3)
    for noise in (1e-9, 1e-6):
        b = a + rng.normal(0, noise * diag(a, a), a.shape)
        for target in (b, np.roll(b[::-1], 7, axis=0)):
            for method in api.METHODS_2D:
                frames = coremorph.morph_polygons(a, target, method=method).sample([0.0, 0.5, 1.0])
                d = diag(a, target)
                assert np.isfinite(frames).all()
                assert hausdorff(frames[0], a) <= END_TOLERANCE * d, (glyph, noise, method)
                assert hausdorff(frames[-1], target) <= END_TOLERANCE * d, (glyph, noise, method)


@pytest.mark.parametrize("method", api.METHODS_3D)
def test_near_identical_closed_meshes_morph_with_exact_ends(method):
    meshes = [("sphere", primitives.uv_sphere()), ("torus", primitives.torus())]
    eight = os.path.join(SHARED_DATA, "meshes", "eight.off")
    if os.path.isfile(eight):  # the shared data is optional; the primitives always run
        meshes.append(("eight", coremorph.read_mesh(eight)))
    rng = np.random.default_rng(5)
    for name, (v, f) in meshes:
        for noise, scale in [(1e-12, 1.0), (1e-9, 1e-3), (1e-9, 1e3), (1e-6, 1.0)]:
            a = np.asarray(v, float) * scale
            b = a + rng.normal(0, noise * scale, a.shape)
            morph = coremorph.morph_meshes((a, f), (b, f), method=method)
            d = measure.bbox_diagonal((a, f))
            assert measure.hausdorff(morph.surface_at(0.0), (a, f)) <= END_TOLERANCE * d, name
            assert measure.hausdorff(morph.surface_at(1.0), (b, f)) <= END_TOLERANCE * d, name
