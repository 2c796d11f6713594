"""Scene settings shown in the sidebar panel; the operator copies them as its defaults."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from ..growth import options

# Labels and tooltips are the UI's; the names, their order and the defaults are the native
# module's (through growth/options.py), so a method added there shows up here or fails loudly.
_LABELS = {
    "perimeter": ("Perimeter", "Vertices travel along the part's perimeter (report §4.2.1). 3D: the frames in "
                               "between are not closed surfaces (parts collapse onto the intersection curves)"),
    "midpoint": ("Midpoint", "Vertices travel through midpoints of equal-distance pairs"),
    "projection": ("Projection", "Vertices go straight to their projected partners. 3D: the frames in between "
                                 "are not closed surfaces"),
    "harmonic": ("Harmonic", "Every part grows or shrinks as the level sets of a harmonic field: it never folds, "
                             "never uncovers the core and never leaves the two shapes. 2D: every outline (letters, "
                             "holes, islands); 3D: a closed surface in every frame, on a tetrahedral mesh of both "
                             "(slower; fine detail is shown exactly only at the ends)"),
    "area": ("Even Area", "Harmonic: each front sweeps an equal share of its part (area, or volume in 3D) per frame"),
    "level": ("Level u = 1 − t", "Harmonic: the front at time t is the level curve u = 1 − t"),
    "speed": ("Even Pace", "Harmonic 3D: each front moves at an even pace (nine tenths by the way it travels, a "
                           "tenth by volume), so nothing jumps"),
    "linear": ("Linear", "Piecewise linear along each vertex path"),
    "spline": ("Spline", "Centripetal Catmull–Rom through each vertex path"),
}


def _items(names):
    return [(n, *_LABELS[n]) for n in names]


# What Auto means: the default method of each dimension.
AUTO_METHOD = {2: options.DEFAULT_METHOD_2D, 3: options.DEFAULT_METHOD_3D}
METHOD_ITEMS = [("auto", "Auto", f"{_LABELS[AUTO_METHOD[2]][0]} for outlines (2D), "
                                 f"{_LABELS[AUTO_METHOD[3]][0]} for meshes (3D)")] + _items(options.METHODS_2D)
# What Auto means for timing: each dimension's default.
AUTO_TIMING = {2: options.DEFAULT_TIMING, 3: options.DEFAULT_TIMING_3D}
TIMING_ITEMS = [("auto", "Auto", f"{_LABELS[AUTO_TIMING[2]][0]} for outlines (2D), "
                                 f"{_LABELS[AUTO_TIMING[3]][0]} for meshes (3D)")] + _items(options.TIMINGS)
INTERPOLATION_ITEMS = _items(options.INTERPOLATIONS)


def resolved_method(method, dimension):
    """The method the operator runs for `method` (an item of METHOD_ITEMS) on 2D or 3D input."""
    return AUTO_METHOD[dimension] if method == "auto" else method


def resolved_timing(timing, dimension):
    """The timing the operator passes for `timing` (an item of TIMING_ITEMS) on 2D or 3D input."""
    return AUTO_TIMING[dimension] if timing == "auto" else timing


GROW_OPTIONS = ("method", "timing", "interpolation", "spacing", "use_scene_range", "frame_start", "frame_end",
                "shape_keys", "hide_inputs", "repair_voxel_size", "cap_material")


def copy_grow_options(source, target, only_unset=None):
    """Copies the growth-morph options (not PropertyGroup's own `name`) from source to target;
    with only_unset (an operator's properties), only those the caller did not set."""
    for name in GROW_OPTIONS:
        if only_unset is None or not only_unset.is_property_set(name):
            setattr(target, name, getattr(source, name))


def _grow_options(extra):
    return dict(
        method=EnumProperty(name="Method", items=METHOD_ITEMS, default="auto", **extra),
        timing=EnumProperty(name="Timing", items=TIMING_ITEMS, default="auto", **extra),
        interpolation=EnumProperty(name="Interpolation", items=INTERPOLATION_ITEMS, default=options.DEFAULT_INTERPOLATION,
                                   **extra),
        spacing=FloatProperty(name="Spacing", default=0.0, min=0.0, unit="LENGTH",
                              description="Resample outlines to this vertex spacing; harmonic 2D: the longest "
                                          "triangle edge (0: automatic)", **extra),
        repair_voxel_size=FloatProperty(
            name="Voxel Repair", default=0.0, min=0.0, unit="LENGTH",
            description="3D: voxel-remesh both meshes at this size first, which repairs self-intersecting, "
                        "open or non-manifold scans (0: off)", **extra),
        use_scene_range=BoolProperty(name="Scene Range", default=True,
                                     description="Animate over the scene's frame range", **extra),
        frame_start=IntProperty(name="Start", default=1, min=0, **extra),
        frame_end=IntProperty(name="End", default=100, min=1, **extra),
        shape_keys=IntProperty(name="Shape Keys", default=0, min=0, max=1000,
                               description="Number of shape keys (0: one per frame, up to 120)", **extra),
        hide_inputs=BoolProperty(name="Hide Inputs", default=True,
                                 description="Hide the source and target in the viewport and render", **extra),
        cap_material=StringProperty(name="Cap Material", default="",
                                    description="Harmonic 3D: the material of the growth fronts, where new surface "
                                                "shows (empty: the target's, with its texture projected)", **extra),
    )


def grow_settings(holder):
    """The growth-morph options as properties of the sidebar's PropertyGroup."""
    holder.__annotations__.update(_grow_options({}))
    return holder


def grow_operator_options(holder):
    """The same options on the operator. SKIP_SAVE: an invocation starts from the panel's
    settings, not from the last call, and is_property_set() means "passed explicitly"."""
    holder.__annotations__.update(_grow_options({"options": {"SKIP_SAVE"}}))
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
