"""What the command line prints, and where: :class:`Console` by verbosity, one JSON document
on stdout under ``--json``, and what happens when stdout cannot be written."""

from __future__ import annotations

import json
import os
import sys

from modkit.errors import ModkitError


class Console:
    """What the command line prints, by verbosity: -1 (``--quiet``) errors only, 0 the results,
    1 or more (``-v``) the details too. With ``--json`` (``document_mode``) stdout carries one
    JSON document and nothing else (:meth:`document`); the lines for people go to stderr."""

    def __init__(self, verbosity: int, document_mode: bool = False):
        self.verbosity = verbosity
        self.document_mode = document_mode
        self.documents = 0  # JSON documents printed on stdout
        self.errors: list[str] = []  # what error() printed, for the document of a failure

    def _text(self, text: str) -> None:
        write_line(text, sys.stderr if self.document_mode else sys.stdout)

    def info(self, text: str = "") -> None:
        """Print ``text`` for people unless ``--quiet`` was given (stdout; stderr under ``--json``)."""
        if self.verbosity >= 0:
            self._text(text)

    def detail(self, text: str) -> None:
        """Print ``text`` for people only with ``-v`` (stdout; stderr under ``--json``)."""
        if self.verbosity > 0:
            self._text(text)

    def document(self, doc, indent: int = 2) -> None:
        """Print ``doc`` as the command's one JSON document on stdout (``--json``; ``--quiet``
        does not silence it). A second document in one command is a bug."""
        if self.documents:
            raise RuntimeError("a command printed a second JSON document")
        self.documents += 1
        write_line(json.dumps(doc, indent=indent), sys.stdout)

    def warning(self, text: str) -> None:
        """Print ``text`` to stderr unless ``--quiet`` was given: something for people to know that
        is not an error (a document of a failure does not list it)."""
        if self.verbosity >= 0:
            print(text, file=sys.stderr)

    def error(self, text: str) -> None:
        """Print ``text`` to stderr, whatever the verbosity."""
        self.errors.append(text)
        print(text, file=sys.stderr)

    def failed(self, command: str, code: int) -> int:
        """Under ``--json``, a command that ends with ``code`` before printing its document prints
        one saying so (its exit code and error lines), so that stdout is always one document."""
        if self.document_mode and self.documents == 0 and code != 0:
            self.document({"command": command, "exit": code, "errors": self.errors})
        return code


class StreamError(ModkitError):
    """stdout or stderr could not be written (a full disk, a closed file): its name and why."""

    def __init__(self, name: str, exc: OSError):
        super().__init__(f"{name}: {exc.strerror or exc}; modkit's output could not be written there")


def write_line(text: str, stream) -> None:
    """``text`` and a line break on ``stream``; :class:`StreamError` if it cannot be written (a
    reader that went away is a BrokenPipeError, which :func:`main` handles)."""
    try:
        print(text, file=stream)
    except BrokenPipeError:
        raise
    except OSError as exc:
        if stream is sys.stdout:
            drop_stdout()  # what is buffered would fail again at the end
        raise StreamError("stdout" if stream is sys.stdout else "stderr", exc) from None




def drop_stdout() -> None:
    """Point stdout at the null device: what is still buffered goes nowhere, and the flush at
    exit raises no second error."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):
        pass
