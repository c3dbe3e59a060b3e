"""The one root error type of modkit, and the problems it carries.

Every error a user can cause carries where it happened (file, line, column),
what is wrong and what would be valid, so the CLI can print it as one line.
"""

from __future__ import annotations

from dataclasses import dataclass, field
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
        self.problems = tuple(self.problems)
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


def deduplicated(problems) -> list[Problem]:
    """One problem per (location, code): a sub-assembly used six times errs once."""
    out, seen = [], set()
    for p in problems:
        key = (str(p.location), p.code)
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out


def raise_if_errors(problems, error_type=DesignError) -> None:
    """Raise ``error_type`` with all problems when any of them is an error."""
    problems = tuple(problems)
    if any(p.is_error for p in problems):
        raise error_type(problems)
