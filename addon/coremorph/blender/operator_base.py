"""The shell every coremorph operator shares: a progress bar, and errors reported, not raised."""

import bpy


class ReportingOperator:
    """execute() runs self._run(context, window_manager) between progress_begin/end. A
    ValueError (bad input), RuntimeError (an internal failure) or ImportError (a Python module
    this Blender lacks) becomes an ERROR report and {'CANCELLED'}; _run creates nothing before its
    inputs are checked, so a failure leaves the file as it was."""

    def execute(self, context):
        wm = context.window_manager
        wm.progress_begin(0, 100)
        try:
            return self._run(context, wm)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        except RuntimeError as exc:  # an internal failure of the native code: reported, not raised
            self.report({"ERROR"}, f"{self.bl_label} failed inside coremorph: {exc}")
            return {"CANCELLED"}
        except ImportError as exc:
            self.report({"ERROR"}, missing_module(self.bl_label, exc))
            return {"CANCELLED"}
        finally:
            wm.progress_end()


def missing_module(label: str, exc: ImportError) -> str:
    """The report for an ImportError: official Blender builds bundle only some Python packages."""
    name = f" '{exc.name}'" if getattr(exc, "name", None) else ""
    return f"{label} needs the Python module{name}, which this Blender cannot import: {exc}"


def active_object(context):
    """The active object; the view layer's when the context has none (scripts at startup)."""
    obj = getattr(context, "active_object", None)
    return obj if obj is not None else context.view_layer.objects.active


def selected_objects(context):
    """The selected objects, from the view layer when the context has no selection list."""
    sel = getattr(context, "selected_objects", None)
    return list(sel) if sel is not None else [o for o in context.view_layer.objects if o.select_get()]
