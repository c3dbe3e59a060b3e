"""A design family's data written out (modkit/design/expansion.py): every ``${}`` substituted
with its value's type, every repeat written ``count`` times after the mapping's own entries, each
new value located where the text that made it was written, and a description kept as written."""

from __future__ import annotations

from modkit.design.expansion import has_family_syntax, written_out
from modkit.io.yamlsource import load_yaml

WALKER = """\
name: walker_${legs}
description: legs=${legs}
parameters:
  legs: {type: int, default: 4, values: [2, 4]}
root: body
parts:
  body: spine_round
repeat:
  - for: i
    count: ${legs}
    parts:
      leg_${i}: ax12a
    connections:
      - from: body.p${2 * i}
        to: leg_${i}.bottom
        turn: ${90 * i}
"""


def expanded(text: str, **parameters):
    data, source = load_yaml(text, "walker.yaml")
    problems: list = []
    return written_out(data, source, parameters, problems), [str(p) for p in problems]


def test_a_repeat_is_written_count_times_with_its_index_substituted():
    written, problems = expanded(WALKER, legs=4)
    assert problems == []
    data = written.data
    assert data["name"] == "walker_4"
    assert data["parts"] == {"body": "spine_round", "leg_0": "ax12a", "leg_1": "ax12a",
                             "leg_2": "ax12a", "leg_3": "ax12a"}  # the mapping's own entry first
    assert data["connections"] == [{"from": f"body.p{2 * i}", "to": f"leg_{i}.bottom", "turn": 90 * i}
                                   for i in range(4)]
    assert all(type(c["turn"]) is int for c in data["connections"])  # a number, not its text
    assert "repeat" not in data
    assert data["description"] == "legs=${legs}" and data["parameters"]["legs"]["values"] == [2, 4]
    assert len(expanded(WALKER, legs=2)[0].data["connections"]) == 2


def test_every_written_value_is_located_at_the_text_that_made_it():
    written, _ = expanded(WALKER, legs=4)
    source = written.source
    for i in range(4):
        assert (source.at("parts", f"leg_{i}").line, source.at("parts", f"leg_{i}").column) == (12, 17)
        assert source.at("connections", i, "turn").line == 16
    assert written.notes[(16, 15)] == "from '${90 * i}' with i=0..3"
    assert written.notes[(1, 7)] == "from 'walker_${legs}' with legs=4"


def test_a_count_past_the_most_parts_of_a_design_is_one_located_problem():
    written, problems = expanded(WALKER, legs=400_000)
    assert written is None
    assert problems == ["walker.yaml:10:12: a repeat's 'count' is 400000 (from '${legs}'); at most 400 "
                        "(the most parts a design may have)"]


def test_a_name_that_is_no_parameter_nor_index_is_located_at_its_use():
    written, problems = expanded(WALKER.replace("${90 * i}", "${90 * j}"), legs=4)
    assert written is None
    assert set(problems) == {"walker.yaml:16:15: '${90 * j}' uses 'j', which is not a parameter or a "
                             "repeat index; defined: i, legs"}


def test_family_syntax_is_a_repeat_or_a_template_outside_what_is_kept_as_written():
    data, _ = load_yaml(WALKER, "walker.yaml")
    assert has_family_syntax(data)
    assert not has_family_syntax({"name": "x", "description": "${x}", "parts": {"a": "spine"}})
    assert has_family_syntax({"name": "x", "parts": {"a_${k}": "spine"}})  # in a key too
    assert has_family_syntax({"name": "x", "assemblies": {"leg": {"repeat": []}}})
