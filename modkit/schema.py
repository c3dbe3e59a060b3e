"""Typed reading of YAML mappings that collects located problems.

Both the part catalogue and the design DSL read their files through a
:class:`Reader`, so every file error has the same form: location, what is
wrong, and what would be valid.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, Iterable

from .errors import Problem
from .yamlsource import SourceMap

_MISSING = object()

TYPE_NAMES = {
    "str": "a string",
    "number": "a number",
    "int": "an integer",
    "bool": "true or false",
    "vec3": "a list of 3 numbers",
    "list": "a list",
    "mapping": "a mapping",
}


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    close = difflib.get_close_matches(str(word), list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def choices_text(choices: Iterable[str]) -> str:
    return ", ".join(sorted(choices)) if choices else "(none)"


class Reader:
    """Reads fields of one file, appending every problem to ``problems``."""

    def __init__(self, source: SourceMap, problems: list[Problem]):
        self.source = source
        self.problems = problems

    def problem(self, code: str, message: str, path: tuple, subject=None, valid=(),
                at_key: bool = False) -> None:
        where = self.source.key_at(*path) if at_key else self.source.at(*path)
        self.problems.append(Problem(code, message, where, subject=subject, valid=tuple(valid)))

    def check_type(self, value: Any, kind: str, path: tuple, what: str) -> bool:
        ok = {
            "str": lambda v: isinstance(v, str),
            "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
            and math.isfinite(v),
            "int": lambda v: isinstance(v, int) and not isinstance(v, bool),
            "bool": lambda v: isinstance(v, bool),
            "vec3": lambda v: isinstance(v, list) and len(v) == 3 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in v),
            "list": lambda v: isinstance(v, list),
            "mapping": lambda v: isinstance(v, dict),
        }[kind](value)
        if not ok:
            self.problem("wrong-type", f"{what} must be {TYPE_NAMES[kind]}, not {value!r}", path)
        return ok

    def field(self, mapping: dict, path: tuple, key: str, kind: str, *, default: Any = _MISSING,
              what: str | None = None, choices: Iterable[str] | None = None) -> Any:
        """``mapping[key]`` checked against ``kind``; None (with a problem) if unusable."""
        what = what or f"'{key}'"
        if key not in mapping:
            if default is _MISSING:
                self.problem("missing-field", f"missing required field '{key}'", path)
                return None
            return default
        value = mapping[key]
        if not self.check_type(value, kind, path + (key,), what):
            return None
        if choices is not None and value not in choices:
            self.problem("invalid-choice",
                         f"{what} is '{value}'{did_you_mean(value, choices)}; valid: "
                         f"{choices_text(choices)}", path + (key,), subject=str(value),
                         valid=tuple(sorted(choices)))
            return None
        return value

    def only_keys(self, mapping: dict, path: tuple, allowed: Iterable[str], what: str) -> None:
        allowed = tuple(allowed)
        for key in mapping:
            if key not in allowed:
                self.problem("unknown-field",
                             f"{what} has no field '{key}'{did_you_mean(key, allowed)}; valid: "
                             f"{choices_text(allowed)}", path + (key,), subject=str(key),
                             valid=tuple(sorted(allowed)), at_key=True)
