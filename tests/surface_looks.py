"""Measures of how a 3D growth frame looks: how much of it is the inputs' own surface, how rough
it is, how its area compares with the inputs', and how far it moves between close frames."""

import numpy as np

from coremorph.testing import measure


def face_areas(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def shown(v, f):
    """The frame's faces of non-zero area, welded by position: (vertices, faces)."""
    v = np.asarray(v, float)
    f = np.asarray(f, np.int64)
    f = f[face_areas(v, f) > 0]
    keys, weld = np.unique(v, axis=0, return_inverse=True)
    f = weld.ravel()[f]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    used, f = np.unique(f, return_inverse=True)  # unreached corners rest anywhere
    return keys[used], f.reshape(-1, 3)


def on_input_share(v, f, a, b, tol):
    """Share of the area whose face centroid lies within tol of A's or B's surface."""
    c = v[f].mean(axis=1)
    near = np.zeros(len(c), bool)
    for mesh in (a, b):
        near |= np.linalg.norm(measure.closest_points(mesh, c) - c, axis=1) <= tol
    ar = face_areas(v, f)
    return float(ar[near].sum() / ar.sum())


def roughness(v, f):
    """Mean angle (radians) between the normals of faces that share an edge, weighted by the
    two faces' mean area; edges of more or fewer than two faces are left out."""
    v, f = np.asarray(v, float), np.asarray(f, np.int64)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    ar = 0.5 * np.linalg.norm(n, axis=1)
    n = n / np.maximum(2 * ar, 1e-300)[:, None]
    e = np.concatenate([np.sort(f[:, [k, (k + 1) % 3]], axis=1) for k in range(3)])
    owner = np.tile(np.arange(len(f)), 3)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, owner = e[order], owner[order]
    same = np.all(e[1:] == e[:-1], axis=1)
    starts = np.flatnonzero(np.r_[True, ~same])
    counts = np.diff(np.r_[starts, len(e)])
    two = starts[counts == 2]
    p, q = owner[two], owner[two + 1]
    angle = np.arccos(np.clip((n[p] * n[q]).sum(1), -1, 1))
    w = 0.5 * (ar[p] + ar[q])
    return float((angle * w).sum() / w.sum())


def area(v, f):
    return float(face_areas(np.asarray(v, float), np.asarray(f, np.int64)).sum())


def frame(morph, t):
    """The surface shown at t, welded, without collapsed faces."""
    return shown(*morph.surface_at(t))


def pop(morph, t, dt=0.01, samples=4000):
    """Hausdorff distance between the frames at t and t + dt."""
    return measure.hausdorff(frame(morph, t), frame(morph, min(t + dt, 1.0)), samples)
