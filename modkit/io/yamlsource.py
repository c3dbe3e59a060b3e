"""YAML reading that remembers where every value came from.

``load_yaml`` returns plain Python data and a :class:`SourceMap` that gives the
file, line and column of any value by its path of keys and indices, so that
every later check can point back at the line a user wrote.

The data is built from the parser's event stream with an explicit stack (no
recursion), and a hostile file fails with one located problem instead of a
hang, a ``RecursionError`` or a memory blow-up:

* nesting deeper than :data:`MAX_DEPTH` (``yaml-too-deep``), refused before
  going deeper (libyaml's own limit of 1000, met while it looks ahead, is
  reported the same way);
* a document that expands to more than :data:`MAX_VALUES` values, keys
  included, where an alias counts every value it repeats (``yaml-too-large``),
  so an alias bomb is refused before it is expanded;
* a number written with more than :data:`MAX_NUMBER_CHARS` characters
  (``yaml-number-too-long``): PyYAML converts a base-60 integer such as
  ``1:30:30`` in time quadratic in its length;
* merge keys ``<<: *x`` (``yaml-merge-key``);
* a tag on a mapping or list other than ``!!map`` and ``!!seq``, a scalar tag
  the safe loader cannot construct, and text that does not fit its tag such
  as ``!!int abc`` (``yaml-syntax``).

An alias's own path is located at the alias; the values inside it are located
where the anchored value wrote them. Aliased values are shared Python objects;
treat the data as read-only.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from modkit.errors import ModkitError, Problem, SourceLocation, one_line

Path = tuple

MAX_DEPTH = 32
MAX_VALUES = 100_000
MAX_NUMBER_CHARS = 100


@dataclass(frozen=True)
class SourceMap:
    """Where each value of a YAML file was written: (line, column) by path of keys and indices,
    of the values (``marks``) and of the keys that name them (``key_marks``)."""

    file: str
    marks: dict  # Path -> (line, column) of the value, both from 1
    key_marks: dict | None = None  # Path -> (line, column) of the mapping key naming it

    def at(self, *path) -> SourceLocation:
        """Location of the value at ``path``, or of its nearest ancestor."""
        p = tuple(path)
        while p not in self.marks and p:
            p = p[:-1]
        line, col = self.marks.get(p, (None, None))
        return SourceLocation(self.file, line, col)

    def key_at(self, *path) -> SourceLocation:
        """Location of the key that names the value at ``path`` (else of the value)."""
        if self.key_marks and tuple(path) in self.key_marks:
            return SourceLocation(self.file, *self.key_marks[tuple(path)])
        return self.at(*path)


class YamlSyntaxError(ModkitError):
    """A design or part file whose YAML does not parse or exceeds one of this reader's limits;
    ``problem`` says where and why."""

    def __init__(self, problem: Problem):
        super().__init__(str(problem))
        self.problem = problem


# libyaml's parser (when PyYAML was built with it) is several times faster and keeps marks
_PARSER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_RESOLVER = yaml.resolver.Resolver()
_CONSTRUCTOR = yaml.constructor.SafeConstructor()

_TAG = "tag:yaml.org,2002:"
_MAP, _SEQ, _MERGE = _TAG + "map", _TAG + "seq", _TAG + "merge"
_NUMBER_TAGS = (_TAG + "int", _TAG + "float")


@dataclass(frozen=True)
class _Anchored:
    """A finished anchored value, and where its marks sit in the entry lists."""

    value: Any
    size: int  # values in it, aliases expanded, itself included
    is_scalar: bool
    path: Path | None  # None for an anchored mapping key
    marks: tuple[int, int] = (0, 0)  # slice of the value-mark entries inside it
    key_marks: tuple[int, int] = (0, 0)  # slice of the key-mark entries inside it


@dataclass
class _Open:
    """A mapping or list being filled."""

    path: Path
    value: Any  # dict or list
    anchor: str | None
    count_before: int
    marks_start: int
    key_marks_start: int
    key: Any = None
    has_key: bool = False  # a mapping's key waiting for its value


@dataclass
class _Builder:
    """The data and its marks, built one parser event at a time."""

    file: str
    marks: list = field(default_factory=list)  # [(path, (line, col))] in document order
    key_marks: list = field(default_factory=list)
    stack: list = field(default_factory=list)  # of _Open
    anchors: dict = field(default_factory=dict)  # name -> _Anchored
    open_anchors: set = field(default_factory=set)
    count: int = 0
    root: Any = None

    def error(self, code: str, message: str, mark, subject: str | None = None):
        return YamlSyntaxError(Problem(code, message, _location(self.file, mark), subject=subject))

    def grow(self, n: int, mark) -> None:
        self.count += n
        if self.count > MAX_VALUES:
            raise self.error("yaml-too-large",
                             f"the document expands to more than {MAX_VALUES:,} values (an alias "
                             "counts every value it repeats)", mark)

    def wants_key(self) -> bool:
        return bool(self.stack) and isinstance(self.stack[-1].value, dict) \
            and not self.stack[-1].has_key

    def slot(self, mark, is_scalar: bool, key: Any = None) -> Path | None:
        """Path for the next value (None when it is a mapping key, then stored)."""
        if not self.stack:
            return ()
        top = self.stack[-1]
        if isinstance(top.value, list):
            return top.path + (len(top.value),)
        if top.has_key:
            return top.path + (top.key,)
        try:
            seen = is_scalar and key in top.value
        except TypeError:  # unhashable
            is_scalar = False
        if not is_scalar:
            raise self.error("yaml-syntax", "a mapping key must be a plain value", mark)
        if seen:
            raise self.error("duplicate-key", f"key '{key}' appears twice in this mapping", mark,
                             subject=str(key))
        self.key_marks.append((top.path + (key,), _line_col(mark)))
        top.key, top.has_key = key, True
        return None

    def put(self, path: Path, value: Any) -> None:
        if not self.stack:
            self.root = value
            return
        top = self.stack[-1]
        if isinstance(top.value, list):
            top.value.append(value)
        else:
            top.value[top.key] = value
            top.key, top.has_key = None, False

    def add_anchor(self, name: str | None, mark) -> None:
        if name is not None and (name in self.anchors or name in self.open_anchors):
            raise self.error("yaml-syntax", f"the anchor '&{name}' is defined twice", mark)

    def scalar(self, event) -> None:
        self.add_anchor(event.anchor, event.start_mark)
        tag = _resolve(event)
        if tag == _MERGE and self.wants_key():
            raise self.error("yaml-merge-key", "merge keys ('<<: *name') are not supported; "
                             "write the fields out", event.start_mark)
        value = _construct(event, tag, self.file)
        self.grow(1, event.start_mark)
        path = self.slot(event.start_mark, True, value)
        if path is not None:
            self.marks.append((path, _line_col(event.start_mark)))
            self.put(path, value)
        if event.anchor is not None:
            self.anchors[event.anchor] = _Anchored(value, 1, True, path)

    def start(self, event, value) -> None:
        self.add_anchor(event.anchor, event.start_mark)
        plain = _MAP if isinstance(value, dict) else _SEQ
        tag = plain if event.tag in (None, "!") else event.tag
        if tag != plain:
            raise self.error("yaml-syntax", f"the tag '{_short(tag)}' is not allowed: use plain "
                             "values, mappings and lists", event.start_mark)
        if len(self.stack) >= MAX_DEPTH:
            raise _too_deep(self.file, event.start_mark)
        count_before = self.count
        self.grow(1, event.start_mark)
        path = self.slot(event.start_mark, False)
        assert path is not None  # slot() returns None only for a scalar mapping key
        self.marks.append((path, _line_col(event.start_mark)))
        self.put(path, value)
        if event.anchor is not None:
            self.open_anchors.add(event.anchor)
        self.stack.append(_Open(path, value, event.anchor, count_before, len(self.marks) - 1,
                                len(self.key_marks)))

    def end(self) -> None:
        done = self.stack.pop()
        if done.anchor is not None:
            self.open_anchors.discard(done.anchor)
            self.anchors[done.anchor] = _Anchored(
                done.value, self.count - done.count_before, False, done.path,
                (done.marks_start, len(self.marks)), (done.key_marks_start, len(self.key_marks)))

    def alias(self, event) -> None:
        name, mark = event.anchor, event.start_mark
        if name in self.open_anchors:
            raise self.error("yaml-syntax", f"the alias '*{_clipped(name)}' is inside the value it "
                             "repeats", mark)
        if name not in self.anchors:
            raise self.error("yaml-syntax", f"found undefined alias '*{_clipped(name)}'", mark)
        anchored = self.anchors[name]
        self.grow(anchored.size, mark)
        path = self.slot(mark, anchored.is_scalar, anchored.value)
        if path is None:
            return
        self.marks.append((path, _line_col(mark)))
        self.put(path, anchored.value)
        if anchored.is_scalar:
            return
        # the values inside are located where the anchored value wrote them
        assert anchored.path is not None  # only a scalar key has no path
        cut = len(anchored.path)
        start, stop = anchored.marks
        self.marks.extend((path + p[cut:], m) for p, m in self.marks[start + 1:stop])
        start, stop = anchored.key_marks
        self.key_marks.extend((path + p[cut:], m) for p, m in self.key_marks[start:stop])


# Contexts of PyYAML's errors that name something opened before the problem was noticed: a
# '{' or '[' not closed, a quote not closed, a key without its ':'. The parser notices only at the
# next token, often on the next line; the mistake is where the thing was opened.
_OPENED = ("while parsing a flow mapping", "while parsing a flow sequence",
           "while scanning a quoted scalar", "while scanning a simple key")


def syntax_error_place(exc: yaml.MarkedYAMLError) -> tuple[Any, str]:
    """Where a YAML syntax error is, and what it is, for a message: PyYAML's ``problem_mark``
    (where the parser noticed it), except when the error's context is something opened on an
    earlier line and never finished (:data:`_OPENED`): then its ``context_mark``, where it was
    opened, and the message says where the parser noticed. (A block mapping's context, also
    given, is the start of the enclosing mapping: no help.)"""
    problem, context = exc.problem_mark, exc.context_mark
    what = exc.problem or str(exc)
    if problem is None or context is None or exc.context not in _OPENED or \
            context.line >= problem.line:
        return problem or context, what
    return context, (f"{what} {exc.context} that begins here (noticed at line {problem.line + 1}, "
                     f"column {problem.column + 1})")


def _too_deep(file: str, mark) -> YamlSyntaxError:
    return YamlSyntaxError(Problem("yaml-too-deep", f"the values nest more than {MAX_DEPTH} "
                                   "levels deep", _location(file, mark)))


def _line_col(mark) -> tuple[int, int]:
    return mark.line + 1, mark.column + 1


def _location(file: str, mark) -> SourceLocation:
    return SourceLocation(file, *_line_col(mark)) if mark else SourceLocation(file)


CLIP = 40  # characters of a name PyYAML quotes (an alias, a tag) that a message keeps
_QUOTED = re.compile(rf"'([^']{{{CLIP + 1},}})'")


def _clipped(name: str) -> str:
    """``name`` as a message quotes it: at most :data:`CLIP` characters, unprintables escaped."""
    name = one_line(name)
    return name if len(name) <= CLIP else name[:CLIP - 3] + "..."


def _short_quotes(text: str) -> str:
    """PyYAML's message with each name it quotes clipped (a 500 kB tag was quoted whole)."""
    return _QUOTED.sub(lambda m: f"'{_clipped(m[1])}'", text)


