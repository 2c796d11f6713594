"""A Python module this Blender lacks surfaces as the operator's error report, not as a raw
traceback, and the file stays as it was."""

import bpy
import pytest

from coremorph.faces import space as face_space

from coremorph.growth import regions

from helpers import file_digest, mesh_polygon, select
from test_faces import face_objects_in_scene, select_faces
from test_grow2d import SQUARE, SQUARE_AND_BAR


def missing(*args, **kwargs):
    raise ModuleNotFoundError("No module named 'scipy'", name="scipy")


def test_a_growth_reports_a_missing_module(monkeypatch):
    select(mesh_polygon("Square", SQUARE), mesh_polygon("Bar", SQUARE_AND_BAR))
    monkeypatch.setattr(regions, "morph_regions", missing)
    before = file_digest()
    with pytest.raises(RuntimeError, match="Growth Morph needs the Python module 'scipy', which this Blender cannot import"):
        bpy.ops.coremorph.grow()
    assert file_digest() == before


def test_a_composite_reports_a_missing_module(monkeypatch):
    objs, _ = face_objects_in_scene(3)
    select_faces(objs, objs[0])
    monkeypatch.setattr(face_space, "shape_space", missing)
    before = file_digest()
    with pytest.raises(RuntimeError, match="needs the Python module 'scipy'"):
        bpy.ops.coremorph.composite()
    assert file_digest() == before
