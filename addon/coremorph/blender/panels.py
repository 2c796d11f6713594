"""Sidebar panel, tab "coremorph" in the 3D Viewport."""

import bpy

from . import growth, properties
from .operators_grow import COREMORPH_OT_bake_growth, COREMORPH_OT_grow


class SidebarPanel:
    """Where every coremorph panel lives: the 3D Viewport's sidebar, tab "coremorph"."""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "coremorph"


class COREMORPH_PT_grow(SidebarPanel, bpy.types.Panel):
    bl_label = "Growth Morph"
    bl_idname = "COREMORPH_PT_grow"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.coremorph_grow
        col = layout.column()
        col.label(text="Select source, then target (active)")
        col.prop(settings, "method")
        if settings.method in ("auto", "harmonic"):
            col.prop(settings, "timing")
            col.prop_search(settings, "cap_material", bpy.data, "materials")
        col.prop(settings, "interpolation")
        col.prop(settings, "spacing")
        col.prop(settings, "repair_voxel_size")
        col.prop(settings, "shape_keys")
        col.prop(settings, "use_scene_range")
        sub = col.column(align=True)
        sub.enabled = not settings.use_scene_range
        sub.prop(settings, "frame_start")
        sub.prop(settings, "frame_end")
        col.prop(settings, "hide_inputs")
        op = col.operator(COREMORPH_OT_grow.bl_idname, icon="MOD_SIMPLEDEFORM")
        properties.copy_grow_options(settings, op)


class COREMORPH_PT_growth(SidebarPanel, bpy.types.Panel):
    """The active morph result's Growth: one value to animate, ease or hold."""

    bl_label = "Growth"
    bl_idname = "COREMORPH_PT_growth"

    @classmethod
    def poll(cls, context):
        obj = getattr(context, "active_object", None)
        return obj is not None and growth.holder_of(obj) is not None

    def draw(self, context):
        holder = growth.holder_of(context.active_object)
        col = self.layout.column()
        col.prop(holder, growth.PATH, text="Growth", slider=True)
        if holder.get(growth.BAKED):
            col.label(text="Baked to keyframes", icon="KEYFRAME")
        else:
            col.operator(COREMORPH_OT_bake_growth.bl_idname, icon="KEYFRAME")


class COREMORPH_PT_faces(SidebarPanel, bpy.types.Panel):
    bl_label = "Face Composite"
    bl_idname = "COREMORPH_PT_faces"

    def draw(self, context):
        col = self.layout.column()
        col.label(text="Landmarks: child empties")
        col.operator("coremorph.add_landmarks", icon="EMPTY_AXIS")
        col.operator("coremorph.detect_landmarks", icon="VIEWZOOM")
        col.label(text="Active face = reference")
        col.operator("coremorph.composite", icon="USER")
        col.operator("coremorph.composite_photos", icon="IMAGE_DATA")
        col.operator("coremorph.morph_similar", icon="SHAPEKEY_DATA")
        obj = getattr(context, "active_object", None)
        key = obj.data.shape_keys if obj is not None and obj.type == "MESH" else None
        if key is None or "coremorph_faces" not in obj:
            return
        box = self.layout.box()
        box.label(text="Face weights")
        for kb in key.key_blocks[1:]:
            if kb.name.startswith("face: ") and "[" not in kb.name:
                box.prop(kb, "value", text=kb.name[6:], slider=True)
        row = box.row(align=True)
        row.operator("coremorph.normalise_weights")
        row.operator("coremorph.reset_weights")
        box.operator("coremorph.symmetrize_key")
        explained = obj.get("coremorph_explained_variance")
        if explained:
            box = self.layout.box()
            box.label(text="PCA (explained variance)")
            for k, e in enumerate(list(explained)[:10]):
                box.prop(key.key_blocks[f"PC{k + 1}"], "value", text=f"PC{k + 1}  {100 * e:.1f}%", slider=True)
        traits = [kb for kb in key.key_blocks if kb.name.startswith("trait: ") and "[" not in kb.name
                  and not kb.name.endswith(" offset")]
        if traits:
            box = self.layout.box()
            box.label(text="Traits (low −1 … +1 high)")
            for kb in traits:
                box.prop(kb, "value", text=kb.name[7:], slider=True)


CLASSES = (COREMORPH_PT_grow, COREMORPH_PT_growth, COREMORPH_PT_faces)
