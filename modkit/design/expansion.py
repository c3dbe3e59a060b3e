"""A design family's data written out: every ``${...}`` substituted, every ``repeat`` expanded.

:func:`written_out` walks a design file's data (at most :data:`~modkit.io.yamlsource.MAX_DEPTH`
levels deep) and makes a new copy with the values of the parameters and repeat indices written
in, and a :class:`~modkit.io.yamlsource.SourceMap` that gives each new value the place where it
was written: a part ``leg_3`` made by a repeat is located at the ``leg_${i}`` that made it, so
every later check points there. ``parameters``, ``description`` and ``modkit`` are kept as
written (:data:`VERBATIM`).

A repeat block ``{for: i, count: N, parts: .., connections: .., servos: ..}`` is written ``count``
times into the enclosing mapping's ``parts``, ``connections`` and ``servos``, after their own
entries. A count is at most :data:`~modkit.design.graph.MAX_PARTS`, and the copy at most
:data:`~modkit.io.yamlsource.MAX_VALUES` values (what a design file may hold), checked before
each block is copied; a repeat inside a repeat is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from modkit.design.expressions import (
    OPEN,
    ExpressionError,
    Value,
    has_template,
    index_name_error,
    names_in,
    substitute,
)
from modkit.design.graph import MAX_PARTS
from modkit.errors import Problem, SourceLocation
from modkit.io.schema import Reader, excerpt, quote
from modkit.io.yamlsource import MAX_VALUES, SourceMap

REPEAT_KEYS = ("for", "count", "parts", "connections", "servos")
VERBATIM = ("parameters", "description", "modkit")  # top-level keys kept as written


@dataclass(frozen=True)
class WrittenOut:
    """A design's data written out, where each of its values was written (``source``), and
    notes by (line, column) of what a substituted value was written as, for messages."""

    data: Any
    source: SourceMap
    notes: dict = field(default_factory=dict)


def written_out(data: dict, source: SourceMap, parameters: dict[str, Value],
                problems: list[Problem]) -> WrittenOut | None:
    """``data`` (a design file's top-level mapping, located by ``source``) with ``parameters``'
    values written in and its repeats expanded, or None with every problem recorded."""
    before = len(problems)
    expander = _Expander(source, Reader(source, problems), parameters)
    try:
        expanded = expander.design(data)
    except _TooLarge as exc:
        problems.append(Problem("too-large", exc.what, exc.location))
        return None
    if len(problems) > before:
        return None
    return WrittenOut(expanded, SourceMap(source.file, expander.marks, expander.key_marks),
                      expander.notes)


def has_family_syntax(data: dict) -> bool:
    """Whether ``data`` has a repeat (at the top level or in an assembly) or a ``${`` in any of
    its keys or strings outside :data:`VERBATIM` (one look at each value, aliases included)."""
    assemblies = data.get("assemblies")
    if "repeat" in data or (isinstance(assemblies, dict) and any(
            isinstance(a, dict) and "repeat" in a for a in assemblies.values())):
        return True
    stack = [v for k, v in data.items() if k not in VERBATIM] + list(data)
    while stack:
        value = stack.pop()
        if isinstance(value, dict):
            stack.extend(value.values())
            stack.extend(value)
        elif isinstance(value, list):
            stack.extend(value)
        elif has_template(value):
            return True
    return False


MAX_EVALUATIONS = 200_000  # ${} a design's expansion may evaluate in all (aliases count each time)


class _TooLarge(Exception):
    """The expansion passed MAX_VALUES values, or MAX_EVALUATIONS ${}."""

    def __init__(self, location: SourceLocation,
                 what: str = f"the repeats expand the design to more than {MAX_VALUES:,} values"):
        super().__init__(f"{location}: {what}")
        self.location, self.what = location, what


_FAILED = object()  # a key whose ${} could not be evaluated


class _Expander:
    """Writes a design's data out with every ``${}`` substituted and every repeat expanded,
    mapping each new path to where its value (and key) was written."""

    def __init__(self, source: SourceMap, r: Reader, parameters: dict[str, Value]):
        self.source, self.r, self.parameters = source, r, parameters
        self.marks: dict = {}
        self.key_marks: dict = {}
        self.notes: dict = {}
        self.counts: dict[str, int] = {}  # repeat index -> count, while in its block
        self.size = 0
        self.evaluations = 0  # ${} evaluated so far

    # -- places

    def _place(self, old: tuple, new: tuple) -> None:
        """The value at ``new`` was written at ``old`` (and so was its key, if it has one)."""
        self.size += 1
        if self.size > MAX_VALUES:
            raise _TooLarge(self.source.at(*old))
        where = self.source.at(*old)
        self.marks[new] = (where.line, where.column)
        if self.source.key_marks and old in self.source.key_marks:
            self.key_marks[new] = self.source.key_marks[old]

    def _verbatim(self, key: str) -> None:
        """The places of a top-level value kept as written."""
        for path, mark in self.source.marks.items():
            if path[:1] == (key,):
                self.marks[path] = mark
        for path, mark in (self.source.key_marks or {}).items():
            if path[:1] == (key,):
                self.key_marks[path] = mark

    # -- substitution

    def _substituted(self, text: str, names: dict[str, Value], where: SourceLocation) -> Any:
        """``text`` with its ``${}`` evaluated, or _FAILED with the problem recorded at ``where``."""
        self.evaluations += text.count(OPEN)
        if self.evaluations > MAX_EVALUATIONS:
            raise _TooLarge(where, f"the design's ${{}} are more than {MAX_EVALUATIONS:,} to evaluate "
                            "(anchors and repeats count each time they are written out)")
        try:
            value = substitute(text, names)
        except ExpressionError as exc:
            self.r.problems.append(Problem(exc.code, exc.message, where, subject=excerpt(text)))
            return _FAILED
        key = (where.line, where.column)
        if key not in self.notes:
            self.notes[key] = self._note(text, value)
        return value

    def _note(self, text: str, value: Value) -> str:
        """What a substituted value was written as, and the values it was made of (a number
        made of parameters alone, too: a float that a message would show rounded)."""
        used = []
        names = names_in(text)
        for name in names[:6]:
            if name in self.counts:
                count = self.counts[name]
                used.append(f"{name}={'0..' if count > 1 else ''}{count - 1}")
            elif name in self.parameters:
                used.append(f"{name}={excerpt(_shown(self.parameters[name]), 30)}")
        made = f" = {value!r}" if isinstance(value, float) and not set(names) & set(self.counts) else ""
        return f"from {quote(text)}{made}" + (f" with {', '.join(used)}" if used else "")

    def _key(self, key: Any, old: tuple, names: dict[str, Value]) -> Any:
        """A mapping's key with its ``${}`` evaluated (located at the key), or _FAILED."""
        if not has_template(key):
            return key
        return self._substituted(key, names, self.source.key_at(*old))

    # -- the design's structure

    def design(self, data: dict) -> dict:
        """The whole design: the top level may repeat, its assemblies may too."""
        for key in VERBATIM:
            if key in data:
                self._verbatim(key)
        return self._mapping(data, (), (), self.parameters, top=True)

    def _mapping(self, m: dict, old: tuple, new: tuple, names: dict[str, Value], *,
                 top: bool = False, body: bool = False, bodies: bool = False) -> dict:
        """A mapping written out; ``top`` for the design's own, ``body`` for one that may have a
        ``repeat`` (the design's own or an assembly's), ``bodies`` for one whose mappings each
        are such a body (``assemblies``)."""
        self._place(old, new)
        out: dict = {}
        for key, value in m.items():
            if (top or body) and key == "repeat":
                continue
            if top and key in VERBATIM:
                out[key] = value
                continue
            written = self._key(key, old + (key,), names)
            if written is _FAILED:
                continue
            if written in out:
                self._twice(written, old + (key,), new + (written,))
                continue
            if top and key == "assemblies" and isinstance(value, dict):
                out[written] = self._mapping(value, old + (key,), new + (written,), names, bodies=True)
            elif bodies and isinstance(value, dict):
                out[written] = self._mapping(value, old + (key,), new + (written,), names, body=True)
            else:
                out[written] = self._value(value, old + (key,), new + (written,), names)
        if (top or body) and "repeat" in m:
            self._repeats(m["repeat"], old + ("repeat",), out, new, names)
        return out

    def _value(self, value: Any, old: tuple, new: tuple, names: dict[str, Value]) -> Any:
        """Any value below the top level, written out (depth at most yamlsource's MAX_DEPTH)."""
        if isinstance(value, dict):
            return self._mapping(value, old, new, names)
        if isinstance(value, list):
            self._place(old, new)
            return [self._value(v, old + (i,), new + (i,), names) for i, v in enumerate(value)]
        self._place(old, new)
        if has_template(value):
            written = self._substituted(value, names, self.source.at(*old))
            return value if written is _FAILED else written
        return value

    def _twice(self, key: Any, old: tuple, new: tuple) -> None:
        """A key that two entries of one mapping come to once substituted."""
        first = self.key_marks.get(new)
        here = self.source.key_at(*old)
        if first == (here.line, here.column):
            at = ": two copies of its repeat make it (give each its own, with the index: name_${i})"
        else:
            at = f" (first at line {first[0]}, column {first[1]})" if first else ""
        self.r.problems.append(Problem(
            "duplicate-key", f"key {quote(key)} appears twice in this mapping once its ${{}} are "
            f"substituted{at}", here, subject=excerpt(key)))

    # -- repeats

    def _repeats(self, raw: Any, old: tuple, out: dict, new: tuple, names: dict[str, Value]) -> None:
        """Each block of a ``repeat`` list, written ``count`` times into ``out``."""
        if not isinstance(raw, list):
            self.r.problem("wrong-type", "'repeat' must be a list of blocks, each {for: NAME, count: N, "
                           f"parts: .., connections: .., servos: ..}}, not {quote(raw)}", old)
            return
        for j, block in enumerate(raw):
            self._block(block, old + (j,), out, new, names)

    def _block(self, block: Any, old: tuple, out: dict, new: tuple, names: dict[str, Value]) -> None:
        """One repeat block, checked and written out ``count`` times."""
        r = self.r
        before = len(r.problems)
        if not r.check_type(block, "mapping", old, "a repeat block"):
            return
        if "repeat" in block:
            r.problem("repeat-in-repeat", "a repeat inside a repeat is not supported: write the inner "
                      "one as its own block, or repeat a sub-assembly that repeats", old + ("repeat",),
                      at_key=True)
        r.only_keys({k: v for k, v in block.items() if k != "repeat"}, old, REPEAT_KEYS, "a repeat block")
        index = block.get("for")
        why = index_name_error(index, "the repeat index ('for')") if "for" in block else \
            "a repeat block needs 'for', the name of its index (for: i)"
        if why is None and index in names:
            why = (f"the repeat index {quote(index)} is already "
                   f"{'a parameter' if index in self.parameters else 'an index'}: choose another name")
        if why is not None:
            r.problem("bad-repeat", why, old + ("for",) if "for" in block else old)
        count = self._count(block, old, names)
        contents = {key: block.get(key) for key in ("parts", "connections", "servos") if key in block}
        for key, value in contents.items():
            r.check_type(value, "list" if key == "connections" else "mapping", old + (key,),
                         f"'{key}' of a repeat block")
        if why is not None or count is None or len(r.problems) > before:
            return
        size = sum(_size(v) for v in contents.values())
        if self.size + count * size > MAX_VALUES:
            raise _TooLarge(self.source.at(*old, "count"))
        self.counts[index] = count
        try:
            for i in range(count):
                inner = {**names, index: i}
                for key, value in contents.items():
                    self._copy(key, value, old + (key,), out, new, inner)
        finally:
            del self.counts[index]

    def _count(self, block: dict, old: tuple, names: dict[str, Value]) -> int | None:
        """How many times a block is written: a non-negative integer, at most MAX_PARTS."""
        if "count" not in block:
            self.r.problem("bad-repeat", "a repeat block needs 'count', how many times it is written "
                           "(count: 6, or count: ${legs})", old)
            return None
        raw = block["count"]
        where = self.source.at(*old, "count")
        value = self._substituted(raw, names, where) if has_template(raw) else raw
        if value is _FAILED:
            return None
        written = f" (from {quote(raw)})" if has_template(raw) else ""
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            shown = repr(value) if isinstance(value, float) else quote(value)
            self.r.problems.append(Problem("bad-repeat", f"a repeat's 'count' must be a non-negative "
                                           f"integer, not {shown}{written}", where))
            return None
        if value > MAX_PARTS:
            self.r.problems.append(Problem("bad-repeat", f"a repeat's 'count' is {quote(value)}"
                                           f"{written}; at most {MAX_PARTS} (the most parts a design "
                                           "may have)", where))
            return None
        return value

    def _copy(self, key: str, value: Any, old: tuple, out: dict, new: tuple,
              names: dict[str, Value]) -> None:
        """One copy of a block's ``parts``, ``connections`` or ``servos``, added to the enclosing
        mapping's (made if it has none; left alone when it is not of the kind, which the design's
        reader reports)."""
        if key not in out:
            out[key] = [] if key == "connections" else {}
            self._place(old, new + (key,))
        target = out[key]
        if isinstance(value, list) and isinstance(target, list):
            for i, item in enumerate(value):
                target.append(self._value(item, old + (i,), new + (key, len(target)), names))
            return
        if not isinstance(value, dict) or not isinstance(target, dict):
            return
        for name, item in value.items():
            written = self._key(name, old + (name,), names)
            if written is _FAILED:
                continue
            if written in target:
                self._twice(written, old + (name,), new + (key, written))
                continue
            target[written] = self._value(item, old + (name,), new + (key, written), names)


def _size(value: Any) -> int:
    """How many values ``value`` holds, itself included (at most the file's MAX_VALUES)."""
    count, stack = 0, [value]
    while stack:
        v = stack.pop()
        count += 1
        if isinstance(v, dict):
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return count


def _shown(value: Value) -> str:
    """A parameter's value in a note: a string as it is, a number as a message quotes it."""
    return value if isinstance(value, str) else quote(value)
