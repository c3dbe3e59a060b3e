"""Bounded, safe reading of the files a user hands to modkit.

:func:`read_text` reads a design, a part file or a coefficient file as UTF-8
text and refuses, with one located :class:`UserFileError`, anything that would
otherwise hang, exhaust memory or end in a traceback: a FIFO (opened without
blocking), a device, a directory or a socket; a file larger than a limit;
bytes that are not UTF-8; a NUL byte. :func:`read_json` adds a nesting limit
checked before parsing, a located syntax error, and no ``NaN``, ``Infinity``
or number too large for a float (``1e999``).
"""

from __future__ import annotations

import errno
import json
import math
import os
import re
import stat
from typing import Any

from modkit.errors import ModkitError, Problem, SourceLocation

MAX_YAML_BYTES = 1_000_000
MAX_JSON_BYTES = 8_000_000

_UTF8_BOM = b"\xef\xbb\xbf"
_UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")
_CHUNK = 1 << 16


class UserFileError(ModkitError):
    """A user's file that cannot be read as text; ``problem`` says where and why."""

    def __init__(self, problem: Problem):
        super().__init__(str(problem))
        self.problem = problem

    def __str__(self) -> str:
        return str(self.problem)


def read_text(path, what: str, max_bytes: int) -> str:
    """The UTF-8 text of the regular file ``path`` (a leading BOM dropped).

    ``what`` names the file for messages, e.g. ``"a design"``; at most
    ``max_bytes`` bytes are read.
    """
    file = os.fspath(path)
    data = _read_bytes(file, what, max_bytes)
    if data.startswith(_UTF8_BOM):
        data = data[len(_UTF8_BOM):]
    elif data.startswith(_UTF16_BOMS):
        raise _error("not-utf8", file, "this is UTF-16 text, not UTF-8; save the file as UTF-8",
                     1, 1)
    nul = data.find(b"\0")
    if nul >= 0:
        raise _error("binary-file", file, f"a NUL byte: this is a binary file, not {what}",
                     *_line_col(data, nul))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _error("not-utf8", file, f"not UTF-8 text (byte 0x{data[exc.start]:02x}); "
                     "save the file as UTF-8", *_line_col(data, exc.start)) from None


def read_json(path, what: str, max_bytes: int = MAX_JSON_BYTES, max_depth: int = 64) -> Any:
    """The JSON document in ``path``: nested at most ``max_depth`` deep, numbers finite."""
    file = os.fspath(path)
    text = read_text(file, what, max_bytes)
    _check_depth(text, file, what, max_depth)
    try:
        return json.loads(text, parse_constant=_refuse, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise _error("json-syntax", file, f"JSON syntax error: {exc.msg}",
                     exc.lineno, exc.colno) from None
    except _NotFinite as exc:
        literal = exc.args[0]
        at = _find_outside_strings(text, r"(?<![\w.+-])" + re.escape(literal) + r"(?![\w.+-])")
        line, col = _text_line_col(text, at) if at is not None else (None, None)
        raise _error("json-not-finite", file, f"'{literal}' is not a finite number; "
                     f"{what} must hold finite numbers", line, col) from None
    except ValueError:  # an integer with more digits than Python converts (its advice is not ours)
        raise _error("json-syntax", file, "a number has too many digits; the JSON must hold "
                     "ordinary numbers") from None


class _NotFinite(Exception):
    pass


def _refuse(literal: str):
    raise _NotFinite(literal)


def _finite_float(literal: str) -> float:
    value = float(literal)
    if not math.isfinite(value):  # e.g. 1e999
        raise _NotFinite(literal)
    return value


# a JSON string, possibly unterminated (its brackets are not nesting)
_STRING = r'"[^"\\]*(?:\\.[^"\\]*)*"?'
_BRACKET_OR_STRING = re.compile(_STRING + r"|[\[\]{}]", re.DOTALL)


def _check_depth(text: str, file: str, what: str, max_depth: int) -> None:
    """Refuse brackets nested deeper than ``max_depth``, before ``json`` recurses into them."""
    depth = 0
    for m in _BRACKET_OR_STRING.finditer(text):
        token = m.group()
        if token in ("[", "{"):
            depth += 1
            if depth > max_depth:
                raise _error("json-too-deep", file, f"the values nest more than {max_depth} "
                             f"levels deep; {what} may nest at most {max_depth}",
                             *_text_line_col(text, m.start()))
        elif token in ("]", "}"):
            depth -= 1


def _find_outside_strings(text: str, pattern: str) -> int | None:
    """Offset of the first match of ``pattern`` outside JSON strings."""
    for m in re.finditer(_STRING + "|" + pattern, text, re.DOTALL):
        if not m.group().startswith('"'):
            return m.start()
    return None


def _read_bytes(file: str, what: str, max_bytes: int) -> bytes:
    try:
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        if exc.errno == errno.ENXIO and _is_socket(file):
            raise _not_regular(file, what, "a socket") from None
        raise _unreadable(file, what, exc) from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise _not_regular(file, what, _kind(info.st_mode))
        if info.st_size > max_bytes:
            raise _too_large(file, what, info.st_size, max_bytes)
        chunks, size = [], 0
        while size <= max_bytes:
            chunk = os.read(fd, min(_CHUNK, max_bytes + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > max_bytes:  # it grew while we read it
            raise _too_large(file, what, None, max_bytes)
        return b"".join(chunks)
    except OSError as exc:
        raise _unreadable(file, what, exc) from None
    finally:
        os.close(fd)


def _is_socket(file: str) -> bool:
    try:
        return stat.S_ISSOCK(os.stat(file).st_mode)
    except OSError:
        return False


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISDIR, "a directory"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a plain file"


def _not_regular(file: str, what: str, kind: str) -> UserFileError:
    return _error("not-regular-file", file, f"not a regular file ({kind}); {what} must be "
                  "a regular file")


def _unreadable(file: str, what: str, exc: OSError) -> UserFileError:
    return _error("unreadable", file, f"cannot read {what}: {exc.strerror or exc}")


def _too_large(file: str, what: str, size: int | None, max_bytes: int) -> UserFileError:
    limit = _size(max_bytes)
    actual = _size(size) if size is not None else None
    if actual == limit:
        actual, limit = f"{size:,} bytes", f"{max_bytes:,} bytes"
    is_ = f"is {actual}" if actual else f"is more than {limit}"
    return _error("too-large", file, f"file {is_}; {what} may be at most {limit}")


def _size(n: int) -> str:
    for unit, scale in (("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.1f}".removesuffix(".0") + f" {unit}"
    return f"{n} bytes"


def _line_col(data: bytes, offset: int) -> tuple[int, int]:
    """1-based line and column (in characters) of byte ``offset``."""
    line_start = data.rfind(b"\n", 0, offset) + 1
    column = len(data[line_start:offset].decode("utf-8", errors="replace")) + 1
    return data.count(b"\n", 0, offset) + 1, column


def _text_line_col(text: str, offset: int) -> tuple[int, int]:
    return text.count("\n", 0, offset) + 1, offset - text.rfind("\n", 0, offset)


def _error(code: str, file: str, message: str, line: int | None = None,
           column: int | None = None) -> UserFileError:
    return UserFileError(Problem(code, message, SourceLocation(file, line, column)))
