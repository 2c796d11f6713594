"""The few calls that differ between Blender versions, kept in one place.

Tested on Debian's Blender 3.4.1 (Debian 12), 4.3.2 (Debian 13) and 5.2 (sid). Blender 4.4 introduced slotted actions (F-curves live in
channel bags, reached through `fcurve_ensure_for_datablock`), and 5.0 removed
`Action.fcurves`; the helpers below pick whichever API the running Blender has.
"""

import bpy


def ensure_action(id_data, name: str):
    """The action animating `id_data`, created if missing."""
    ad = id_data.animation_data or id_data.animation_data_create()
    if ad.action is None:
        ad.action = bpy.data.actions.new(name=name)
    return ad.action


def ensure_fcurve(id_data, data_path: str, action_name: str, index: int = 0):
    """An F-curve for `data_path` (component `index`) on `id_data`'s action."""
    action = ensure_action(id_data, action_name)
    if hasattr(action, "fcurve_ensure_for_datablock"):  # Blender 4.4+
        return action.fcurve_ensure_for_datablock(id_data, data_path, index=index)
    fc = action.fcurves.find(data_path, index=index)
    return fc if fc is not None else action.fcurves.new(data_path, index=index)


def find_fcurve(action, id_data, data_path: str, index: int = 0):
    """The F-curve animating id_data.data_path in `action`, or None."""
    if hasattr(action, "fcurves"):  # up to Blender 4.x
        return action.fcurves.find(data_path, index=index)
    from bpy_extras import anim_utils  # Blender 5.0+: F-curves live in the slot's channel bag

    bag = anim_utils.action_get_channelbag_for_slot(action, id_data.animation_data.action_slot)
    return bag.fcurves.find(data_path, index=index) if bag is not None else None


def action_fcurves(action) -> list:
    """Every F-curve of `action`, whichever slots they animate."""
    layers = getattr(action, "layers", None)
    if layers:  # a layered action (Blender 4.4+; the only kind from 5.0)
        return [fc for layer in layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves]
    return list(getattr(action, "fcurves", ()))


def new_shape_key(obj, name: str):
    """A new shape key on obj, from the basis (not the mix), at value 0. Blender 5 gives new
    keys the value 1; coremorph's keys start off, so that the mix shows the basis."""
    kb = obj.shape_key_add(name=name, from_mix=False)
    kb.value = 0.0
    return kb


def set_property_range(id_data, name: str, low: float, high: float, description: str) -> None:
    """The slider range and tooltip of custom property id_data[name] (Blender 3.0+ API)."""
    ui = id_data.id_properties_ui(name)
    ui.update(min=low, max=high, soft_min=low, soft_max=high, description=description)


def gltf_one_animation() -> dict:
    """glTF export options that put every assigned action (shape key weights and the pieces'
    scales) into one animation: Blender 3.6 replaced the switch export_nla_strips (now
    ignored) by export_animation_mode."""
    props = bpy.ops.export_scene.gltf.get_rna_type().properties
    if "export_animation_mode" in props:
        return {"export_animation_mode": "ACTIVE_ACTIONS"}
    return {"export_nla_strips": False}


def object_menu():
    """The 3D Viewport's Object menu class."""
    return bpy.types.VIEW3D_MT_object
