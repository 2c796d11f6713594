import bpy
import pytest

import coremorph


@pytest.fixture(scope="session", autouse=True)
def addon():
    coremorph.register()
    yield
    coremorph.unregister()


@pytest.fixture(autouse=True)
def empty_file():
    bpy.ops.wm.read_homefile(use_empty=True)
    yield
