"""Randomized 3D pairs: exact ends or a clear ValueError, never a crash."""

import numpy as np
import pytest

import coremorph
from coremorph.testing import measure
from coremorph.testing import primitives


def rotation(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


@pytest.mark.parametrize("seed", range(12))
def test_random_primitive_pairs(seed):
    rng = np.random.default_rng(100 + seed)
    makers = [lambda: primitives.uv_sphere(1.0, rings=10, segments=20), lambda: primitives.box(divisions=3),
              lambda: primitives.torus(1.0, 0.4, rings=24, segments=12)]
    a = makers[seed % 3]()
    v, f = makers[(seed // 3) % 3]()
    b = (v @ rotation(rng).T * rng.uniform(0.5, 1.5) + rng.uniform(-1.5, 1.5, 3), f)
    method = ("perimeter", "projection")[seed % 2]
    try:
        m = coremorph.morph_meshes(a, b, method=method)
    except ValueError as exc:
        assert str(exc)
        return
    d = measure.bbox_diagonal(a, b)
    assert measure.hausdorff(m.surface_at(0.0), a, samples=3000) <= 1e-6 * d
    assert measure.hausdorff(m.surface_at(1.0), b, samples=3000) <= 1e-6 * d
    for p in m.pieces:
        assert np.all(np.isfinite(p.sample([0.25, 0.5, 0.75])))
