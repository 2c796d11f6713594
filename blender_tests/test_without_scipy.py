"""Official Blender builds have numpy but no scipy (nor Debian's other Python packages): the
add-on's modules import, and a 2D growth, a 3D growth and a composite run, with those blocked.
A second Blender process runs scripts/smoke_blender.py, which blocks them before the add-on
is first imported."""

import os
import subprocess

import bpy

import coremorph

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_the_three_operations_run_with_scipy_unimportable():
    addon_dir = os.path.dirname(os.path.dirname(os.path.abspath(coremorph.__file__)))  # the copy under test
    run = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
                          "--python", os.path.join(ROOT, "scripts", "smoke_blender.py"), "--", "--addon-dir", addon_dir],
                         capture_output=True, text=True, timeout=600)
    lines = [line for line in run.stdout.splitlines() if line.startswith("smoke:")]
    assert run.returncode == 0, "\n".join(lines) + run.stderr[-3000:]
    assert "smoke: all checks passed" in lines
    assert sum(line.startswith("smoke: ok") for line in lines) >= 8
