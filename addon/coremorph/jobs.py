"""Long native calls on a worker thread, with progress and cancellation.

The native code releases the GIL and reports progress through a Python callback; a
NativeJob's callback raises Cancelled once cancel() was called, and the native work unwinds at
its next progress report, with nothing half-built returned. Blender's modal operators use it so
that Esc stops a long morph; pipelines can use it directly:

    job = NativeJob(coremorph.morph_meshes, a, b)
    job.start()
    ...
    job.cancel()
    job.wait()          # raises Cancelled
"""

from __future__ import annotations

import threading
from typing import Any, Callable, Optional


class Cancelled(Exception):
    """A native job was cancelled before it finished."""


class NativeJob:
    """Runs fn(*args, progress=callback, **kwargs) on a thread. Progress is in `fraction`."""

    def __init__(self, fn: Callable[..., Any], *args, **kwargs):
        self._fn, self._args, self._kwargs = fn, args, kwargs
        self._cancel = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.fraction = 0.0
        self.result: Any = None
        self.error: Optional[BaseException] = None
        self._ran = False

    def _progress(self, fraction: float) -> None:
        if self._cancel.is_set():
            raise Cancelled("cancelled")
        self.fraction = float(fraction)

    def _main(self) -> None:
        self.run_here(None)

    def run_here(self, also: Optional[Callable[[float], None]] = None) -> None:
        """Runs the job on the calling thread; `also` sees every progress report too."""
        def progress(fraction):
            self._progress(fraction)
            if also is not None:
                also(fraction)

        try:
            self.result = self._fn(*self._args, progress=progress, **self._kwargs)
        except BaseException as exc:  # handed to the caller by wait()
            self.error = exc
        self._ran = True

    def start(self) -> "NativeJob":
        self._thread = threading.Thread(target=self._main, name="coremorph job", daemon=True)
        self._thread.start()
        return self

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        return self._cancel.is_set()

    def done(self) -> bool:
        return self._ran or (self._thread is not None and not self._thread.is_alive())

    def wait(self, timeout: Optional[float] = None) -> Any:
        """The result; raises the job's error (Cancelled after cancel())."""
        if self._thread is None and not self._ran:
            raise RuntimeError("the job was not started")
        if self._thread is not None:
            self._thread.join(timeout)
            if self._thread.is_alive():
                raise TimeoutError("the job is still running")
        if self.error is not None:
            raise self.error
        return self.result
