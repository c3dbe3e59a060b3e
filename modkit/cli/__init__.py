"""The modkit command line: ``main(argv)`` returns the exit code (``modkit.cli.commands``).

The commands are imported when ``main`` runs, inside it, so that a Ctrl-C while they load is
an interrupted command (exit 130, one line) rather than a traceback from the import."""

from __future__ import annotations

import sys

__all__ = ["Interrupted", "main"]


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``): :func:`modkit.cli.commands.main`."""
    from modkit.signals import INTERRUPTED_STARTING, signals_held

    try:
        with signals_held():  # a signal in an extension's import leaves Python to exit by it
            from modkit.cli.commands import main as run
    except KeyboardInterrupt:
        print(INTERRUPTED_STARTING, file=sys.stderr)
        return 130
    return run(argv)


def __getattr__(name: str):
    if name == "Interrupted":
        from modkit.cli.commands import Interrupted

        return Interrupted
    raise AttributeError(f"module 'modkit.cli' has no attribute {name!r}")
