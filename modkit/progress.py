"""Progress of long work on stderr: a bar on a terminal, a line every few seconds in a log.

On a terminal :class:`Progress` redraws one line (label, bar, percentage, elapsed seconds and
an estimate of the seconds left) at most ten times a second and ends it when the work is done.
Without a terminal (CI, ``modkit run ... 2> log``) it writes a plain line every
:data:`LOG_EVERY` seconds and one when the work is done, so a log never stays silent for
long and says how long each stage took. Nothing is written when it is not ``enabled``
(``--quiet``).

Every bar that reaches its end is noted with its label and duration, so that the command line
can give, in its last line, the whole command's wall time and where it went
(:func:`stage_times`).
"""

from __future__ import annotations

import shutil
import sys
import time

LOG_EVERY = 5.0  # s between two lines when stderr is not a terminal
REDRAW_EVERY = 0.1  # s between two redraws of a terminal bar
ETA_AFTER = 0.05  # of the work done before the time left is estimated

_finished: list[tuple[str, float]] = []  # (label, seconds) of the bars that reached their end


def stage_times() -> list[tuple[str, float]]:
    """(label, seconds) of every bar that reached its end since :func:`clear_stage_times`, in
    the order they ended."""
    return list(_finished)


def clear_stage_times() -> None:
    """Forget the stages noted so far (a command does this when it starts)."""
    _finished.clear()


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def _seconds(s: float) -> str:
    return f"{s:.1f} s" if s < 60 else f"{int(s // 60)} min {s % 60:02.0f} s"


class Progress:
    """Progress over ``total`` steps labelled ``label`` on ``stream`` (stderr by default): a bar
    on a terminal, else a line every ``log_every`` seconds and one at the end; nothing unless
    ``enabled``."""

    def __init__(self, total: int, label: str, enabled: bool = True, stream=None,
                 log_every: float = LOG_EVERY):
        self.total, self.label = max(1, total), label
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.terminal = _is_terminal(self.stream)
        self.log_every = log_every
        self._start = time.perf_counter()
        self._shown = self._start - REDRAW_EVERY  # draw at the first update
        self._logged = self._start
        self._done = False
        utf8 = (getattr(self.stream, "encoding", None) or "").lower().replace("-", "") == "utf8"
        self._fill, self._empty = ("\u2588", "\u00b7") if utf8 else ("#", ".")

    def update(self, done: int) -> None:
        """Show that ``done`` of the ``total`` steps are done (redrawn or logged only when it is
        time to); at ``total`` the bar ends, the last line is written and the stage is noted."""
        if self._done:
            return
        now = time.perf_counter()
        finished = done >= self.total
        if finished:
            self._done = True
            _finished.append((self.label, now - self._start))
        if not self.enabled:
            return
        if self.terminal:
            if finished or now - self._shown >= REDRAW_EVERY:
                self._shown = now
                self._write("\r" + self._bar(min(done, self.total), now) + ("\n" if finished else ""))
        elif finished:
            self._write(f"{self.label}: done in {_seconds(now - self._start)}\n")
        elif now - self._logged >= self.log_every:
            self._logged = now
            self._write(f"{self.label}: {self._status(done, now)}\n")

    def _status(self, done: int, now: float) -> str:
        """``40 % after 2.0 s, about 3.0 s left``."""
        elapsed = now - self._start
        text = f"{100 * done // self.total:3d} % after {_seconds(elapsed)}"
        if self.total * ETA_AFTER <= done < self.total:  # before that, too rough a guess
            text += f", about {_seconds(elapsed * (self.total - done) / done)} left"
        return text

    def _bar(self, done: int, now: float) -> str:
        columns = shutil.get_terminal_size((80, 24)).columns
        status = self._status(done, now) if done < self.total else \
            f"100 % in {_seconds(now - self._start)}"
        width = max(10, min(40, columns - len(self.label) - len(status) - 6))
        filled = width * done // self.total
        line = f"{self.label} {self._fill * filled}{self._empty * (width - filled)} {status}"
        return line[: columns - 1].ljust(columns - 1)

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):  # stderr went away (closed pipe, closed file): keep working
            self.enabled = False
