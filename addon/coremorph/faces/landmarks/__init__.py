"""Automatic iBUG 68 landmarks: on photographs (detect), on textured scans (mesh), and the
detected points registered to the group's composite (register)."""
