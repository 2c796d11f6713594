"""coremorph: core-based growth morphs and face composites for Blender and Python.

`import coremorph` works without Blender; `register()` / `unregister()` import bpy only
when Blender calls them.
"""

bl_info = {
    "name": "coremorph",
    "author": "coremorph developers",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > coremorph, Object > Growth Morph",
    "description": "Growth morphs between overlapping shapes: parts are absorbed into and grow out of their common core",
    "category": "Animation",
}

__version__ = ".".join(map(str, bl_info["version"]))

import sys as _sys  # noqa: E402

try:
    from . import _native  # noqa: E402
except ImportError as _exc:  # say which Pythons the package has modules for, not only that one failed
    import glob as _glob
    import os as _os

    _have = sorted({_os.path.basename(f).split(".")[1] for f in _glob.glob(_os.path.join(_os.path.dirname(__file__), "_native.*.so"))})
    raise ImportError(f"coremorph's native module does not load in Python {_sys.version_info[0]}.{_sys.version_info[1]} "
                      f"(this package has: {', '.join(_have) or 'none; build it with scripts/build.sh'}): {_exc}") from _exc
from .growth.meshes import MeshMorph, MeshPiece, morph_meshes, read_mesh  # noqa: E402
from .growth.planar import grow_planar, morph_polygons  # noqa: E402
from .growth.polygons import PolygonMorph, VertexPaths  # noqa: E402
from .growth.regions import Region, RegionFrames, morph_regions  # noqa: E402
from .growth.similar import SimilarMorph, morph_similar  # noqa: E402
from .faces.composite import composite  # noqa: E402
from .faces.result import CompositeResult  # noqa: E402
from .faces.stream import composite_stream  # noqa: E402
from .faces.templates import DEFAULT_TEMPLATE, IBUG68_TEMPLATE, FaceTemplate  # noqa: E402
from .jobs import Cancelled, NativeJob  # noqa: E402

__all__ = ["Cancelled", "CompositeResult", "DEFAULT_TEMPLATE", "FaceTemplate", "IBUG68_TEMPLATE", "MeshMorph", "MeshPiece",
           "NativeJob", "PolygonMorph", "Region", "RegionFrames", "SimilarMorph", "VertexPaths", "composite", "composite_stream",
           "grow_planar", "morph_meshes",
           "morph_polygons", "morph_regions", "morph_similar", "read_mesh", "register", "unregister"]


def register():
    from .blender import registration

    registration.register()


def unregister():
    from .blender import registration

    registration.unregister()
