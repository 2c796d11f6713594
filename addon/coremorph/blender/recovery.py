"""A recovery copy of the user's file before native work that could, through a defect, crash
Blender: then nothing is lost, and File ▸ Recover ▸ Auto Save… lists the copy beside Blender's
own autosaves. The copy is removed once the native call returns (or raises)."""

from __future__ import annotations

import contextlib
import os

import bpy

SUFFIX = ".coremorph-recovery"


def recovery_directory() -> str:
    """Where Blender keeps its autosaves and where Recover ▸ Auto Save browses: the parent of
    this session's temporary directory."""
    return os.path.dirname(os.path.normpath(bpy.app.tempdir))


def recovery_path() -> str:
    """<file name or 'untitled'>.coremorph-recovery-<pid>.blend in the recovery directory."""
    stem = os.path.splitext(os.path.basename(bpy.data.filepath))[0] or "untitled"
    return os.path.join(recovery_directory(), f"{stem}{SUFFIX}-{os.getpid()}.blend")


def needs_copy() -> bool:
    """A saved file without changes is its own recovery copy. (Background Blender never marks a
    file dirty, so a never-saved file is always copied.)"""
    return bpy.data.is_dirty or not bpy.data.filepath


@contextlib.contextmanager
def recovery_copy(report=None):
    """Saves a copy of the open file (it stays the open file, and stays modified) for the
    duration of the block. `report(message)` hears when the copy could not be written; the
    work goes on without it."""
    path = None
    if needs_copy():
        path = recovery_path()
        try:
            bpy.ops.wm.save_as_mainfile(filepath=path, copy=True, check_existing=False)
        except RuntimeError as exc:
            path = None
            if report is not None:
                report(f"no recovery copy could be written ({exc}); continuing without one")
    try:
        yield path
    finally:
        if path is not None and os.path.exists(path):
            os.remove(path)
