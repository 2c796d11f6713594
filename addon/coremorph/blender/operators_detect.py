"""The Detect Landmarks operator: iBUG 68 landmark empties on a textured face mesh, found by
the photograph detector on a render of the mesh through its texture."""

from __future__ import annotations

import numpy as np

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty
from mathutils import Vector

from ..faces.landmarks import mesh as mesh_landmarks
from ..faces.templates import IBUG68_TEMPLATE
from . import face_objects
from .operator_base import ReportingOperator, active_object

FACING_ITEMS = [("auto", "Auto", "Try each axis and keep the most confident face")] + [
    (name, name.upper(), f"The face looks along {name.upper()} (world axes)")
    for name in mesh_landmarks.FACINGS]


def detect_on_object(obj, depsgraph, facing: str = "auto", size: int = mesh_landmarks.DEFAULT_SIZE):
    """MeshLandmarks of a textured mesh object, in world space (ValueError if none is found)."""
    data = face_objects.face_data(obj, depsgraph)
    return mesh_landmarks.detect_mesh_landmarks(data["vertices"], data["triangles"], data["uvs"], data["image"],
                                                facing=facing, size=size)


def place_landmark_empties(obj, landmarks: dict, replace: bool):
    """Landmark empties parented to obj at world points {name: (3,)}: new ones for absent
    names; existing ones move only with replace. Returns (created, moved, kept) names."""
    existing = face_objects.landmark_empties(obj)
    created, moved, kept = [], [], []
    collections = list(obj.users_collection) or [bpy.context.scene.collection]
    for name, point in landmarks.items():
        empty = existing.get(name)
        if empty is not None and not replace:
            kept.append(name)
            continue
        if empty is None:
            empty = bpy.data.objects.new(name, None)
            empty[face_objects.LANDMARK_PROP] = name
            empty.empty_display_type = "SPHERE"
            empty.empty_display_size = 0.01 * max(max(obj.dimensions), 1e-6)
            for coll in collections:
                coll.objects.link(empty)
            empty.parent = obj
            created.append(name)
        else:
            moved.append(name)
        empty.matrix_world.translation = Vector(np.asarray(point, float))
    return created, moved, kept


class COREMORPH_OT_detect_landmarks(ReportingOperator, bpy.types.Operator):
    """Find the iBUG 68 landmarks of the active textured face mesh automatically and add them as the empties Face Composite reads"""

    bl_idname = "coremorph.detect_landmarks"
    bl_label = "Detect Landmarks"
    bl_options = {"REGISTER", "UNDO"}

    facing: EnumProperty(name="Facing", items=FACING_ITEMS, default="auto",
                         description="Where the face looks, in world axes")
    resolution: IntProperty(name="Resolution", default=mesh_landmarks.DEFAULT_SIZE, min=128, max=2048,
                            description="Side of the square render the detector looks at (pixels)")
    replace: BoolProperty(name="Replace Existing", default=False,
                          description="Move landmark empties that exist (else they are kept as placed by hand)")

    @classmethod
    def poll(cls, context):
        obj = active_object(context)
        return obj is not None and obj.type == "MESH"

    def _run(self, context, wm):
        obj = active_object(context)
        if obj is None or obj.type != "MESH":
            raise ValueError("make a textured face mesh the active object")
        face_objects.landmark_empties(obj)  # refuses duplicates before anything is made
        found = detect_on_object(obj, context.evaluated_depsgraph_get(), self.facing, self.resolution)
        wm.progress_update(90)
        # Nothing in the file has changed so far.
        created, moved, kept = place_landmark_empties(obj, found.landmarks, self.replace)
        if found.missed:
            self.report({"WARNING"}, f"{obj.name}: {len(found.missed)} points missed the mesh and sit at the surface "
                                     f"point nearest their ray (check them): {', '.join(found.missed)}")
        if kept:
            self.report({"INFO"}, f"{obj.name}: kept {len(kept)} existing landmarks (Replace Existing moves them)")
        self.report({"INFO"}, f"{obj.name}: detected {len(IBUG68_TEMPLATE.landmarks)} iBUG 68 landmarks "
                              f"(confidence {found.confidence:.2f}, facing {found.facing}); {len(created)} added, "
                              f"{len(moved)} moved")
        return {"FINISHED"}


CLASSES = (COREMORPH_OT_detect_landmarks,)