def _short(tag: str) -> str:
    return "!!" + tag[len(_TAG):] if tag.startswith(_TAG) else tag


def _resolve(event) -> str:
    if event.tag is None or event.tag == "!":
        return _RESOLVER.resolve(yaml.ScalarNode, event.value, event.implicit)
    return event.tag


def _construct(event, tag: str, file: str) -> Any:
    """The scalar's value, constructed as PyYAML's safe loader does."""
    node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark,
                           event.style)
    if node.tag in _NUMBER_TAGS and len(node.value) > MAX_NUMBER_CHARS:
        raise YamlSyntaxError(Problem(
            "yaml-number-too-long", f"a number may have at most {MAX_NUMBER_CHARS} characters, "
            f"this one has {len(node.value):,}", _location(file, event.start_mark)))
    try:
        return _CONSTRUCTOR.construct_object(node, deep=True)
    except yaml.constructor.ConstructorError as exc:
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML error: {_short_quotes(str(exc.problem))}",
                                      _location(file, exc.problem_mark))) from None
    except (ValueError, TypeError, KeyError, AttributeError):
        # e.g. `!!int abc`: PyYAML's constructors assume the text fits the tag
        raise YamlSyntaxError(Problem("yaml-syntax", f"'{event.value[:40]}' is not a valid "
                                      f"{_short(node.tag)}", _location(file, event.start_mark))) \
            from None
    finally:  # the constructor caches every node it built; forget it
        _CONSTRUCTOR.constructed_objects.pop(node, None)
        _CONSTRUCTOR.recursive_objects.pop(node, None)


