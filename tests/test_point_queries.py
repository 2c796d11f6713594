"""The native point queries that stand in for scipy inside Blender give scipy's answers."""

import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial import Delaunay, cKDTree

from coremorph import _native


def _canonical(points, triangles):
    out = []
    for a, b, c in np.asarray(triangles):
        if np.cross(points[b] - points[a], points[c] - points[a]) < 0:
            b, c = c, b
        k = int(np.argmin([a, b, c]))
        out.append(tuple(np.roll([a, b, c], -k)))
    return sorted(out)


def test_delaunay_matches_scipy_and_is_ordered():
    points = np.random.default_rng(3).random((300, 2)) * [640, 480]
    tri = _native.delaunay_triangles(points)
    assert [tuple(t) for t in tri] == _canonical(points, Delaunay(points).simplices)
    assert np.all(tri[:, 0] < tri[:, 1]) and np.all(tri[:, 0] < tri[:, 2])
    e1, e2 = points[tri[:, 1]] - points[tri[:, 0]], points[tri[:, 2]] - points[tri[:, 0]]
    assert np.all(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0)


def test_delaunay_of_cocircular_points_is_the_same_every_time_and_covers_the_hull():
    # A grid: every cell's four corners are cocircular, so the triangulation is not unique.
    y, x = np.mgrid[0:6, 0:7]
    points = np.c_[x.ravel(), y.ravel()].astype(float)
    first = _native.delaunay_triangles(points)
    assert all(np.array_equal(first, _native.delaunay_triangles(points)) for _ in range(3))
    e1, e2 = points[first[:, 1]] - points[first[:, 0]], points[first[:, 2]] - points[first[:, 0]]
    assert np.sum(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / 2 == pytest.approx(6 * 5)


def test_delaunay_refuses_bad_points():
    with pytest.raises(ValueError, match="at least 3 points"):
        _native.delaunay_triangles(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="on one line"):
        _native.delaunay_triangles(np.c_[np.arange(5.0), np.arange(5.0)])
    with pytest.raises(ValueError, match="point 1 is not finite"):
        _native.delaunay_triangles(np.array([[0, 0], [np.nan, 1], [1, 0.0]]))


def test_nearest_neighbours_match_a_kd_tree():
    rng = np.random.default_rng(4)
    sites, queries = rng.normal(size=(4000, 3)), rng.normal(size=(2500, 3))
    for k in (1, 3):
        d, i = _native.nearest_neighbours(sites, queries, k=k)
        ds, js = cKDTree(sites).query(queries, k=k)
        np.testing.assert_array_equal(i, np.reshape(js, (-1, k)))
        np.testing.assert_allclose(d, np.reshape(ds, (-1, k)), rtol=1e-12)
    with pytest.raises(ValueError, match="k = 4 must be between 1 and the 3 sites"):
        _native.nearest_neighbours(sites[:3], queries, k=4)
    with pytest.raises(ValueError, match="no sites"):
        _native.nearest_neighbours(np.zeros((0, 3)), queries, k=1)


def test_nearest_set_pixels_match_the_exact_distance_transform():
    rng = np.random.default_rng(5)
    mask = rng.random((120, 170)) > 0.997
    mask[40:60, 30:90] = True
    rows, cols = _native.nearest_set_pixels(mask)
    assert mask[rows, cols].all()
    dist, _ = ndimage.distance_transform_edt(~mask, return_indices=True)
    y, x = np.mgrid[0:120, 0:170]
    np.testing.assert_allclose(np.hypot(rows - y, cols - x), dist, atol=1e-12)
    with pytest.raises(ValueError, match="no pixel of the mask is set"):
        _native.nearest_set_pixels(np.zeros((4, 4), bool))
