"""Mesh datablocks from numpy arrays, for every module that writes geometry into Blender."""

from __future__ import annotations

import numpy as np

import bpy


def floats(values) -> np.ndarray:
    """values as the flat float32 buffer that foreach_set copies as it is. Blender keeps
    coordinates, UVs and keyframes in float32 and converts any other buffer item by item,
    three times slower; the rounding is the same."""
    return np.ascontiguousarray(values, np.float32).reshape(-1)


def new_mesh(name: str, co: np.ndarray, triangles=None):
    """A new mesh datablock from (V,3) positions `co`: one n-gon through them (triangles=None) or the
    given (F,3) triangles. Written in bulk with foreach_set, never vertex by vertex."""
    mesh = bpy.data.meshes.new(name)
    k = len(co)
    mesh.vertices.add(k)
    mesh.vertices.foreach_set("co", floats(co))
    if triangles is None:
        loops = np.arange(k, dtype=np.int32)
        starts, totals = np.array([0], np.int32), np.array([k], np.int32)
    else:
        tri = np.asarray(triangles, np.int32)
        loops = tri.reshape(-1)
        starts = np.arange(0, 3 * len(tri), 3, dtype=np.int32)
        totals = np.full(len(tri), 3, np.int32)
    mesh.loops.add(len(loops))
    mesh.loops.foreach_set("vertex_index", loops)
    mesh.polygons.add(len(starts))
    mesh.polygons.foreach_set("loop_start", starts)
    mesh.polygons.foreach_set("loop_total", totals)
    mesh.update(calc_edges=True)
    return mesh
