"""Runs the add-on tests inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- [pytest args]

COREMORPH_ADDON_DIR names another copy of the package (the chroot stage points it at one that
holds that chroot's _native module).
"""

import os
import sys

import pytest

sys.dont_write_bytecode = True  # no __pycache__ of another Python's version in the checkout
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("COREMORPH_ADDON_DIR", os.path.join(os.path.dirname(HERE), "addon")))

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
sys.exit(pytest.main([HERE, "-p", "no:cacheprovider", *args]))
