#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora (native/fuzz/corpus/<target>/). Run it again after
changing a target's byte layout; libFuzzer grows its own corpus from these."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data: bytes):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def coord(v):
    """FuzzInput.coordinate at unit 1: v on a 1/16 grid in [-8, 8)."""
    b = max(0, min(254, int(round(v * 16)) + 128))
    if b & 0x1F == 0x1F:  # that byte means "special value": step off it
        b -= 1
    return bytes([b, 0])


def u16(n):
    return struct.pack("<H", n)


def polygon(points):
    return u16(len(points) - 3) + b"".join(coord(x) + coord(y) for x, y in points)


def polygon_seeds():
    square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    shifted = [(1, 1), (3, 1), (3, 3), (1, 3)]
    crescent = [(0, 0), (4, 0), (4, 4), (0, 4), (0, 3), (3, 3), (3, 1), (0, 1)]
    bar = [(-1, 1.5), (5, 1.5), (5, 2.5), (-1, 2.5)]
    collinear = [(0, 0), (1, 0), (2, 0), (2, 2), (1, 2), (0, 2)]
    for method in range(4):  # perimeter, midpoint, projection, harmonic
        write("polygon_morph", f"squares_{method}", bytes([method]) + b"\0" + polygon(square) + polygon(shifted))
        write("polygon_morph", f"crescent_bar_{method}", bytes([method]) + b"\0" + polygon(crescent) + polygon(bar))
    write("polygon_morph", "collinear_spacing", bytes([0x10]) + u16(1) + b"\0" + polygon(collinear) + polygon(shifted))
    write("polygon_morph", "contained", bytes([1]) + b"\0" + polygon(square) + polygon([(0.5, 0.5), (1.5, 0.5), (1, 1.5)]))
    write("polygon_morph", "nan", bytes([2]) + b"\0" + u16(0) + bytes([0x1F, 0]) + coord(0) + coord(1) + coord(0) + coord(0) + coord(1))


def mesh_seeds():
    def primitive(kind, size, offset):
        return bytes([kind]) + u16(size) + b"".join(u16(o + 4) for o in offset) + u16(0)

    write("mesh_morph", "boxes_perimeter", bytes([0]) + b"\0" + primitive(1, 3, (0, 0, 0)) + primitive(1, 3, (2, 1, 1)))
    write("mesh_morph", "boxes_projection", bytes([1]) + b"\0" + primitive(1, 3, (0, 0, 0)) + primitive(1, 3, (2, 1, 1)))
    write("mesh_morph", "box_octahedron", bytes([0]) + b"\0" + primitive(1, 4, (0, 0, 0)) + primitive(2, 3, (4, 4, 4)))
    write("mesh_morph", "touching_boxes", bytes([0]) + b"\0" + primitive(1, 3, (0, 0, 0)) + primitive(1, 3, (4, 0, 0)))
    write("mesh_morph", "shared_faces", bytes([1]) + b"\0" + primitive(1, 3, (0, 0, 0)) + primitive(1, 1, (0, 0, 0)))
    write("mesh_morph", "tetra_remeshed", bytes([0x40]) + b"\0" + primitive(0, 7, (0, 0, 0)) + primitive(1, 3, (1, 1, 1)))
    soup = u16(3) + b"".join(coord(v) for v in (0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1)) + u16(4)
    soup += b"".join(u16(i) + b"\0" + u16(j) + u16(k) for i, j, k in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)))
    write("mesh_morph", "soup_tetra", bytes([2]) + b"\0" + soup + primitive(1, 3, (0, 0, 0)))


def pair_seeds():
    """Near-identical and many-sliver pairs: flags, size, scale, noise level, seed, radii."""
    radii = bytes((37 * k + 11) % 256 for k in range(200))
    for method in range(4):
        for mode in range(4):
            # 200 vertices; unit scale; noise 1e-9 (level index 4); a fixed seed.
            write("polygon_pairs", f"m{method}_mode{mode}", bytes([method | mode << 2]) + u16(197) + b"\0" + u16(4)
                  + u16(5) + u16(0) + radii)
    for method in range(2):
        for mode in range(4):
            # 162 vertices (two subdivisions); unit scale; noise 1e-9.
            write("mesh_pairs", f"m{method}_mode{mode}", bytes([method | mode << 1]) + u16(2) + b"\0" + u16(4)
                  + u16(5) + u16(0) + radii)


def region_seeds():
    """flags, scale, noise level, seed, then per region: contours - 1, and per contour:
    points - 3 and the points."""
    def region(*contours):
        return u16(len(contours) - 1) + b"".join(polygon(c) for c in contours)

    ring = ([(0, 0), (4, 0), (4, 4), (0, 4)], [(1, 1), (3, 1), (3, 3), (1, 3)])
    two = ([(0, 0), (1, 0), (1, 4), (0, 4)], [(3, 0), (4, 0), (4, 4), (3, 4)])
    head = bytes([0]) + u16(4) + u16(0) + u16(0)
    write("region_morph", "ring_to_square", bytes([0]) + b"\0" + head[1:] + region(*ring) + region(ring[0]))
    write("region_morph", "bars_to_ring", bytes([2]) + b"\0" + head[1:] + region(*two) + region(*ring))
    write("region_morph", "nudged_copy", bytes([1]) + b"\0" + head[1:] + region(*ring) + region(*ring))
    write("region_morph", "crossing", bytes([0]) + b"\0" + head[1:] + region(ring[0], [(2, 2), (6, 2), (6, 6), (2, 6)])
          + region(*two))


def reader_seeds():
    off = b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
    obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -1 -2 -3\n"
    ply = (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    ply_bin = (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
               b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
               + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + bytes([3]) + struct.pack("<3i", 0, 1, 2))
    stl = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"
    stl_bin = b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12f", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\0\0"
    for i, (name, data) in enumerate([("off", off), ("obj", obj), ("ply", ply), ("stl", stl)]):
        write("mesh_reader", name, bytes([i]) + data)
    write("mesh_reader", "ply_binary", bytes([2]) + ply_bin)
    write("mesh_reader", "stl_binary", bytes([3]) + stl_bin)
    write("mesh_reader", "off_bad_index", bytes([0]) + b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")


def warp_seeds():
    seg = lambda *v: b"".join(coord(x * 8) for x in v)
    base = seg(-0.5, 0.4, 0.5, 0.4) + seg(-0.45, 0.42, 0.5, 0.38)
    write("face_warp", "one_segment", bytes([1]) + u16(0) + base + u16(10) + u16(4) + u16(1) + seg(0.1, 0.1) + u16(8) + u16(8) + u16(0) + u16(4) + u16(4) + u16(1))
    composite = bytes([2 | 4]) + u16(0) + base + u16(10) + u16(4) + u16(1) + seg(0.1, 0.1)
    composite += u16(0) + u16(3) + u16(0) + u16(1)  # bump, 6 landmarks, one pair (0, 1)
    for _face in range(2):
        for x, y in ((-0.5, 0.4), (0.5, 0.4), (0, 0.2), (0, -0.2), (-0.3, -0.5), (0.3, -0.5)):
            composite += coord(x * 10) + coord(y * 10) + b"\1"
    write("face_warp", "composite", composite)


if __name__ == "__main__":
    polygon_seeds()
    mesh_seeds()
    pair_seeds()
    region_seeds()
    reader_seeds()
    warp_seeds()
