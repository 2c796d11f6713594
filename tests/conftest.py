import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# COREMORPH_ADDON_DIR: another copy of the package (scripts/test.sh --sanitize points it at one
# whose _native is built with ASan and UBSan).
sys.path.insert(0, os.environ.get("COREMORPH_ADDON_DIR", os.path.join(ROOT, "addon")))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

SHARED_DATA = os.path.join(os.path.dirname(ROOT), "shared", "data")


@pytest.fixture
def shared_data():
    if not os.path.isdir(SHARED_DATA):
        pytest.skip(f"shared test data not found at {SHARED_DATA}")
    return SHARED_DATA
