"""The Growth Morph operator: two selected shapes in, one animated object out."""

from __future__ import annotations

import contextlib

import numpy as np

import bpy

from ..growth import planar
from ..growth.meshes import morph_meshes
from ..growth.options import METHODS_3D
from ..jobs import Cancelled, NativeJob
from .operator_base import ReportingOperator, active_object, missing_module, selected_objects
from . import bake, growth, looks, properties, shapes2d, solids
from .recovery import recovery_copy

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
        if context.window is not None and not bpy.app.background:
            started = self._invoke_3d(context)
            if started is not None:
                return started
        return self.execute(context)

    def _solids(self, context, source, target):
        """Both inputs as world-space triangle meshes (voxel-repaired when asked), or None (2D)."""
        meshes = solids.solid_inputs(source, target, context.evaluated_depsgraph_get())
        if meshes is not None and self.repair_voxel_size > 0:
            meshes = [solids.voxel_remeshed(m, self.repair_voxel_size, context) for m in meshes]
        return meshes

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
        meshes = self._solids(context, source, target)
        if meshes is not None:
            return self._run_3d(context, wm, source, target, meshes, frame_start, frame_end)
        method = properties.resolved_method(self.method, 2)
        keys = self.shape_keys or min(frame_end - frame_start, AUTO_KEY_LIMIT)
        times = np.linspace(0.0, 1.0, keys + 1)
        if planar.frame_form(method) == planar.REGIONS:
            return self._run_regions(context, wm, source, target, depsgraph, times, frame_start, frame_end)
        a, b, plane, warnings = shapes2d.common_plane_polygons(source, target, depsgraph)
        wm.progress_update(20)
        with recovery_copy(self._warn):
            result = planar.grow_planar(a, b, method, outline=True, interpolation=self.interpolation,
                                        timing=properties.resolved_timing(self.timing, 2),
                                        spacing=self.spacing if self.spacing > 0 else None)
            wm.progress_update(60)
            frames3d = plane.to_3d(result.sample(times))
        wm.progress_update(80)
        # Nothing in the file has changed so far: a failure above leaves the scene as it was.
        collection = target.users_collection[0] if target.users_collection else context.scene.collection
        # The source's look, or the target's when the source has none.
        obj = bake.bake_polygon_morph(f"{source.name}→{target.name}", frames3d, times, frame_start,
                                      frame_end, collection, material=source.active_material or target.active_material)
        obj["coremorph_method"] = method
        self._finish(context, source, target, [obj])
        for w in warnings:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, f"{obj.name}: {result.vertex_count} vertices, {keys} shape keys "
                              f"({result.info.absorbed_parts} parts absorbed, {result.info.grown_parts} grown)")
        return {"FINISHED"}

    def _run_regions(self, context, wm, source, target, depsgraph, times, frame_start, frame_end):
        """Region growth of every outline: letters, holes and islands (one object, fixed triangles)."""
        a, b, plane = shapes2d.common_plane_regions(source, target, depsgraph)
        wm.progress_update(20)
        with recovery_copy(self._warn):
            result = planar.grow_planar(a, b, "harmonic", timing=properties.resolved_timing(self.timing, 2),
                                        spacing=self.spacing if self.spacing > 0 else None)
            wm.progress_update(60)
            frames3d = plane.to_3d(result.sample(times))
        wm.progress_update(80)
        # Nothing in the file has changed so far: a failure above leaves the scene as it was.
        collection = target.users_collection[0] if target.users_collection else context.scene.collection
        obj = bake.bake_polygon_morph(f"{source.name}→{target.name}", frames3d, times, frame_start, frame_end, collection,
                                      material=source.active_material or target.active_material,
                                      triangles=result.triangles)
        obj["coremorph_method"] = "harmonic"
        self._finish(context, source, target, [obj])
        for repair in result.repairs:
            self.report({"WARNING"}, f"repaired: {repair}")
        info = result.info
        self.report({"INFO"}, f"{obj.name}: {len(result.triangles)} triangles, {len(times) - 1} shape keys "
                              f"({info.absorbed_parts} parts absorbed, {info.grown_parts} grown, "
                              f"{info.core_components} core components, {info.topology_events} topology events)")
        return {"FINISHED"}

    def _run_3d(self, context, wm, source, target, meshes, frame_start, frame_end):
        job = Grow3DJob(self, source, target, meshes, frame_start, frame_end)
        with recovery_copy(self._warn):
            job.job.run_here(lambda f: wm.progress_update(10 + 70 * f))  # execute(): on this thread
        return self._complete(context, job, wm)

    def _warn(self, message):
        self.report({"WARNING"}, message)

    def _complete(self, context, job, wm=None):
        """Bakes a finished job's morph (or reports its failure): the only step that writes."""
        try:
            objects, result = job.finish(context, progress=(lambda f: wm.progress_update(80 + 20 * f)) if wm else None)
        except Cancelled:
            self.report({"INFO"}, "Growth Morph cancelled: nothing was created")
            return {"CANCELLED"}
        self._finish(context, job.source, job.target, objects)
        for r in result.repairs:
            self.report({"WARNING"}, f"repaired: {r}")
        self.report({"INFO"}, f"{job.source.name}→{job.target.name}: {len(objects)} pieces, "
                              f"{result.info.absorbed_parts} parts absorbed, {result.info.grown_parts} grown")
        return {"FINISHED"}

    # A 3D morph in a window runs on a worker thread; Esc cancels it without leaving anything.
    def _invoke_3d(self, context):
        try:
            source, target = _inputs(context)
            frame_start, frame_end = self._frame_range(context.scene)
            if frame_end <= frame_start:
                raise ValueError(f"the frame range {frame_start}–{frame_end} is empty")
            meshes = self._solids(context, source, target)
            if meshes is None:
                return None
            self._job = Grow3DJob(self, source, target, meshes, frame_start, frame_end)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        except ImportError as exc:
            self.report({"ERROR"}, missing_module(self.bl_label, exc))
            return {"CANCELLED"}
        # The recovery copy lasts while the worker runs; modal() closes it.
        self._recovery = contextlib.ExitStack()
        self._recovery.enter_context(recovery_copy(self._warn))
        self._job.job.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        wm = context.window_manager
        if event.type == "ESC":
            self._job.job.cancel()
        if event.type != "TIMER" or not self._job.job.done():
            if event.type == "TIMER":
                wm.progress_update(10 + 70 * self._job.job.fraction)
            return {"RUNNING_MODAL"}
        wm.event_timer_remove(self._timer)
        self._recovery.close()
        try:
            return self._complete(context, self._job)
        except (ValueError, RuntimeError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        except ImportError as exc:
            self.report({"ERROR"}, missing_module(self.bl_label, exc))
            return {"CANCELLED"}
        finally:
            wm.progress_end()

    def _finish(self, context, source, target, objects):
        if self.hide_inputs:
            for o in (source, target):
                o.hide_set(True)
                o.hide_render = True
        for o in selected_objects(context):
            o.select_set(False)
        for obj in objects:
            obj.select_set(True)
        # Active: the object with the Growth slider (a 3D morph's empty, parent of its pieces).
        holder = growth.holder_of(objects[-1]) or objects[-1]
        holder.select_set(True)
        context.view_layer.objects.active = holder


class Grow3DJob:
    """A 3D growth morph in two steps: the native morph (a NativeJob, safe on any thread:
    it only sees arrays), then finish(), which bakes it into the file on the main thread. A
    cancelled or failed job writes nothing. `options` carries the operator's settings."""

    def __init__(self, options, source, target, meshes, frame_start, frame_end):
        method = properties.resolved_method(options.method, 3)
        if method not in METHODS_3D:
            raise ValueError(f"{method} growing is 2D only; use {', '.join(METHODS_3D)} for meshes")
        self.source, self.target = source, target
        self.method, self.keys_setting = method, options.shape_keys
        self.frame_start, self.frame_end = frame_start, frame_end
        self.looks = looks.borrow_missing_materials([m.looks for m in meshes])
        self.cap_material = options.cap_material
        if self.cap_material and self.cap_material not in bpy.data.materials:
            raise ValueError(f"no material named {self.cap_material!r} for the caps")
        self.job = NativeJob(morph_meshes, meshes[0].mesh, meshes[1].mesh, method=method,
                             interpolation=options.interpolation, timing=properties.resolved_timing(options.timing, 3),
                             edge_length=options.spacing if options.spacing > 0 else None)

    def finish(self, context, progress=None):
        """(objects, the MeshMorph); raises the job's error, Cancelled if it was cancelled."""
        result = self.job.wait()
        keys = self.keys_setting or min(self.frame_end - self.frame_start, AUTO_KEY_LIMIT)
        target = self.target
        collection = target.users_collection[0] if target.users_collection else context.scene.collection
        # Piece 0 shows A, piece 1 shows B: each keeps its input's materials and UVs. Harmonic
        # growing adds piece 2, the growth between them.
        objects = bake.bake_mesh_morph(f"{self.source.name}→{target.name}", result, keys, self.frame_start,
                                       self.frame_end, collection, looks=self.looks, progress=progress,
                                       cap_material=bpy.data.materials.get(self.cap_material) if self.cap_material else None)
        for obj in objects:
            obj["coremorph_method"] = self.method
        return objects, result


class COREMORPH_OT_bake_growth(ReportingOperator, bpy.types.Operator):
    """Replace the Growth drivers of the active morph result by keyframes on every frame, for exporters that ignore drivers (glTF, USD, Alembic)"""

    bl_idname = "coremorph.bake_growth"
    bl_label = "Bake Growth to Keyframes"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = active_object(context)
        holder = growth.holder_of(obj) if obj is not None else None
        return holder is not None and not holder.get(growth.BAKED)

    def _run(self, context, wm):
        holder = growth.holder_of(active_object(context))
        result = [holder] + [o for o in holder.children if growth.INTERVAL in o.keys()]
        scene = context.scene
        growth.bake(holder, result, scene.frame_start, scene.frame_end)
        self.report({"INFO"}, f"{holder.name}: growth baked to keyframes on frames {scene.frame_start}–{scene.frame_end}")
        return {"FINISHED"}


def menu_entry(self, context):
    self.layout.separator()
    self.layout.operator(COREMORPH_OT_grow.bl_idname, icon="MOD_SIMPLEDEFORM")


CLASSES = (COREMORPH_OT_grow, COREMORPH_OT_bake_growth)
