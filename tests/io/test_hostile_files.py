"""Hostile user files fail with one located problem, met where a limit is first passed (so the work
never grows with the file) and in little memory.

The YAML reader is compared with the previous ``yaml.compose`` + recursive
conversion implementation (copied below as an oracle) on every shipped design
and part file.
"""

from __future__ import annotations

import os
import socket
import threading
import tracemalloc
from pathlib import Path

import pytest
import yaml

from modkit.errors import ModkitError, Problem, SourceLocation
from modkit.io import yamlsource
from modkit.io.userfiles import MAX_JSON_BYTES, MAX_YAML_BYTES, UserFileError, read_json, read_text
from modkit.io.yamlsource import MAX_DEPTH, MAX_VALUES, YamlSyntaxError, load_yaml

REPO = Path(__file__).resolve().parents[2]
SHIPPED = sorted(REPO.glob("designs/*.yaml")) + sorted(REPO.glob("parts/*.yaml"))

PARSERS = [yaml.SafeLoader] + ([yaml.CSafeLoader] if hasattr(yaml, "CSafeLoader") else [])


@pytest.fixture(params=PARSERS, ids=lambda p: p.__name__)
def parser(request, monkeypatch):
    """Run the test with libyaml's parser and with PyYAML's pure-Python one."""
    monkeypatch.setattr(yamlsource, "_PARSER", request.param)
    return request.param


def problem_of(text: str) -> Problem:
    with pytest.raises(YamlSyntaxError) as info:
        load_yaml(text, "x.yaml")
    return info.value.problem


# --- the previous implementation, as an oracle -------------------------------------------

def _old_mark(node):
    return node.start_mark.line + 1, node.start_mark.column + 1


_OLD_RESOLVER_LOADER = yaml.SafeLoader("")


def _old_convert(node, path, marks, key_marks):
    marks[path] = _old_mark(node)
    if isinstance(node, yaml.MappingNode):
        out = {}
        for key_node, value_node in node.value:
            assert isinstance(key_node, yaml.ScalarNode)
            key = _OLD_RESOLVER_LOADER.construct_object(key_node, deep=True)
            key_marks[path + (key,)] = _old_mark(key_node)
            assert key not in out
            out[key] = _old_convert(value_node, path + (key,), marks, key_marks)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_old_convert(v, path + (i,), marks, key_marks) for i, v in enumerate(node.value)]
    return _OLD_RESOLVER_LOADER.construct_object(node, deep=True)


