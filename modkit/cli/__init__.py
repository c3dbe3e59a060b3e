"""The modkit command line: ``main(argv)`` returns the exit code (``modkit.cli.commands``).

The commands are imported when ``main`` runs, inside it, so that a Ctrl-C while they load is
an interrupted command (exit 130, one line) rather than a traceback from the import."""

from __future__ import annotations

import sys

from modkit.cli.process import end_without_tear_down, ended, long_lived, started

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


def program() -> int:
    """The ``modkit`` program (its console script and ``python -m modkit``): :func:`main`, and then,
    while Python shuts down, a Ctrl-C or SIGTERM ends the process at once with 128 + the signal
    and one line (:func:`exit_at_once`): one there was raised inside an exit hook (OpenGL's
    context clean-up) and printed a traceback. Once every exit hook has run, the process ends
    without the interpreter's tear-down (:func:`end_without_tear_down`)."""
    import atexit
    import signal

    atexit.register(end_without_tear_down)  # registered first, so run last (hooks run in reverse)
    started()
    code = main()
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, exit_at_once)
    ended(code)
    return code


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
