"""Runs the add-on tests inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- [pytest args]
"""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
sys.exit(pytest.main([HERE, "-p", "no:cacheprovider", *args]))