def old_load_yaml(text: str):
    node = yaml.compose(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    marks, key_marks = {}, {}
    data = None if node is None else _old_convert(node, (), marks, key_marks)
    return data, marks, key_marks


def _text_at(text: str, mark) -> str:
    line, col = mark
    return text.splitlines()[line - 1][col - 1:]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_shipped_files_read_as_before(path, parser):
    text = path.read_text()
    old_data, old_marks, old_key_marks = old_load_yaml(text)
    data, source = load_yaml(text, str(path))
    assert data == old_data
    assert source.key_marks == old_key_marks
    assert source.marks.keys() == old_marks.keys()
    changed = {p for p in old_marks if source.marks[p] != old_marks[p]}
    # only an alias's own path moved: from the anchored value ('&name') to the alias ('*name')
    for p in changed:
        assert _text_at(text, old_marks[p]).startswith("&"), p
        assert _text_at(text, source.marks[p]).startswith("*"), p
    aliases = {p for p, m in source.marks.items() if _text_at(text, m).startswith("*")}
    assert changed == aliases
    if "*" not in text:
        assert source.marks == old_marks


def test_aliases_repeat_the_value_and_its_inner_locations(parser):
    text = ("a: &leg\n"
            "  knee: ax12a\n"
            "  feet: [foot, {x: 1}]\n"
            "b: &n 3\n"
            "c: *leg\n"
            "d: [*n, *leg]\n")
    old_data, old_marks, old_key_marks = old_load_yaml(text)
    data, source = load_yaml(text, "x.yaml")
    assert data == old_data == {"a": {"knee": "ax12a", "feet": ["foot", {"x": 1}]}, "b": 3,
                                "c": {"knee": "ax12a", "feet": ["foot", {"x": 1}]},
                                "d": [3, {"knee": "ax12a", "feet": ["foot", {"x": 1}]}]}
    assert source.key_marks == old_key_marks
    assert source.marks[("c",)] == (5, 4)
    assert source.marks[("d", 0)] == (6, 5)
    assert source.marks[("d", 1)] == (6, 9)
    assert source.marks[("d", 1, "feet", 1, "x")] == (3, 20) == old_marks[("d", 1, "feet", 1, "x")]
    assert source.at("c", "knee") == SourceLocation("x.yaml", 2, 9)
    assert source.key_at("c", "knee") == SourceLocation("x.yaml", 2, 3)
    moved = {("c",), ("d", 0), ("d", 1)}
    assert {p: m for p, m in source.marks.items() if p not in moved} == \
        {p: m for p, m in old_marks.items() if p not in moved}


def test_scalars_resolve_as_before(parser):
    text = ("i: 12\nh: 0x1f\nf: 1.5e3\ne: .inf\nt: true\nn: ~\ns: '12'\nq: \"yes\"\n"
            "x: !!str 7\ny: !!float 2\nz: 2001-12-14\nb: !!binary aGk=\n1: one\nnull: k\n"
            "sexagesimal: 1:30\nempty:\n")
    old_data, old_marks, old_key_marks = old_load_yaml(text)
    data, source = load_yaml(text, "x.yaml")
    assert data == old_data
    assert source.marks == old_marks and source.key_marks == old_key_marks
    assert data["i"] == 12 and data["s"] == "12" and data["x"] == "7" and data["y"] == 2.0
    assert data["t"] is True and data["n"] is None and data[1] == "one" and data[None] == "k"


# --- the limits -------------------------------------------------------------------------

def alias_bomb(levels: int = 9, width: int = 9) -> str:
    names = [chr(ord("a") + i) for i in range(levels)]
    lines = [f"{names[0]}: &{names[0]} [{', '.join(['x'] * width)}]"]
    for prev, name in zip(names, names[1:]):
        lines.append(f"{name}: &{name} [{', '.join(['*' + prev] * width)}]")
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_before_it_expands_and_in_little_memory(parser):
    text = alias_bomb()
    tracemalloc.start()
    try:
        with pytest.raises(YamlSyntaxError) as info:
            load_yaml(text, "bomb.yaml")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    problem = info.value.problem
    assert problem.code == "yaml-too-large"
    assert f"{MAX_VALUES:,}" in problem.message
    # 9**6 values are reached at the 6th level: refused at its first alias
    assert problem.location == SourceLocation("bomb.yaml", 6, 8)
    assert peak < 100_000_000


def test_values_up_to_the_limit_are_read(parser):
    data, _ = load_yaml(alias_bomb(levels=4, width=9), "x.yaml")  # 9**4 values at the end
    assert len(data["d"]) == 9 and data["d"][8][8][8] == ["x"] * 9


def nested(kind: str, depth: int) -> str:
    if kind == "flow-seq":
        return "[" * depth + "]" * depth
    if kind == "flow-map":
        return "{a: " * depth + "1" + "}" * depth
    if kind == "block-seq":
        return "- " * depth + "x\n"
    assert kind == "block-map"
    return "".join(" " * i + "a:\n" for i in range(depth)) + " " * depth + "1\n"


def opening(kind: str, level: int) -> tuple[int, int]:
    """(line, column) where the ``level``-th nesting (from 1) of ``nested(kind, ...)`` opens."""
    return {"flow-seq": (1, level), "flow-map": (1, 4 * level - 3), "block-seq": (1, 2 * level - 1),
            "block-map": (level, level)}[kind]


# (100,000 levels of indentation would be 5 GB of spaces: the block mapping nests 5,000 deep only)
@pytest.mark.parametrize("kind, depth", [(kind, depth) for kind in ("flow-seq", "flow-map", "block-seq")
                                         for depth in (5_000, 100_000)] + [("block-map", 5_000)])
def test_deep_nesting_is_refused_with_a_location(kind, depth, parser):
    problem = problem_of(nested(kind, depth))
    assert problem.code == "yaml-too-deep"
    assert f"more than {MAX_DEPTH} levels" in problem.message
    assert problem.location.file == "x.yaml"
    # refused where it first nests too deep (or where libyaml, looking ahead, meets its own limit
    # of 1000 levels), never after reading all the levels
    where = (problem.location.line, problem.location.column)
    assert where in {opening(kind, MAX_DEPTH + 1), opening(kind, 1001)}, where


def test_depth_limit_is_exact(parser):
    data, source = load_yaml(nested("flow-seq", MAX_DEPTH), "x.yaml")
    assert source.marks[(0,) * (MAX_DEPTH - 1)] == (1, MAX_DEPTH)
    problem = problem_of(nested("block-seq", MAX_DEPTH + 1))
    assert problem.code == "yaml-too-deep"
    assert problem.location == SourceLocation("x.yaml", 1, 2 * MAX_DEPTH + 1)


def test_merge_key_is_refused(parser):
    problem = problem_of("base: &b {x: 1}\nleg:\n  <<: *b\n  y: 2\n")
    assert problem.code == "yaml-merge-key"
    assert "write the fields out" in problem.message
    assert problem.location == SourceLocation("x.yaml", 3, 3)


def test_a_quoted_merge_key_is_just_a_key(parser):
    data, _ = load_yaml("'<<': 1\n", "x.yaml")
    assert data == {"<<": 1}


@pytest.mark.parametrize("text, column", [
    ('a: !!python/object/apply:os.system ["echo hi"]\n', 4),
    ("a: !!python/object/apply:os.system\n  args: [echo hi]\n", 4),
    ("a: !!python/name:os.system\n", 4),
    ("a: !!set {x, y}\n", 4),
    ("a: !custom 3\n", 4),
])
def test_unsafe_and_unknown_tags_are_refused(text, column, parser):
    problem = problem_of(text)
    assert problem.code == "yaml-syntax"
    assert problem.location == SourceLocation("x.yaml", 1, column)


def test_python_tag_names_the_tag():
    problem = problem_of('a: !!python/object/apply:os.system ["echo hi"]\n')
    assert "!!python/object/apply:os.system" in problem.message


def test_duplicate_key_is_located(parser):
    problem = problem_of("name: a\nroot: b\nname: c\n")
    assert problem == Problem("duplicate-key", "key 'name' appears twice in this mapping",
                              SourceLocation("x.yaml", 3, 1), subject="name")


def test_non_scalar_key_is_located(parser):
    problem = problem_of("a: 1\n? [x, y]\n: 2\n")
    assert problem == Problem("yaml-syntax", "a mapping key must be a plain value",
                              SourceLocation("x.yaml", 2, 3))


@pytest.mark.parametrize("text, location, words", [
    ("a: &x [1, *x]\n", (1, 11), "inside the value it repeats"),
    ("a: *nothing\n", (1, 4), "undefined alias"),
    ("a: &x 1\nb: &x 2\n", (2, 4), "defined twice"),
    ("a: !!int twelve\n", (1, 4), "not a valid !!int"),
    ("a: !!bool maybe\n", (1, 4), "not a valid !!bool"),
    ("a: 1" + ":30" * 5000 + "\n", (1, 4), "at most 100 characters"),
    ("a: [1, 2\n", (1, 4), "YAML syntax error"),
    ("--- 1\n--- 2\n", (2, 1), "single document"),
])
def test_other_bad_yaml_is_one_located_problem(text, location, words, parser):
    problem = problem_of(text)
    assert problem.location == SourceLocation("x.yaml", *location)
    assert words in problem.message


def test_yaml_syntax_error_is_a_modkit_error():
    with pytest.raises(ModkitError) as info:
        load_yaml("a: 1\na: 2\n", "x.yaml")
    assert isinstance(info.value, YamlSyntaxError)
    assert str(info.value) == "x.yaml:2:1: key 'a' appears twice in this mapping"


def test_empty_documents(parser):
    assert load_yaml("", "x.yaml")[0] is None
    assert load_yaml("# only a comment\n", "x.yaml")[0] is None


# --- read_text ----------------------------------------------------------------------------

def refused(path, what="a design", max_bytes=MAX_YAML_BYTES) -> Problem:
    with pytest.raises(UserFileError) as info:
        read_text(path, what, max_bytes)
    assert isinstance(info.value, ModkitError)
    assert str(info.value) == str(info.value.problem)
    return info.value.problem


def test_read_text_reads_utf8_and_drops_a_bom(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_bytes(b"\xef\xbb\xbfname: h\xc3\xa9xapod\n")
    assert read_text(f, "a design", MAX_YAML_BYTES) == "name: h\u00e9xapod\n"


def test_read_text_refuses_a_fifo_without_reading_it(tmp_path):
    fifo = tmp_path / "x.yaml"
    os.mkfifo(fifo)
    # Both ends held here, a byte in the pipe: a reader that opens it does not wait for a writer, one
    # that reads it takes the byte and then waits for more, until the ends held here are closed.
    ends = os.open(fifo, os.O_RDWR | os.O_NONBLOCK)
    result = []
    reader = threading.Thread(target=lambda: result.append(refused(fifo)), daemon=True)
    try:
        os.write(ends, b"x")
        reader.start()
        reader.join(timeout=30)  # not a limit: a reader waiting for more is let go below
        try:
            left = os.read(ends, 2)
        except BlockingIOError:
            left = b""
    finally:
        os.close(ends)
    reader.join()
    assert left == b"x", "the FIFO was read"
    assert result[0] == Problem(
        "not-regular-file", "not a regular file (a FIFO); a design must be a regular file",
        SourceLocation(str(fifo)))


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_read_text_refuses_a_symlink_to_a_device(tmp_path):
    link = tmp_path / "x.yaml"
    link.symlink_to("/dev/zero")
    problem = refused(link)
    assert problem.code == "not-regular-file"
    assert "(a character device)" in problem.message


def test_read_text_refuses_a_directory_and_a_socket(tmp_path):
    assert refused(tmp_path).code == "not-regular-file"
    assert "(a directory)" in str(refused(tmp_path))
    sock_path = tmp_path / "s.yaml"
    sock = socket.socket(socket.AF_UNIX)
    try:
        sock.bind(str(sock_path))
        problem = refused(sock_path)
    finally:
        sock.close()
    assert problem.code == "not-regular-file" and "(a socket)" in problem.message


def test_read_text_refuses_a_missing_file_and_a_symlink_loop(tmp_path):
    problem = refused(tmp_path / "none.yaml")
    assert problem == Problem("unreadable", "cannot read a design: No such file or directory",
                              SourceLocation(str(tmp_path / "none.yaml")))
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    assert refused(loop).code == "unreadable"


def test_read_text_refuses_an_oversized_file(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_bytes(b"#" * 3_200_000)
    problem = refused(f)
    assert problem == Problem("too-large", "file is 3.2 MB; a design may be at most 1 MB",
                              SourceLocation(str(f)))
    f.write_bytes(b"#" * 100)
    assert read_text(f, "a design", 100) == "#" * 100
    f.write_bytes(b"#" * 101)
    assert refused(f, max_bytes=100).message == \
        "file is 101 bytes; a design may be at most 100 bytes"
    f.write_bytes(b"#" * (MAX_YAML_BYTES + 1))
    assert "1,000,001 bytes" in refused(f).message


def test_read_text_refuses_non_utf8_with_line_and_column(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_bytes(b"name: a\nroot: b\nn\xc3\xa9\xc3\xa9: \xff\xfe\n")
    problem = refused(f)
    assert problem == Problem("not-utf8", "not UTF-8 text (byte 0xff); save the file as UTF-8",
                              SourceLocation(str(f), 3, 6))
    f.write_bytes(b"\xef\xbb\xbfa\xe9")  # Latin-1 after a BOM
    assert refused(f).location == SourceLocation(str(f), 1, 2)
    f.write_bytes("a: 1\n".encode("utf-16"))
    assert refused(f).code == "not-utf8"


def test_read_text_refuses_a_nul_byte(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_bytes(b"name: a\nro\x00ot: b\n")
    assert refused(f, what="a part file") == Problem(
        "binary-file", "a NUL byte: this is a binary file, not a part file",
        SourceLocation(str(f), 2, 3))


# --- read_json ----------------------------------------------------------------------------

def json_refused(path) -> Problem:
    with pytest.raises(UserFileError) as info:
        read_json(path, "a coefficient file")
    return info.value.problem


def test_read_json_reads_a_normal_document(tmp_path):
    f = tmp_path / "k.json"
    f.write_text('{"k": [[0, 1.5], [-2e-3, 4]], "sigma": 0.25, "limbs": ["[l1", "r1{"],\n'
                 ' "note": "a \\"quoted\\" [[[ string"}\n')
    assert read_json(f, "a coefficient file") == {
        "k": [[0, 1.5], [-0.002, 4]], "sigma": 0.25, "limbs": ["[l1", "r1{"],
        "note": 'a "quoted" [[[ string'}


def test_read_json_refuses_deep_nesting_where_it_passes_the_limit(tmp_path):
    f = tmp_path / "k.json"
    f.write_text("[" * 100_000 + "]" * 100_000)
    problem = json_refused(f)
    assert problem == Problem(
        "json-too-deep", "the values nest more than 64 levels deep; "
        "a coefficient file may nest at most 64", SourceLocation(str(f), 1, 65))
    f.write_text("[" * 64 + "]" * 64)
    assert read_json(f, "a coefficient file") is not None


def test_read_json_refuses_nan_and_infinity(tmp_path):
    f = tmp_path / "k.json"
    f.write_text('{"k": [[1, 2],\n  [3, NaN]]}')
    problem = json_refused(f)
    assert problem.code == "json-not-finite" and "'NaN'" in problem.message
    assert problem.location == SourceLocation(str(f), 2, 7)
    f.write_text('{"note": "NaN", "sigma": -Infinity}')
    problem = json_refused(f)
    assert "'-Infinity'" in problem.message
    assert problem.location == SourceLocation(str(f), 1, 26)
    f.write_text('{"k": [1e999, 1e99]}')
    problem = json_refused(f)
    assert problem == Problem("json-not-finite", "'1e999' is not a finite number; "
                              "a coefficient file must hold finite numbers",
                              SourceLocation(str(f), 1, 8))


def test_read_json_syntax_error_is_located(tmp_path):
    f = tmp_path / "k.json"
    f.write_text('{"k": [1,\n  2,, 3]}')
    problem = json_refused(f)
    assert problem.code == "json-syntax"
    assert problem.location == SourceLocation(str(f), 2, 5)


def test_read_json_applies_read_text_limits(tmp_path):
    f = tmp_path / "k.json"
    f.write_bytes(b'{"k": "\xff"}')
    assert json_refused(f).code == "not-utf8"
    with pytest.raises(UserFileError) as info:
        read_json(f, "a coefficient file", max_bytes=5)
    assert info.value.problem.code == "too-large"
    assert MAX_JSON_BYTES == 8_000_000
