"""coremorph: core-based growth morphs and face composites for Blender and Python.

`import coremorph` works without Blender; `register()` / `unregister()` import bpy only
when Blender calls them.
"""

bl_info = {
    "name": "coremorph",
    "author": "coremorph developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > coremorph, Object > Growth Morph",
    "description": "Growth morphs between overlapping shapes: parts are absorbed into and grow out of their common core",
    "category": "Animation",
}

__version__ = ".".join(map(str, bl_info["version"]))

from .api import MeshMorph, MeshPiece, PolygonMorph, VertexPaths, morph_meshes, morph_polygons, read_mesh  # noqa: E402
from .faces import DEFAULT_TEMPLATE, CompositeResult, FaceTemplate, composite  # noqa: E402
from .jobs import Cancelled, NativeJob  # noqa: E402

__all__ = ["Cancelled", "CompositeResult", "DEFAULT_TEMPLATE", "FaceTemplate", "MeshMorph", "MeshPiece", "NativeJob", "PolygonMorph",
           "VertexPaths", "composite", "morph_meshes", "morph_polygons", "read_mesh", "register", "unregister"]


def register():
    from .blender import registration

    registration.register()


def unregister():
    from .blender import registration

    registration.unregister()
