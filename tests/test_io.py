"""Polygon readers: SVG paths (all commands), polygons, text."""

import numpy as np
import pytest

from coremorph.io.polygons import read_polygon
from coremorph.io.svg import parse_path


def test_svg_path_commands_and_relative_coordinates():
    subs = parse_path("M0,0 h 2 v 2 H 0 Z m 5 5 l 1 0 l 0 1 z")
    assert len(subs) == 2 and all(closed for _, closed in subs)
    np.testing.assert_allclose(subs[0][0], [[0, 0], [2, 0], [2, 2], [0, 2]])
    np.testing.assert_allclose(subs[1][0], [[5, 5], [6, 5], [6, 6]])


def test_svg_curves_are_flattened_through_their_end_points():
    (pts, closed), = parse_path("M0 0 C 0 1 1 1 1 0 S 2 -1 2 0 Q 3 1 4 0 T 6 0 A 1 1 0 0 1 8 0 Z")
    assert closed
    for end in ([1, 0], [2, 0], [4, 0], [6, 0], [8, 0]):
        assert np.min(np.linalg.norm(pts - end, axis=1)) < 1e-12
    # the arc from (6,0) to (8,0) with radius 1 bulges by 1
    assert pts[:, 1].min() == pytest.approx(-1.0, abs=0.02) or pts[:, 1].max() == pytest.approx(1.0, abs=0.02)


def test_svg_file_polygon_and_y_axis(tmp_path):
    f = tmp_path / "p.svg"
    f.write_text('<svg xmlns="http://www.w3.org/2000/svg"><polyline points="0 0 1 1"/>'
                 '<polygon points="0,0 4,0 4,2"/></svg>')
    np.testing.assert_allclose(read_polygon(str(f)), [[0, 0], [4, 0], [4, -2]])


def test_svg_without_closed_shape(tmp_path):
    f = tmp_path / "open.svg"
    f.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L 1 1"/></svg>')
    with pytest.raises(ValueError, match="no closed path"):
        read_polygon(str(f))


def test_malformed_svg_path_data(tmp_path):
    with pytest.raises(ValueError, match="malformed"):
        parse_path("M 0 0 L 1")


def test_text_and_json_forms(tmp_path):
    t = tmp_path / "p.txt"
    t.write_text("0 0\n1, 0\n\n1 1  # comment\n")
    np.testing.assert_allclose(read_polygon(str(t)), [[0, 0], [1, 0], [1, 1]])
    j = tmp_path / "p.json"
    j.write_text("[[0,0],[1,0],[1,1]]")
    assert read_polygon(str(j)).shape == (3, 2)
    j.write_text('{"points": [[0,0,0]]}')
    with pytest.raises(ValueError, match=r"\[x, y\] pairs"):
        read_polygon(str(j))


def test_meshlab_picked_points_and_landmark_json(tmp_path):
    from coremorph.io.landmarks import read_landmarks, sidecar_path

    pp = tmp_path / "f.pp"
    pp.write_text('<!DOCTYPE PickedPoints><PickedPoints><point x="1" y="2" z="3" name="nose_tip"/>'
                  '<point x="0" y="1" z="0.5" name="mouth_l"/></PickedPoints>')
    marks = read_landmarks(str(pp))
    np.testing.assert_allclose(marks["nose_tip"], [1, 2, 3])
    pp.write_text('<PickedPoints><point x="1" y="2" z="3" name="a"/><point x="1" y="2" z="3" name="a"/></PickedPoints>')
    with pytest.raises(ValueError, match="duplicate landmark name 'a'"):
        read_landmarks(str(pp))
    pp.write_text("<PickedPoints><point x=")
    with pytest.raises(ValueError, match="corrupt PickedPoints"):
        read_landmarks(str(pp))
    js = tmp_path / "face.landmarks.json"
    js.write_text('{"landmarks": {"a": [1, 2]}}')
    with pytest.raises(ValueError, match="three finite numbers"):
        read_landmarks(str(js))
    (tmp_path / "face.obj").write_text("")
    assert sidecar_path(str(tmp_path / "face.obj")) == str(js)
