"""Scene settings shown in the sidebar panel; the operator copies them as its defaults."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

METHOD_ITEMS = [
    ("perimeter", "Perimeter", "Vertices travel along the part's perimeter (report §4.2.1)"),
    ("midpoint", "Midpoint", "Vertices travel through midpoints of equal-distance pairs"),
    ("projection", "Projection", "Vertices go straight to their projected partners"),
]
INTERPOLATION_ITEMS = [
    ("linear", "Linear", "Piecewise linear along each vertex path"),
    ("spline", "Spline", "Centripetal Catmull–Rom through each vertex path"),
]


def grow_settings(holder):
    """The growth-morph option properties, shared by the PropertyGroup and the operator."""
    holder.__annotations__.update(
        method=EnumProperty(name="Method", items=METHOD_ITEMS, default="perimeter"),
        interpolation=EnumProperty(name="Interpolation", items=INTERPOLATION_ITEMS, default="linear"),
        spacing=FloatProperty(name="Spacing", default=0.0, min=0.0, unit="LENGTH",
                              description="Resample outlines to this vertex spacing (0: off)"),
        use_scene_range=BoolProperty(name="Scene Range", default=True,
                                     description="Animate over the scene's frame range"),
        frame_start=IntProperty(name="Start", default=1, min=0),
        frame_end=IntProperty(name="End", default=100, min=1),
        shape_keys=IntProperty(name="Shape Keys", default=0, min=0, max=1000,
                               description="Number of shape keys (0: one per frame, up to 120)"),
        hide_inputs=BoolProperty(name="Hide Inputs", default=True,
                                 description="Hide the source and target in the viewport and render"),
    )
    return holder


@grow_settings
class COREMORPH_PG_grow(bpy.types.PropertyGroup):
    """Growth-morph options of the sidebar panel."""

    __annotations__ = {}


CLASSES = (COREMORPH_PG_grow,)


def attach():
    bpy.types.Scene.coremorph_grow = bpy.props.PointerProperty(type=COREMORPH_PG_grow)


def detach():
    del bpy.types.Scene.coremorph_grow
