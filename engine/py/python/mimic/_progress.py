"""A progress line for runs started from Python: one line on standard error, redrawn in
place with a carriage return, which terminals and Jupyter (its stderr stream) both show
as a single updating line. At most ten redraws a second."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, label: str, start: float, stop: float, stream=None) -> None:
        self.label, self.start, self.stop = label, start, stop
        self.stream = stream or sys.stderr
        self.began = time.perf_counter()
        self.last = 0.0
        self.t = start

    def _line(self) -> str:
        span = max(self.stop - self.start, 1e-12)
        frac = min(max((self.t - self.start) / span, 0.0), 1.0)
        filled = int(round(30 * frac))
        wall = time.perf_counter() - self.began
        return f"\r{self.label} [{'#' * filled}{'.' * (30 - filled)}] {100 * frac:5.1f}%  t = {self.t:.3f} s  ({wall:.1f} s wall)"

    def update(self, t: float) -> None:
        self.t = t
        now = time.perf_counter()
        if now - self.last >= 0.1:
            self.last = now
            self.stream.write(self._line())
            self.stream.flush()

    def close(self) -> None:
        self.stream.write(self._line() + "\n")
        self.stream.flush()
