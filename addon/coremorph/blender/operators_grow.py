"""The Growth Morph operator: two selected shapes in, one animated object out."""

from __future__ import annotations

import numpy as np

import bpy

from .. import api
from .operator_base import ReportingOperator, active_object, selected_objects
from . import bake, properties, shapes2d, solids

AUTO_KEY_LIMIT = 120


def _inputs(context):
    target = active_object(context)
    others = [o for o in selected_objects(context) if o is not target]
    if target is None or not target.select_get() or len(others) != 1:
        raise ValueError("select exactly two objects: the source, then the target (active)")
    return others[0], target


@properties.grow_operator_options
class COREMORPH_OT_grow(ReportingOperator, bpy.types.Operator):
    """Grow the selected shape into the active one: parts outside the common core are absorbed into it or grow out of it"""

    bl_idname = "coremorph.grow"
    bl_label = "Growth Morph"
    bl_options = {"REGISTER", "UNDO"}
    __annotations__ = {}

    @classmethod
    def poll(cls, context):
        return getattr(context, "mode", "OBJECT") == "OBJECT" and active_object(context) is not None and len(selected_objects(context)) == 2

    def invoke(self, context, event):
        properties.copy_grow_options(context.scene.coremorph_grow, self, only_unset=self.properties)
        return self.execute(context)

    def _frame_range(self, scene):
        if self.use_scene_range:
            return scene.frame_start, scene.frame_end
        return self.frame_start, self.frame_end

    def _run(self, context, wm):
        source, target = _inputs(context)
        frame_start, frame_end = self._frame_range(context.scene)
        if frame_end <= frame_start:
            raise ValueError(f"the frame range {frame_start}–{frame_end} is empty")
        depsgraph = context.evaluated_depsgraph_get()
        meshes = solids.solid_inputs(source, target, depsgraph)
        if meshes is not None:
            return self._run_3d(context, wm, source, target, meshes, frame_start, frame_end)
        a, b, plane, warnings = shapes2d.common_plane_polygons(source, target, depsgraph)
        wm.progress_update(20)
        morph = api.morph_polygons(a, b, method=self.method, interpolation=self.interpolation,
                                   spacing=self.spacing if self.spacing > 0 else None)
        wm.progress_update(60)
        keys = self.shape_keys or min(frame_end - frame_start, AUTO_KEY_LIMIT)
        times = np.linspace(0.0, 1.0, keys + 1)
        frames3d = plane.to_3d(morph.sample(times))
        wm.progress_update(80)
        # Nothing in the file has changed so far: a failure above leaves the scene as it was.
        collection = target.users_collection[0] if target.users_collection else context.scene.collection
        obj = bake.bake_polygon_morph(f"{source.name}→{target.name}", frames3d, times, frame_start,
                                      frame_end, collection, material=target.active_material)
        obj["coremorph_method"] = self.method
        self._finish(context, source, target, [obj])
        for w in warnings:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, f"{obj.name}: {morph.vertex_count} vertices, {keys} shape keys "
                              f"({morph.info['absorbed_parts']} parts absorbed, {morph.info['grown_parts']} grown)")
        return {"FINISHED"}

    def _run_3d(self, context, wm, source, target, meshes, frame_start, frame_end):
        if self.method not in api.METHODS_3D:
            raise ValueError(f"{self.method} growing is 2D only; use perimeter or projection for meshes")
        morph = api.morph_meshes(meshes[0], meshes[1], method=self.method, interpolation=self.interpolation,
                                 edge_length=self.spacing if self.spacing > 0 else None,
                                 progress=lambda f: wm.progress_update(10 + 70 * f))
        keys = self.shape_keys or min(frame_end - frame_start, AUTO_KEY_LIMIT)
        collection = target.users_collection[0] if target.users_collection else context.scene.collection
        objects = bake.bake_mesh_morph(f"{source.name}→{target.name}", morph, keys, frame_start, frame_end,
                                       collection, material=target.active_material,
                                       progress=lambda f: wm.progress_update(80 + 20 * f))
        for obj in objects:
            obj["coremorph_method"] = self.method
        self._finish(context, source, target, objects)
        for r in morph.repairs:
            self.report({"WARNING"}, f"repaired: {r}")
        self.report({"INFO"}, f"{source.name}→{target.name}: {len(objects)} pieces, "
                              f"{morph.info['absorbed_parts']} parts absorbed, {morph.info['grown_parts']} grown")
        return {"FINISHED"}

    def _finish(self, context, source, target, objects):
        if self.hide_inputs:
            for o in (source, target):
                o.hide_set(True)
                o.hide_render = True
        for o in selected_objects(context):
            o.select_set(False)
        for obj in objects:
            obj.select_set(True)
        context.view_layer.objects.active = objects[-1]


def menu_entry(self, context):
    self.layout.separator()
    self.layout.operator(COREMORPH_OT_grow.bl_idname, icon="MOD_SIMPLEDEFORM")


CLASSES = (COREMORPH_OT_grow,)
