"""Design families: ``parameters:``, ``${...}`` and ``repeat:``, resolved into one member.

A design may declare parameters and use them wherever a value goes::

    name: ring_${legs}
    parameters:
      legs: {type: int, default: 6, values: [4, 6, 8], description: legs round the body}
      leg: {type: string, default: leg, values: [leg, leg_long]}
      splay: {type: int, default: 180, range: [0, 270]}
    root: body
    parts:
      body: spine_round
    repeat:
      - for: i
        count: ${legs}
        parts:
          leg_${i}: ${leg}
        connections:
          - from: body.p${i}
            to: leg_${i}.mount
            turn: ${splay}

A parameter is ``{type: int|float|string, default: V}`` with at most one of ``values: [..]``
(the valid values) and ``range: [low, high]`` (numbers only, both ends valid), and optionally
``description:``. With neither, any value of its type is valid. Names are
:data:`~modkit.io.schema.NAME_RULE` without '-' (it would read as a minus) and not Python's
keywords. Settings from outside (``--set legs=8``, :func:`resolve_settings`) are converted by
each parameter's type and checked; the others take their defaults.

``${...}`` (:mod:`modkit.design.expressions`) is substituted in every string of the design,
keys included, except ``parameters``, ``description`` and ``modkit``, which are kept as written.
A ``repeat:`` list, at the top level or in an assembly, holds blocks ``{for: i, count: N,
parts: .., connections: .., servos: ..}``: each is written ``count`` times into the enclosing
``parts``, ``connections`` and ``servos``, after their own entries, with ``i`` = 0 .. count-1
for the ``${}`` inside; a repeat inside a repeat is refused. :mod:`modkit.design.expansion`
writes them out; everything keeps the place where it was written, so a later problem with a
substituted value points at its ``${}``. :func:`member` is the whole resolution, which
:func:`modkit.design.dsl.parse_design` runs before it reads the design.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Any, cast

from modkit.design.expansion import has_family_syntax, written_out
from modkit.design.expressions import Value, index_name_error
from modkit.errors import DesignError, Problem, SourceLocation
from modkit.io.schema import Reader, choices_text, did_you_mean, excerpt, quote
from modkit.io.yamlsource import SourceMap

PARAMETER_KEYS = ("type", "default", "values", "range", "description")
MAX_SETTING = 1000  # characters of a value given from outside


class ParameterKind(str, Enum):
    """What values a parameter takes."""

    INT = "int"
    FLOAT = "float"
    STRING = "string"


KIND_TEXT = {ParameterKind.INT: "an integer", ParameterKind.FLOAT: "a number",
             ParameterKind.STRING: "a string"}


@dataclass(frozen=True)
class Parameter:
    """A parameter a design declares: its name, kind, default, and its valid values, either a
    list (``values``) or a closed range (``low`` to ``high``), else any value of its kind."""

    name: str
    kind: ParameterKind
    default: Value
    values: tuple[Value, ...] | None = None
    low: int | float | None = None
    high: int | float | None = None
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    @property
    def valid(self) -> str:
        """The valid values, for a message: ``one of 4, 6, 8``, ``an integer from 2 to 8``."""
        if self.values is not None:
            return f"one of {_listed(self.values)}"
        if self.low is not None:
            return f"{KIND_TEXT[self.kind]} from {_text(self.low)} to {_text(self.high)}"
        return f"any {KIND_TEXT[self.kind].split(' ')[1]}"

    def why_not(self, value: Any) -> str | None:
        """Why ``value`` is not a value of this parameter (a clause for a message), or None."""
        if of_kind(value, self.kind) is None:
            restricted = "" if self.values is None and self.low is None else f" ({self.valid})"
            return f"must be {KIND_TEXT[self.kind]}{restricted}"
        if self.values is not None and value not in self.values:
            return f"is not one of its values: {_listed(self.values)}"
        if self.low is not None and self.high is not None and not self.low <= value <= self.high:
            return f"is outside its range, {_text(self.low)} to {_text(self.high)}"
        return None

    def read(self, text: str) -> Value:
        """The value written ``text`` (as on a command line), converted to this parameter's kind
        and checked; ValueError with the reason when it is not one of its values."""
        if len(text) > MAX_SETTING:
            raise ValueError(f"has {len(text)} characters; at most {MAX_SETTING} are allowed")
        value: Any = text
        if self.kind is ParameterKind.INT:
            value = int(text) if re.fullmatch(r"\s*[+-]?[0-9]{1,16}\s*", text) else text
        elif self.kind is ParameterKind.FLOAT:
            try:
                value = float(text)
            except ValueError:
                pass
        why = self.why_not(value)
        if why is not None:
            raise ValueError(why)
        return of_kind(value, self.kind)  # type: ignore[return-value]  # checked just above


def _listed(values: tuple[Value, ...]) -> str:
    """Valid values for a message, numbers in numeric order (as choices_text lists them)."""
    return choices_text(cast(tuple[str, ...], values))


def _text(value: Any) -> str:
    return quote(value) if not isinstance(value, str) else value


def of_kind(value: Any, kind: ParameterKind) -> Value | None:
    """``value`` as a value of ``kind`` (an int of a float parameter made a float), or None when
    it is not one (booleans are not numbers; numbers are finite)."""
    if isinstance(value, bool):
        return None
    if kind is ParameterKind.STRING:
        return value if isinstance(value, str) else None
    if kind is ParameterKind.INT:
        return value if isinstance(value, int) else None
    if not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:  # an integer beyond every float
        return None
    return number if math.isfinite(number) else None


# ------------------------------------------------------------------ declarations


def read_parameters(data: Any, r: Reader) -> dict[str, Parameter]:
    """The parameters declared under ``parameters:`` of a design's top-level mapping ``data``,
    by name in the order written ({} when there is none); every problem recorded with ``r``."""
    raw = r.field(data, (), "parameters", "mapping", default={}) if isinstance(data, dict) else {}
    out: dict[str, Parameter] = {}
    for name, spec in (raw or {}).items():
        path = ("parameters", name)
        why = index_name_error(name, "parameter name")
        if why is not None:
            r.problem("bad-name", why, path, subject=quote(name), at_key=True)
            continue
        if not r.check_type(spec, "mapping", path, f"parameter '{name}'"):
            continue
        r.only_keys(spec, path, PARAMETER_KEYS, f"parameter '{name}'")
        parameter = _parameter(r, name, spec, path)
        if parameter is not None:
            out[name] = parameter
    return out


def _parameter(r: Reader, name: str, spec: dict, path: tuple) -> Parameter | None:
    """One declaration, checked: its type, valid values and default."""
    kind_text = r.field(spec, path, "type", "str", choices=[k.value for k in ParameterKind],
                        what=f"the type of parameter '{name}'")
    description = r.field(spec, path, "description", "str", default="")
    if "default" not in spec:
        r.problem("missing-field", f"parameter '{name}' needs a 'default' (the value it takes when "
                  "it is not set)", path)
    if kind_text is None or "default" not in spec:
        return None
    kind = ParameterKind(kind_text)
    if "values" in spec and "range" in spec:
        r.problem("bad-parameter", f"parameter '{name}' gives both 'values' and 'range': give one "
                  "(the valid values, or the lowest and highest)", path + ("range",), at_key=True)
        return None
    values, low, high = None, None, None
    if "values" in spec:
        values = _values(r, name, kind, spec["values"], path + ("values",))
        if values is None:
            return None
    elif "range" in spec:
        bounds = _range(r, name, kind, spec["range"], path + ("range",))
        if bounds is None:
            return None
        low, high = bounds
    parameter = Parameter(name, kind, spec["default"], values, low, high, description or "",
                          r.source.key_at(*path))
    why = parameter.why_not(spec["default"])
    if why is not None:
        r.problem("invalid-default", f"the default of parameter '{name}', {quote(spec['default'])}, "
                  f"{why}", path + ("default",), subject=name)
        return None
    return replace(parameter, default=of_kind(spec["default"], kind))  # type: ignore[arg-type]


def _values(r: Reader, name: str, kind: ParameterKind, raw: Any, path: tuple) -> tuple | None:
    """The list of valid values, each of ``kind``."""
    if not isinstance(raw, list) or not raw:
        r.problem("bad-parameter", f"'values' of parameter '{name}' must be a non-empty list of "
                  f"the valid values, not {quote(raw)}", path)
        return None
    bad = [i for i, v in enumerate(raw) if of_kind(v, kind) is None]
    for i in bad:
        r.problem("wrong-type", f"value {i + 1} of parameter '{name}' must be {KIND_TEXT[kind]} "
                  f"(its type is {kind.value}), not {quote(raw[i])}", path + (i,))
    return None if bad else tuple(of_kind(v, kind) for v in raw)


def _range(r: Reader, name: str, kind: ParameterKind, raw: Any, path: tuple) -> tuple | None:
    """(low, high) of a numeric parameter, low <= high, each of ``kind``."""
    if kind is ParameterKind.STRING:
        r.problem("bad-parameter", f"parameter '{name}' is a string: give its valid values "
                  "('values: [..]'), not a 'range'", path, at_key=True)
        return None
    if not isinstance(raw, list) or len(raw) != 2 or any(of_kind(v, kind) is None for v in raw):
        r.problem("bad-parameter", f"'range' of parameter '{name}' must be [low, high], two "
                  f"{'integers' if kind is ParameterKind.INT else 'numbers'}, not {quote(raw)}", path)
        return None
    low, high = (of_kind(v, kind) for v in raw)
    if low > high:  # type: ignore[operator]  # numbers, checked above
        r.problem("bad-parameter", f"'range' of parameter '{name}' goes from {quote(low)} down to "
                  f"{quote(high)}: write the lowest first", path)
        return None
    return low, high


# ------------------------------------------------------------------ settings


def settings_from_arguments(arguments: Sequence[str]) -> dict[str, str]:
    """``--set NAME=VALUE`` arguments (each as typed: ``legs=6``) as settings, name -> text;
    DesignError, located at the argument, for one without '=' or a name set twice."""
    settings: dict[str, str] = {}
    given: dict[str, str] = {}
    problems = []
    for argument in arguments:
        name, equals, text = argument.partition("=")
        where = command_line(argument)
        if not equals or not name.strip():
            problems.append(Problem("bad-setting", f"expected NAME=VALUE, as in --set legs=6, not "
                                    f"{quote(argument)}", where, subject=excerpt(argument)))
        elif name.strip() in settings:
            problems.append(Problem("bad-setting", f"parameter {quote(name.strip())} is set twice "
                                    f"(first --set {excerpt(given[name.strip()], 60)}): set it once",
                                    where, subject=excerpt(name)))
        else:
            settings[name.strip()] = text
            given[name.strip()] = argument
    if problems:
        raise DesignError(tuple(problems))
    return settings


def command_line(argument: str) -> SourceLocation:
    """The location of a ``--set`` argument in messages: the option as typed, shortened (quoted
    when it is blank)."""
    return SourceLocation(f"--set {excerpt(argument) if argument.strip() else repr(argument)}")


def resolve_settings(parameters: Mapping[str, Parameter], settings: Mapping[str, str] | None,
                     file: str) -> tuple[dict[str, Value], list[Problem]]:
    """Each parameter's value: its setting (text as typed on a command line, converted by its
    kind; a value not a string is read as written) or else its default; with a problem, located
    on the command line, for each setting of no parameter or not one of its parameter's values."""
    values: dict[str, Value] = {name: p.default for name, p in parameters.items()}
    problems = []
    for name, raw in (settings or {}).items():
        text = raw if isinstance(raw, str) else str(raw)
        where = command_line(f"{name}={text}")
        if name not in parameters:
            known = (f"its parameters: {choices_text(parameters)}" if parameters else
                     "it declares none (a design's 'parameters:' mapping)")
            problems.append(Problem("unknown-parameter", f"{excerpt(file, 80)} has no parameter "
                                    f"{quote(name)}{did_you_mean(name, parameters)}; {known}",
                                    where, subject=excerpt(name), valid=tuple(parameters)))
            continue
        try:
            values[name] = parameters[name].read(text)
        except ValueError as exc:
            valid = tuple(map(str, parameters[name].values or ()))
            problems.append(Problem("invalid-setting", f"{quote(text)} for parameter '{name}' {exc}",
                                    where, subject=name, valid=valid))
    return values, problems


