"""Sidebar panel, tab "coremorph" in the 3D Viewport."""

import bpy

from .operators_grow import COREMORPH_OT_grow


class COREMORPH_PT_grow(bpy.types.Panel):
    bl_label = "Growth Morph"
    bl_idname = "COREMORPH_PT_grow"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "coremorph"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.coremorph_grow
        col = layout.column()
        col.label(text="Select source, then target (active)")
        col.prop(settings, "method")
        col.prop(settings, "interpolation")
        col.prop(settings, "spacing")
        col.prop(settings, "shape_keys")
        col.prop(settings, "use_scene_range")
        sub = col.column(align=True)
        sub.enabled = not settings.use_scene_range
        sub.prop(settings, "frame_start")
        sub.prop(settings, "frame_end")
        col.prop(settings, "hide_inputs")
        op = col.operator(COREMORPH_OT_grow.bl_idname, icon="MOD_SIMPLEDEFORM")
        for prop in settings.bl_rna.properties:
            if prop.identifier != "rna_type":
                setattr(op, prop.identifier, getattr(settings, prop.identifier))


class COREMORPH_PT_faces(bpy.types.Panel):
    bl_label = "Face Composite"
    bl_idname = "COREMORPH_PT_faces"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "coremorph"

    def draw(self, context):
        col = self.layout.column()
        col.label(text="Landmarks: child empties of each face")
        col.operator("coremorph.add_landmarks", icon="EMPTY_AXIS")
        col.label(text="Select faces; the active one is the reference")
        col.operator("coremorph.composite", icon="USER")


CLASSES = (COREMORPH_PT_grow, COREMORPH_PT_faces)
