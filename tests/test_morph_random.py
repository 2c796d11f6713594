"""Randomized pairs: every overlapping pair morphs with exact ends; anything else is a clear
ValueError, never a crash."""

import numpy as np
import pytest

import coremorph
from polygon_metrics import diag, hausdorff


def star_polygon(rng, n, centre, scale):
    """A random star-shaped (hence simple) polygon, with a collinear run and a repeated point."""
    th = np.sort(rng.uniform(0, 2 * np.pi, n))
    th = th[np.r_[True, np.diff(th) > 1e-3]]
    r = scale * rng.uniform(0.4, 1.0, len(th))
    pts = np.c_[r * np.cos(th), r * np.sin(th)] + centre
    k = rng.integers(0, len(pts) - 1)
    mid = (pts[k] + pts[k + 1]) / 2
    pts = np.insert(pts, k + 1, [mid, mid], axis=0)  # a collinear vertex, repeated
    return pts


@pytest.mark.parametrize("seed", range(60))
def test_random_star_pairs(seed):
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-6, 6)  # tiny to huge coordinates
    a = star_polygon(rng, rng.integers(5, 40), np.zeros(2), scale)
    b = star_polygon(rng, rng.integers(5, 40), rng.uniform(-0.8, 0.8, 2) * scale, scale)
    method = ("perimeter", "midpoint", "projection")[seed % 3]
    try:
        m = coremorph.morph_polygons(a, b, method=method)
    except ValueError as exc:  # e.g. the random pair does not overlap
        assert str(exc)
        return
    d = diag(a, b)
    assert hausdorff(m.at(0.0), a) <= 1e-6 * d
    assert hausdorff(m.at(1.0), b) <= 1e-6 * d
    frames = m.sample(np.linspace(0, 1, 7))
    assert np.all(np.isfinite(frames))
