"""The modkit command line: ``main(argv)`` returns the exit code (``modkit.cli.commands``)."""

from modkit.cli.commands import Interrupted, main

__all__ = ["Interrupted", "main"]
