"""The one root error type of modkit, and the problems it carries.

Every error a user can cause carries where it happened (file, line, column),
what is wrong and what would be valid, so the CLI can print it as one line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from enum import Enum


def one_line(text: str) -> str:
    """``text`` with line breaks and other unprintable characters escaped: a problem is one line."""
    return text if text.isprintable() else "".join(
        c if c.isprintable() else repr(c)[1:-1] for c in text)


@dataclass(frozen=True)
class SourceLocation:
    """A place in a source file; lines and columns count from 1."""

    file: str
    line: int | None = None
    column: int | None = None

    def __str__(self) -> str:
        parts = [one_line(self.file)]
        if self.line is not None:
            parts.append(str(self.line))
            if self.column is not None:
                parts.append(str(self.column))
        return ":".join(parts)


class Severity(str, Enum):
    """Whether a problem stops a compile (an error) or is only reported (a warning)."""

    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a design or a part file.

    ``code`` is a stable identifier (e.g. ``unknown-port``) that tests and tools
    can match on; ``subject`` names the part, port or servo at fault.
    """

    code: str
    message: str
    location: SourceLocation | None = None
    subject: str | None = None
    valid: tuple[str, ...] = ()
    severity: Severity = Severity.ERROR

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        level = "" if self.severity is Severity.ERROR else "warning: "
        return one_line(f"{where}{level}{self.message}")

    @property
    def is_error(self) -> bool:
        """True for an error, False for a warning."""
        return self.severity is Severity.ERROR


class ModkitError(Exception):
    """Root of every error modkit raises on purpose."""


@dataclass
class ProblemsFound(ModkitError):
    """One or more problems, all collected before anything was written."""

    problems: tuple[Problem, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        self.problems = tuple(deduplicated(self.problems))  # one per distinct problem
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(summarised(self.problems))

    @property
    def errors(self) -> tuple[Problem, ...]:
        """The problems that are errors, without the warnings."""
        return tuple(p for p in self.problems if p.is_error)


class DesignError(ProblemsFound):
    """A design (YAML or builder) that cannot be compiled."""


class CatalogueError(ProblemsFound):
    """A part file of the catalogue that is malformed."""


MAX_REPORTED = 15  # problems printed for one file; the rest are counted


def summarised(problems) -> list[str]:
    """One line per problem, at most MAX_REPORTED of them, then how many more there are."""
    lines = [str(p) for p in problems[:MAX_REPORTED]]
    if len(problems) > MAX_REPORTED:
        first = problems[MAX_REPORTED]
        where = f"{first.location.file}: " if first.location else ""
        lines.append(one_line(f"{where}... and {len(problems) - MAX_REPORTED} more problems"))
    return lines


# the instance path in front of a part's name inside sub-assemblies: "leg_fl." of "leg_fl.femur"
_INSTANCE_PATH = re.compile(r"\b(?:[A-Za-z][A-Za-z0-9_-]*\.)+(?=[A-Za-z])")


def _same_problem(p: Problem) -> tuple:
    """What makes two problems one: the same code and severity at the same line and column, with
    messages that differ at most in the instance paths of the parts they name (a line of a
    sub-assembly expands once per instance). Without a line, only the same message."""
    if p.location is None or p.location.line is None:
        return (str(p.location), p.code, p.severity, p.message)
    return (str(p.location), p.code, p.severity, _INSTANCE_PATH.sub("", p.message))


def deduplicated(problems) -> list[Problem]:
    """One problem per distinct problem (:func:`_same_problem`), in the order they came: a bad
    line of a sub-assembly used four times is reported once, and says so. Two different
    mistakes on one line (two unknown ports of one connection) stay two."""
    first: dict[tuple, Problem] = {}
    count: dict[tuple, int] = {}
    for p in problems:
        key = _same_problem(p)
        first.setdefault(key, p)
        count[key] = count.get(key, 0) + 1
    out = []
    for key, p in first.items():
        if count[key] > 1 and p.location is not None and p.location.line is not None:
            p = replace(p, message=_merged(p.message, count[key]))
        out.append(p)
    return out


def _merged(message: str, uses: int) -> str:
    """``message`` of a problem that stands for ``uses`` identical ones; unchanged when the
    copies were identical to the letter (no sub-assembly involved)."""
    if _INSTANCE_PATH.search(message) is None:
        return message
    return f"{message} (reported once for the {uses} uses of this line by sub-assembly instances)"


def raise_if_errors(problems, error_type=DesignError) -> None:
    """Raise ``error_type`` with all problems when any of them is an error."""
    problems = tuple(problems)
    if any(p.is_error for p in problems):
        raise error_type(problems)
