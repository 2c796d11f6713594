"""Polygon readers: SVG paths (all commands), polygons, text."""

import numpy as np
import pytest

import coremorph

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


# Mesh files: our own readers (CGAL's PLY reader indexed an empty vector on a property line
# before any element, found by fuzzing). Every failure names the file.
GOOD_MESHES = {
    "t.off": b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    "t.obj": b"# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 3//1 2//1\nf 1 2 4\nf -4 -1 -2\nf 2/1 3/1 4/1\n",
    "t.ply": (b"ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
              b"element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
              b"3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
    "t.stl": (b"solid t\n" + b"".join(
        b"facet normal 0 0 0\nouter loop\n" + b"".join(b"vertex %d %d %d\n" % p for p in tri) + b"endloop\nendfacet\n"
        for tri in (((0, 0, 0), (0, 1, 0), (1, 0, 0)), ((0, 0, 0), (1, 0, 0), (0, 0, 1)),
                    ((0, 0, 0), (0, 0, 1), (0, 1, 0)), ((1, 0, 0), (0, 1, 0), (0, 0, 1)))) + b"endsolid t\n"),
}


@pytest.mark.parametrize("name", sorted(GOOD_MESHES))
def test_mesh_readers_read_a_tetrahedron(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(GOOD_MESHES[name])
    v, f = coremorph.read_mesh(str(path))
    assert v.shape == (4, 3) and f.shape == (4, 3)  # STL corners are welded by position


def test_binary_ply_and_stl(tmp_path):
    import struct

    ply = (b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
           b"property double z\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n"
           + struct.pack(">9d", 0, 0, 0, 1, 0, 0, 0, 1, 0) + bytes([3]) + struct.pack(">3I", 0, 1, 2))
    (tmp_path / "b.ply").write_bytes(ply)
    v, f = coremorph.read_mesh(str(tmp_path / "b.ply"))
    assert np.allclose(v[1], [1, 0, 0]) and f.tolist() == [[0, 1, 2]]
    stl = b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12f", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\0\0"
    (tmp_path / "b.stl").write_bytes(stl)
    v, f = coremorph.read_mesh(str(tmp_path / "b.stl"))
    assert v.shape == (3, 3) and f.shape == (1, 3)


@pytest.mark.parametrize("name, data, message", [
    ("a.ply", b"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "a property before any element"),
    ("a.ply", b"ply\nformat ascii 1.0\nelement vertex 999999999\nproperty float x\nend_header\n0\n", "more than the file holds"),
    ("a.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "refers to vertex 7, but there are 3 vertices (line 6)"),
    ("a.off", b"OFF\n99999999 1 0\n0 0 0\n", "exceed the file's size"),
    ("a.obj", b"v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n", "a vertex needs three coordinates (line 3)"),
    ("a.obj", b"v 0 0 0\nv 1 0 0\nf 1 2\n", "fewer than 3 vertices"),
    ("a.stl", b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", "without exactly three"),
    ("a.xyz", b"1 2 3\n", "unknown mesh format '.xyz'"),
])
def test_corrupt_mesh_files_are_refused_with_the_file_and_line(tmp_path, name, data, message):
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(ValueError) as info:
        coremorph.read_mesh(str(path))
    assert str(path) in str(info.value) and message in str(info.value)


@pytest.mark.parametrize("name, data, reader", [
    ("bad.txt", b"0 0\n1 0\n\xff\xfe 1\n", "read_polygon"),
    ("bad.svg", b'<svg><path d="M 0 0 L 1 Z"/></svg>', "read_svg_polygon"),
    ("bad.svg", b'<svg><rect x="a" width="1" height="1"/></svg>', "read_svg_polygon"),
    ("bad.svg", b'<svg><polygon points="0,0 1e999,0 1,1"/></svg>', "read_svg_polygon"),
    ("bad.obj", b"v 0 0 0\nv 1 0\nf 1 2 3\n", "read_textured_obj"),
    ("huge.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "read_textured_obj"),
])
def test_python_readers_name_the_file_for_fuzzing_findings(tmp_path, name, data, reader):
    from coremorph.io import polygons, svg, textured_obj

    fn = {"read_polygon": polygons.read_polygon, "read_svg_polygon": svg.read_svg_polygon,
          "read_textured_obj": textured_obj.read_textured_obj}[reader]
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(ValueError, match=str(path).replace(".", r"\.")):
        fn(str(path))


def test_svg_regions_take_every_closed_subpath_and_honour_fill_rule(tmp_path):
    from coremorph.io.polygons import read_region

    nested = "M0 0 H4 V-4 H0 Z M1 -1 H3 V-3 H1 Z"  # the inner square drawn the same way round
    path = tmp_path / "a.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{nested}"/>'
                    '<polygon points="10,0 12,0 12,-2"/><path d="M20 0 L21 0" /></svg>')
    region = read_region(str(path))
    assert region.fill_rule == "nonzero" and len(region.contours) == 3  # the open path is left out
    assert region.contours[0][:, 1].max() == 4.0  # y points up
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path style="fill:#000;fill-rule:evenodd" d="{nested}"/></svg>')
    region = read_region(str(path))
    assert region.fill_rule == "evenodd"
    filled = coremorph.morph_regions(coremorph.Region(region.contours, "nonzero"), region)
    areas = []
    for t in (0.0, 1.0):
        v = filled.at(t)
        a, b, c = (v[filled.triangles[:, k]] for k in range(3))
        areas.append(float(0.5 * np.cross(b - a, c - a).sum()))
    assert areas == pytest.approx([16.0, 12.0])  # nonzero fills the inner square, even-odd does not
    bad = tmp_path / "none.svg"
    bad.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L1 1"/></svg>')
    with pytest.raises(ValueError, match="no closed path"):
        read_region(str(bad))
