"""Blender-facing code: the only modules that import bpy."""
