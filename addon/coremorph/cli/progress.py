"""A progress line on stderr, redrawn in place, for the commands' long native calls."""

import sys


class ProgressLine:
    """A progress line on stderr, redrawn in place."""

    def __init__(self, label: str):
        self.label = label
        self.last = -1

    def __call__(self, fraction: float) -> None:
        pct = int(100 * fraction)
        if pct != self.last:
            self.last = pct
            sys.stderr.write(f"\r{self.label}: {pct:3d}%")
            sys.stderr.flush()

    def done(self) -> None:
        if self.last >= 0:  # only end a line that was drawn, so errors stay on one line
            sys.stderr.write("\n")
