"""Plane fitting and outline extraction used by the Blender operator (pure numpy)."""

import numpy as np
import pytest

from coremorph.growth import outline


def test_xy_plane_keeps_coordinates_exactly():
    pts = np.array([[0, 0, 2], [3, 0, 2], [3, 1, 2], [0.5, 4, 2]], float)
    plane = outline.fit_plane(pts)
    np.testing.assert_array_equal(plane.normal, [0, 0, 1])
    np.testing.assert_array_equal(plane.to_2d(pts), pts[:, :2])
    np.testing.assert_array_equal(plane.to_3d(plane.to_2d(pts)), pts)


def test_tilted_plane_round_trips():
    rng = np.random.default_rng(1)
    normal = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    u = np.cross(normal, [1, 0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    pts = rng.normal(size=(20, 2)) @ np.vstack([u, v]) + [1, 2, 3]
    plane = outline.fit_plane(pts)
    assert plane.distances(pts).max() < 1e-12
    np.testing.assert_allclose(plane.to_3d(plane.to_2d(pts)), pts, atol=1e-12)


def test_boundary_of_two_quads_is_one_loop():
    # two quads sharing an edge: 6 boundary edges, one loop of 6 vertices
    start, total = np.array([0, 4]), np.array([4, 4])
    verts = np.array([0, 1, 4, 3, 1, 2, 5, 4])
    edges = outline.boundary_edges(start, total, verts)
    assert len(edges) == 6
    loops, open_chains = outline.closed_loops(edges)
    assert open_chains == 0 and len(loops) == 1 and sorted(loops[0]) == [0, 1, 2, 3, 4, 5]


def test_open_wire_is_not_a_loop():
    loops, open_chains = outline.closed_loops(np.array([[0, 1], [1, 2], [2, 3]]))
    assert loops == [] and open_chains == 1


def test_holes_are_refused_and_separate_pieces_warn():
    outer = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    hole = np.array([[1, 1], [2, 1], [2, 2], [1, 2]], float)
    with pytest.raises(ValueError, match="holes"):
        outline.select_outline([outer, hole], "Ring")
    far = hole + 10
    poly, warning = outline.select_outline([far, outer], "Two")
    assert poly is outer and "2 separate outlines" in warning
    with pytest.raises(ValueError, match="no closed outline"):
        outline.select_outline([], "Empty")
