"""The modkit command line: ``main(argv)`` returns the exit code (``modkit.cli.commands``).

The commands are imported when ``main`` runs, inside it, so that a Ctrl-C while they load is
an interrupted command (exit 130, one line) rather than a traceback from the import."""

from __future__ import annotations

import gc
import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["Interrupted", "end_without_tear_down", "exit_at_once", "long_lived", "main", "program"]


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``): :func:`modkit.cli.commands.main`."""
    from modkit.signals import INTERRUPTED_STARTING, signals_held

    try:
        with signals_held(), long_lived():  # a signal in an extension's import leaves Python to exit by it
            from modkit.cli.commands import main as run
    except KeyboardInterrupt:
        print(INTERRUPTED_STARTING, file=sys.stderr)
        return 130
    return run(argv)


_ENDED: dict[str, int] = {}  # the code main() returned, once it has
_PROGRAM: dict[str, bool] = {}  # {"running": True} in the modkit program's own process


@contextmanager
def long_lived() -> Iterator[None]:
    """In the modkit program's own process (not in a caller's, such as the tests'), the objects
    made in the block, the modules a command imports, are kept out of the garbage collector's
    way: it is paused while they are made, and then they are frozen (``gc.freeze``), as objects
    that live as long as the process. Collected as they came, and then traversed by every
    later full collection, they cost a ``modkit run`` 85 ms of CPU in 149 collections; kept
    out, its collections took 5 ms in 15 (objects freed by reference counting are freed as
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


def program() -> int:
    """The ``modkit`` program (its console script and ``python -m modkit``): :func:`main`, and then,
    while Python shuts down, a Ctrl-C or SIGTERM ends the process at once with 128 + the signal
    and one line (:func:`exit_at_once`): one there was raised inside an exit hook (OpenGL's
    context clean-up) and printed a traceback. Once every exit hook has run, the process ends
    without the interpreter's tear-down (:func:`end_without_tear_down`)."""
    import atexit
    import signal

    atexit.register(end_without_tear_down)  # registered first, so run last (hooks run in reverse)
    _PROGRAM["running"] = True
    code = main()
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, exit_at_once)
    _ENDED["code"] = code
    return code


def end_without_tear_down() -> None:
    """The program's last exit hook: after the command's threads have ended and every other exit
    hook has run (Ray's, logging's, temporary folders'), stdout and stderr are flushed and the
    process ends with the command's exit code, skipping the interpreter's tear-down of its
    objects and modules, which writes nothing and took 0.11-0.19 s after a ``modkit run``
    (MuJoCo's models and every module freed one by one), against 0.02 s. A command that raised,
    or a stream that cannot be flushed (its reader gone), ends the usual way."""
    import os

    if "code" not in _ENDED:
        return
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            return
    os._exit(_ENDED["code"] & 0xFF)


def exit_at_once(signum, frame) -> None:
    """A signal once the command has ended: its work is done; the process ends now (no exit hook)."""
    import os
    import signal

    name = signal.Signals(signum).name
    os.write(2, f"modkit: interrupted ({name}) as it exited, its work done\n".encode())
    os._exit(128 + signum)


def __getattr__(name: str):
    if name == "Interrupted":
        from modkit.cli.commands import Interrupted

        return Interrupted
    raise AttributeError(f"module 'modkit.cli' has no attribute {name!r}")
