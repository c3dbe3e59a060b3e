"""YAML reading that remembers where every value came from.

``load_yaml`` returns plain Python data and a :class:`SourceMap` that gives the
file, line and column of any value by its path of keys and indices, so that
every later check can point back at the line a user wrote.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

from .errors import Problem, SourceLocation

Path = tuple


@dataclass(frozen=True)
class SourceMap:
    file: str
    marks: dict  # Path -> (line, column) of the value, both from 1
    key_marks: dict = None  # Path -> (line, column) of the mapping key naming it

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


class YamlSyntaxError(Exception):
    def __init__(self, problem: Problem):
        super().__init__(str(problem))
        self.problem = problem


def _mark(node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _convert(node, path: Path, marks: dict, file: str, key_marks: dict) -> Any:
    marks[path] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        out = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise YamlSyntaxError(
                    Problem("yaml-syntax", "a mapping key must be a plain value",
                            SourceLocation(file, *_mark(key_node)))
                )
            key = _scalar(key_node)
            key_marks[path + (key,)] = _mark(key_node)
            if key in out:
                raise YamlSyntaxError(
                    Problem("duplicate-key", f"key '{key}' appears twice in this mapping",
                            SourceLocation(file, *_mark(key_node)), subject=str(key))
                )
            out[key] = _convert(value_node, path + (key,), marks, file, key_marks)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_convert(v, path + (i,), marks, file, key_marks) for i, v in enumerate(node.value)]
    return _scalar(node)


_RESOLVER_LOADER = yaml.SafeLoader("")
# libyaml's parser (when PyYAML was built with it) is several times faster and keeps marks
_COMPOSER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _scalar(node: yaml.ScalarNode) -> Any:
    return _RESOLVER_LOADER.construct_object(node, deep=True)


def load_yaml(text: str, file: str) -> tuple[Any, SourceMap]:
    """Parse ``text``; raise :class:`YamlSyntaxError` with a located problem."""
    try:
        node = yaml.compose(text, Loader=_COMPOSER)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = SourceLocation(file, mark.line + 1, mark.column + 1) if mark else SourceLocation(file)
        what = exc.problem or str(exc)
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML syntax error: {what}", loc)) from None
    except yaml.YAMLError as exc:
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML error: {exc}", SourceLocation(file))) from None
    marks: dict = {}
    key_marks: dict = {}
    if node is None:
        return None, SourceMap(file, marks, key_marks)
    try:
        data = _convert(node, (), marks, file, key_marks)
    except yaml.constructor.ConstructorError as exc:
        mark = exc.problem_mark
        loc = SourceLocation(file, mark.line + 1, mark.column + 1) if mark else SourceLocation(file)
        raise YamlSyntaxError(Problem("yaml-syntax", f"YAML error: {exc.problem}", loc)) from None
    return data, SourceMap(file, marks, key_marks)
