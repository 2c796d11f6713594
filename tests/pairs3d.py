"""Overlapping closed-mesh pairs for the 3D tests."""

import os

from coremorph.testing import primitives as P
from coremorph import read_mesh


def built_pairs():
    return {
        "sphere→sphere with horn": (P.uv_sphere(rings=20, segments=40), P.sphere_with_horn(rings=20, segments=40)),
        "cylinder through cone (two chains)": (P.cylinder(0.4, -1.5, 1.5), P.cone(1.0, -1, 1)),
        "box→torus": (P.box((-0.8, -0.8, -0.5), (0.8, 0.8, 0.5)), P.torus(1.0, 0.3)),
        "nested spheres": (P.uv_sphere(0.5), P.uv_sphere(1.0, rings=20, segments=40)),
        "offset tori": (P.torus(1, 0.35), P.torus(1, 0.35, center=(0.6, 0.2, 0.1))),
    }


def shared_pair(data_dir):
    meshes = os.path.join(data_dir, "meshes")
    return read_mesh(os.path.join(meshes, "blobby.off")), read_mesh(os.path.join(meshes, "eight.off"))
