"""File formats, kept apart from both the geometry and Blender (no bpy here)."""
