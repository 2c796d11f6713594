"""Very large inputs complete, or fail with a clear MemoryError: never a crash. The 5M-triangle
run itself is a benchmark (scripts/bench.py large3d); here a memory cap forces the failure."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SCRIPT = """
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, ({limit}, {limit}))
sys.path.insert(0, {addon!r})
import coremorph
from coremorph.testing.primitives import uv_sphere
a = uv_sphere(1.0, rings=500, segments=1000)
b = uv_sphere(1.0, center=(0.8, 0.1, 0.05), rings=500, segments=1000)
try:
    coremorph.morph_meshes(a, b)
    print("completed")
except MemoryError as e:
    print("MemoryError:", e)
"""


def test_running_out_of_memory_is_a_clear_memory_error_not_a_crash():
    addon = os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon"))
    if os.environ.get("LD_PRELOAD"):  # under the sanitizer runtime a hard address-space cap is meaningless
        return
    code = SCRIPT.format(limit=800 * 2**20, addon=addon)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"the process died (status {r.returncode}): {r.stderr[-600:]}"
    assert "MemoryError: morph_meshes ran out of memory on 998000 + 998000 triangles" in r.stdout, r.stdout + r.stderr
