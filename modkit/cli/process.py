"""The ``modkit`` program's own process (:func:`modkit.cli.program`), as against a caller's
that runs :func:`modkit.cli.main` (the tests): what it does with Python's garbage collector
while it imports, and how it ends."""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

_ENDED: dict[str, int] = {}  # the code main() returned, once it has
_PROGRAM: dict[str, bool] = {}  # {"running": True} in the modkit program's own process


def started() -> None:
    """This process is the modkit program's own."""
    _PROGRAM["running"] = True


def ended(code: int) -> None:
    """The program's command returned ``code``: the process ends with it (:func:`end_without_tear_down`)."""
    _ENDED["code"] = code


@contextmanager
def long_lived() -> Iterator[None]:
    """In the modkit program's own process (not in a caller's, such as the tests'), the objects
    made in the block, the modules a command imports, are kept out of the garbage collector's
    way: it is paused while they are made, and then they are frozen (``gc.freeze``), as objects
    that live as long as the process. Collected as they came, and then traversed by every
    later full collection, they cost a ``modkit run`` 77 ms of CPU in 149 collections; kept
    out, its collections took 8 ms in 23 (objects freed by reference counting are freed as
    before)."""
    if not _PROGRAM or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        gc.enable()


def end_without_tear_down() -> None:
    """The program's last exit hook: after the command's threads have ended and every other exit
    hook has run (Ray's, logging's, temporary folders'), stdout and stderr are flushed and the
    process ends with the command's exit code, skipping the interpreter's tear-down of its
    objects and modules, which writes nothing and took 0.11-0.19 s after a ``modkit run``
    (MuJoCo's models and every module freed one by one), against 0.02 s. A command that raised,
    or a stream that cannot be flushed (its reader gone), ends the usual way."""
    if "code" not in _ENDED:
        return
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            return
    os._exit(_ENDED["code"] & 0xFF)
