"""A small progress bar for long simulations, on stderr, silent when asked or not a terminal."""

from __future__ import annotations

import sys
import time


class Progress:
    """A one-line bar over ``total`` steps labelled ``label``, drawn on ``stream`` (stderr by
    default) only when ``enabled`` and the stream is a terminal."""

    def __init__(self, total: int, label: str, enabled: bool = True, stream=None):
        self.total, self.label = max(1, total), label
        self.stream = stream or sys.stderr
        self.enabled = enabled and getattr(self.stream, "isatty", lambda: False)()
        self._shown = -1
        self._start = time.perf_counter()

    def update(self, done: int) -> None:
        """Redraw the bar for ``done`` steps when its whole percentage changed, with the elapsed
        seconds; end the line once ``done`` reaches ``total``."""
        if not self.enabled:
            return
        percent = int(100 * done / self.total)
        if percent == self._shown:
            return
        self._shown = percent
        filled = percent // 4
        elapsed = time.perf_counter() - self._start
        end = "\n" if done >= self.total else ""
        self.stream.write(f"\r{self.label:<12} [{'#' * filled}{'.' * (25 - filled)}] {percent:3d}% "
                          f"{elapsed:5.1f} s{end}")
        self.stream.flush()