# ------------------------------------------------------------------ resolution


@dataclass(frozen=True)
class Member:
    """A design file's data once its parameters are resolved and its ``${}`` and repeats
    written out: the data and where each value of it was written (``source``), the values of
    its parameters (None when it declares none), and notes by (line, column) of what a
    substituted value was written as, for messages about it."""

    data: Any
    source: SourceMap
    parameters: tuple[tuple[str, Value], ...] | None
    notes: dict = field(default_factory=dict)

    def annotated(self, problems: Sequence[Problem]) -> list[Problem]:
        """``problems`` with the note of the substituted value each is located at, if any."""
        out = []
        for p in problems:
            where = p.location
            note = self.notes.get((where.line, where.column)) if where is not None and \
                where.file == self.source.file else None
            out.append(replace(p, message=f"{p.message} ({note})") if note else p)
        return out


def member(data: Any, source: SourceMap, settings: Mapping[str, str] | None,
           problems: list[Problem]) -> Member | None:
    """The member of the family in ``data`` (a design file's, located by ``source``) that
    ``settings`` pick, or None with every problem recorded in ``problems``. A design that
    declares no parameters and has no ``${}`` and no repeat is returned as it is."""
    r = Reader(source, problems)
    before = len(problems)
    parameters = read_parameters(data, r) if isinstance(data, dict) and "parameters" in data else {}
    if len(problems) > before:  # a setting of a parameter declared wrong would seem unknown
        return None
    values, unknown = resolve_settings(parameters, settings, source.file)
    problems.extend(unknown)
    if len(problems) > before:
        return None
    recorded = tuple(values.items()) if parameters else None
    if not isinstance(data, dict) or not has_family_syntax(data):
        return Member(data, source, recorded)
    written = written_out(data, source, values, problems)
    if written is None:
        return None
    return Member(written.data, written.source, recorded, written.notes)
