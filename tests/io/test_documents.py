"""The JSON documents (modkit/io/documents.py): one writer (indented, NumPy numbers as plain ones,
finite), one reader that checks the format a document says it is, and the rounding rules by
which summary.json holds its numbers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from modkit.io import documents
from modkit.io.documents import DocumentError, dumps, read, rounded, significant, walk_numbers, wrapped_phase


def test_every_format_has_a_name_and_a_version():
    names = [f.split("/")[0] for f in documents.FORMATS]
    assert len(set(names)) == len(names)
    for f in documents.FORMATS:
        name, _, version = f.partition("/")
        assert name.startswith("modkit-") and version.isdigit(), f


def test_the_writer_writes_numpy_as_plain_numbers_and_refuses_nan():
    text = dumps({"k": np.eye(2), "sigma": np.float64(0.25), "n": np.int64(3)})
    assert text == '{\n "k": [\n  [\n   1.0,\n   0.0\n  ],\n  [\n   0.0,\n   1.0\n  ]\n ],\n' \
                   ' "sigma": 0.25,\n "n": 3\n}\n'
    assert json.loads(text) == {"k": [[1.0, 0.0], [0.0, 1.0]], "sigma": 0.25, "n": 3}
    for bad in (math.nan, math.inf, np.float64(-math.inf)):
        with pytest.raises(ValueError):
            dumps({"x": bad})
    assert dumps({"x": math.nan}, finite=False) == '{\n "x": NaN\n}\n'
    with pytest.raises(TypeError):
        dumps({"x": object()})


def test_the_reader_gives_back_a_document_of_its_format_and_refuses_any_other(tmp_path):
    path = tmp_path / "summary.json"
    doc = {"format": documents.WALK, "status": "walked", "speed": 0.05}
    path.write_text(dumps(doc))
    assert read(path, documents.WALK) == doc
    cases = [(dumps({"format": documents.LEARNING}), "format 'modkit-learning/1'"),
             (dumps({"status": "walked"}), "format None"),
             ("[1, 2]", "no object"),
             ("{not json", "no JSON"),
             (" " * 2000, "more than 1000 bytes")]
    for text, found in cases:
        path.write_text(text)
        with pytest.raises(DocumentError) as info:
            read(path, documents.WALK, max_bytes=1000)
        assert (info.value.path, info.value.expected, info.value.found) == (path, documents.WALK, found)
        assert str(info.value) == f"{path}: expected a modkit-walk/2 document, found {found}"
    with pytest.raises(DocumentError) as info:
        read(tmp_path / "missing.json", documents.WALK)
    assert info.value.found == "No such file or directory"


def test_numbers_are_rounded_as_summary_json_holds_them():
    assert significant(0.000123456, 3) == 0.000123 and significant(123456.0, 2) == 120000.0
    assert significant(0.0, 3) == 0.0 and math.isnan(significant(math.nan, 3))
    assert significant(-math.inf, 3) == -math.inf
    assert wrapped_phase(-0.5) == 5.783 and wrapped_phase(2 * math.pi - 1e-4) == 0.0  # not 6.283
    assert rounded({"k": [[1.23456789, True], None], "s": "x", "n": 3}, 3) == \
        {"k": [[1.23, True], None], "s": "x", "n": 3}  # booleans, text and integers as they are
    doc = {"speed": 0.123456789, "wall_time": 12.3456, "duty_factors": {"R1": 0.66666},
           "relative_phases": {"R1": -0.1}, "k": [[1.0000001234]], "failure": {"time": 1.234567},
           "gait": "trot"}
    assert walk_numbers(doc) == {"speed": 0.1235, "wall_time": 12.3, "duty_factors": {"R1": 0.667},
                                 "relative_phases": {"R1": 6.183}, "k": [[1.0]],
                                 "failure": {"time": 1.235}, "gait": "trot"}
    assert doc["speed"] == 0.123456789, "the document given is left as it was"
