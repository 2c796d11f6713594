"""The few calls that differ between Blender versions, kept in one place.

Tested on Debian's Blender 3.4.1. Blender 4.4 introduced slotted actions (F-curves live in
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


def ensure_fcurve(id_data, data_path: str, action_name: str):
    """An F-curve for `data_path` on `id_data`'s action."""
    action = ensure_action(id_data, action_name)
    if hasattr(action, "fcurve_ensure_for_datablock"):  # Blender 4.4+
        return action.fcurve_ensure_for_datablock(id_data, data_path)
    fc = action.fcurves.find(data_path)
    return fc if fc is not None else action.fcurves.new(data_path)


def object_menu():
    """The 3D Viewport's Object menu class."""
    return bpy.types.VIEW3D_MT_object
