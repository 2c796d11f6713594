"""register()/unregister(): every UI module's CLASSES, in order, and the menu entry."""

import bpy

from . import (compat, operators_detect, operators_faces, operators_grow, operators_photos, operators_similar, panels,
               properties)

MODULES = (properties, operators_grow, operators_faces, operators_photos, operators_detect, operators_similar, panels)


def register():
    for module in MODULES:
        for cls in module.CLASSES:
            bpy.utils.register_class(cls)
    properties.attach()
    compat.object_menu().append(operators_grow.menu_entry)


def unregister():
    compat.object_menu().remove(operators_grow.menu_entry)
    properties.detach()
    for module in reversed(MODULES):
        for cls in reversed(module.CLASSES):
            bpy.utils.unregister_class(cls)
