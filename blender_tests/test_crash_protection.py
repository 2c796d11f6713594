"""A native crash loses nothing: the operators write a recovery copy of the open file before
native work, and File ▸ Recover ▸ Auto Save… finds it after the crash."""

import os
import signal
import subprocess

import bpy

import coremorph
from coremorph.blender import recovery

HERE = os.path.dirname(os.path.abspath(__file__))
ADDON = os.path.dirname(os.path.dirname(os.path.abspath(coremorph.__file__)))  # the copy under test

# A child Blender builds a scene, then runs Growth Morph with the native call replaced by one
# that raises SIGSEGV inside _native, as a native defect would.
CHILD = """
import sys
sys.path[:0] = [{addon!r}, {here!r}]
import bpy, coremorph
from coremorph import _native
from helpers import mesh_polygon, select
coremorph.register()
bpy.ops.wm.read_homefile(use_empty=True)
mesh_polygon("Hours of work", [(0, 0), (3, 0), (3, 3), (0, 3)], z=2.0)
{inputs}
{call} = lambda *args, **kwargs: _native.testing.crash()
bpy.ops.coremorph.grow({options})
print("the crash did not happen")
"""

FLAT = """
select(mesh_polygon("Square", [(0, 0), (4, 0), (4, 4), (0, 4)]), mesh_polygon("Bar", [(2, 1), (9, 1), (9, 3), (2, 3)]))
"""

SOLID = """
bpy.ops.mesh.primitive_uv_sphere_add()
bpy.ops.mesh.primitive_cube_add(location=(0.8, 0, 0))
select(bpy.data.objects["Sphere"], bpy.data.objects["Cube"])
"""


def crash_child(tmp_path, inputs, call, options=""):
    """Runs the child in its own temporary directory; returns the objects of the one copy."""
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(addon=ADDON, here=HERE, inputs=inputs, call=call, options=options))
    env = dict(os.environ, TMP=str(tmp_path), TMPDIR=str(tmp_path))  # Blender's temporary base
    child = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python", str(script)],
                           env=env, capture_output=True, text=True, timeout=300)
    assert child.returncode == -signal.SIGSEGV, child.stdout[-2000:]
    assert "the crash did not happen" not in child.stdout
    assert (tmp_path / "blender.crash.txt").is_file()  # Blender's own crash report
    copies = sorted(tmp_path.glob(f"untitled{recovery.SUFFIX}-*.blend"))
    assert len(copies) == 1, sorted(p.name for p in tmp_path.iterdir())
    with bpy.data.libraries.load(str(copies[0])) as (data_from, _data_to):
        return set(data_from.objects)


def test_a_native_crash_in_a_2d_morph_leaves_a_recoverable_file(tmp_path):
    assert crash_child(tmp_path, FLAT, "_native.morph_regions") == {"Hours of work", "Square", "Bar"}


def test_a_native_crash_in_a_2d_outline_morph_leaves_a_recoverable_file(tmp_path):
    assert crash_child(tmp_path, FLAT, "_native.morph_polygons", "method='perimeter'") == {"Hours of work", "Square", "Bar"}


def test_a_native_crash_in_a_3d_morph_leaves_a_recoverable_file(tmp_path):
    assert crash_child(tmp_path, SOLID, "_native.morph_meshes") == {"Hours of work", "Sphere", "Cube"}


def test_the_copy_lasts_only_while_the_native_call_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(recovery, "recovery_directory", lambda: str(tmp_path))
    assert recovery.needs_copy()  # a file never saved
    with recovery.recovery_copy() as path:
        assert path is not None and os.path.isfile(path)
        with bpy.data.libraries.load(path) as (data_from, _data_to):
            assert "Cube" not in data_from.objects  # the empty test file
    assert not os.path.exists(path)
    assert bpy.data.filepath == ""  # the open file is still the open file


def test_a_saved_unchanged_file_is_not_copied(tmp_path, monkeypatch):
    monkeypatch.setattr(recovery, "recovery_directory", lambda: str(tmp_path / "copies"))
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "saved.blend"))
    with recovery.recovery_copy() as path:
        assert path is None
