"""The shell every coremorph operator shares: a progress bar, and errors reported, not raised."""

import bpy


class ReportingOperator:
    """execute() runs self._run(context, window_manager) between progress_begin/end. A
    ValueError becomes an ERROR report and {'CANCELLED'}; _run creates nothing before its
    inputs are checked, so a failure leaves the file as it was."""

    def execute(self, context):
        wm = context.window_manager
        wm.progress_begin(0, 100)
        try:
            return self._run(context, wm)
        except ValueError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