def load_yaml(text: str, file: str) -> tuple[Any, SourceMap]:
    """Parse ``text``; raise :class:`YamlSyntaxError` with a located problem."""
    b = _Builder(file)
    documents = 0
    events = yaml.parse(text, Loader=_PARSER)
    try:
        for event in events:
            if isinstance(event, yaml.ScalarEvent):
                b.scalar(event)
            elif isinstance(event, yaml.MappingStartEvent):
                b.start(event, {})
            elif isinstance(event, yaml.SequenceStartEvent):
                b.start(event, [])
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                b.end()
            elif isinstance(event, yaml.AliasEvent):
                b.alias(event)
            elif isinstance(event, yaml.DocumentStartEvent):
                documents += 1
                if documents > 1:
                    raise b.error("yaml-syntax", "YAML syntax error: expected a single document "
                                  "in the stream, but found another document", event.start_mark)
    except yaml.MarkedYAMLError as exc:
        what = exc.problem or str(exc)
        if "maximum nesting depth" in what:  # libyaml's own limit, met while looking ahead
            raise _too_deep(file, exc.problem_mark or exc.context_mark) from None
        mark, what = syntax_error_place(exc)
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML syntax error: {_short_quotes(what)}",
                                      _location(file, mark))) from None
    except yaml.reader.ReaderError as exc:  # a character YAML does not allow: no mark, a position
        line = text.count("\n", 0, exc.position) + 1
        column = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        what = f"character #x{exc.character:04x}" if isinstance(exc.character, int) else "a character"
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML does not allow {what} (a control "
                                      "character) here", SourceLocation(file, line, column))) from None
    except yaml.YAMLError as exc:
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML error: {_short_quotes(str(exc))}",
                                      SourceLocation(file))) from None
    finally:
        events.close()
    return b.root, SourceMap(file, dict(b.marks), dict(b.key_marks))
