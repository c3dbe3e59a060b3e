"""Design families: ``parameters:``, ``${...}`` and ``repeat:`` resolve into the member that
``--set`` picks, keeping the types of substituted values and the places they were written; a
design without them reads exactly as before; every mistake is one located message."""

from __future__ import annotations

import dataclasses
import json
import re

import pytest
from conftest import DESIGNS, REPO

from modkit.cli import main
from modkit.design import dsl
from modkit.design.dsl import design_parameters, design_to_yaml, load_design, parse_design
from modkit.design.expressions import MAX_EXPRESSION, ExpressionError, evaluate, substitute
from modkit.design.family import ParameterKind, settings_from_arguments
from modkit.design.graph import MAX_PARTS, Design, FamilyMember
from modkit.digest import digest
from modkit.errors import DesignError
from modkit.export.compiler import compile_design
from modkit.io.yamlsource import load_yaml
from modkit.shipped import shipped_designs

FAMILY = REPO / "tests" / "data" / "family.yaml"
TEXT = FAMILY.read_text()
GUIDE = (REPO / "docs" / "designing.md").read_text()


def problems_of(text: str, settings=None, file: str = "family.yaml") -> list:
    with pytest.raises(DesignError) as info:
        parse_design(text, file, settings)
    return [p for p in info.value.problems if p.is_error]


def where(text: str, piece: str) -> str:
    """line:column in ``text`` of the first ``piece``, written ``before|piece`` to find it after
    ``before``."""
    before, _, piece = piece.rpartition("|")
    at = text.index(before + piece) + len(before)
    line = text.count("\n", 0, at) + 1
    return f"{line}:{at - (text.rfind(chr(10), 0, at) + 1) + 1}"


def changed(old: str, new: str) -> str:
    assert TEXT.count(old) == 1, old
    return TEXT.replace(old, new)


def connections(design: Design) -> list[tuple[str, str, int]]:
    return [(str(c.a), str(c.b), c.turn) for c in design.connections]


# --- substitution ------------------------------------------------------------------------

def test_a_whole_template_keeps_the_type_of_its_value_and_a_longer_string_is_written_into():
    names = {"t": 90, "legs": 6, "kind": "leg_mirrored", "r": 0.05}
    assert substitute("${t}", names) == 90 and type(substitute("${t}", names)) is int
    assert substitute("${t / 2}", names) == 45.0 and type(substitute("${t / 2}", names)) is float
    assert substitute("${kind}", names) == "leg_mirrored"
    assert substitute("leg_${legs - 1}", names) == "leg_5"
    assert substitute("printed_ring(ports=${legs})", names) == "printed_ring(ports=6)"
    assert substitute("printed_ring(ports=${legs}, radius=${r})", names) == \
        "printed_ring(ports=6, radius=0.05)"
    assert substitute("${legs}${legs}", names) == "66"  # two templates: a string
    assert substitute("no template $ here {}", names) == "no template $ here {}"
    assert evaluate("(legs + 1) % 4 * -2 // 3", names) == ((6 + 1) % 4 * -2) // 3
    assert evaluate("7 / 2", {}) == 3.5 and evaluate("7 // 2", {}) == 3 and evaluate("+-3", {}) == -3


@pytest.mark.parametrize("expression,code", [
    ("__import__('os').system('true')", "expression-not-allowed"),
    ("().__class__", "expression-not-allowed"),
    ("legs.real", "expression-not-allowed"),
    ("legs if legs else 1", "expression-not-allowed"),
    ("legs ** 2", "expression-not-allowed"),
    ("legs < 2", "expression-not-allowed"),
    ("lambda: 1", "expression-not-allowed"),
    ("[legs]", "expression-not-allowed"),
    ("'text'", "expression-not-allowed"),
    ("True", "expression-not-allowed"),
    ("1j", "expression-not-allowed"),
    ("legs +", "expression-syntax"),
    ("", "expression-syntax"),
    ("legs\0", "expression-syntax"),
    ("(" * 150 + "1" + ")" * 150, "expression-too-large"),
    ("legz", "undefined-name"),
    ("legs // (legs - 6)", "division-by-zero"),
    ("legs % 0", "division-by-zero"),
    ("kind * 2", "not-a-number"),
    ("-kind", "not-a-number"),
    ("1000000000 * 1000000000", "expression-too-large"),
    ("1e308 * 10", "expression-too-large"),
    ("9" * 20, "expression-too-large"),
])
def test_only_arithmetic_over_names_and_numbers_is_evaluated(expression, code):
    with pytest.raises(ExpressionError) as info:
        evaluate(expression, {"legs": 6, "kind": "leg"})
    assert info.value.code == code, info.value.message
    assert len(info.value.message) < 400


def test_an_expression_may_not_be_longer_than_its_limit():
    with pytest.raises(ExpressionError) as info:
        evaluate("1 + " * MAX_EXPRESSION + "1", {})
    assert info.value.code == "expression-too-large" and str(MAX_EXPRESSION) in info.value.message


# --- members ------------------------------------------------------------------------------

def test_the_default_member_repeats_its_legs_and_its_cells():
    design = load_design(FAMILY)
    assert isinstance(design, FamilyMember) and design.name == "family_4"
    assert design.parameters == (("legs", 4), ("femur", "beam_80"), ("cells", 1), ("splay", 180),
                                 ("scale", 1.0))
    names = [p.name for p in design.parts]
    assert names[0] == "body" and [n for n in names if n.endswith(".hip")] == \
        [f"leg_{i}.hip" for i in range(4)]
    assert [n for n in names if ".cell_" in n] == [f"leg_{i}.cell_0" for i in range(4)]
    body = [c for c in connections(design) if c[0].startswith("body.")]
    assert body == [(f"body.p{2 * i}", f"leg_{i}.hip.bottom", 180) for i in range(4)]
    assert all(type(c.turn) is int for c in design.connections)
    assert ("leg_0.ankle_hub.px", "leg_0.cell_0.top", 0) in connections(design)
    assert ("leg_0.cell_0.bottom", "leg_0.foot.mount", 0) in connections(design)
    assert {design.part(f"leg_{i}.femur").part_type for i in range(4)} == {"beam_80"}
    assert [o.servo for o in design.overrides] == ["leg_0.hip", "leg_2.hip"]


def test_settings_pick_a_member_converted_by_each_parameters_type():
    design = load_design(FAMILY, {"legs": "8", "cells": "2", "femur": "beam_40", "scale": "1.5"})
    assert design.name == "family_8"
    assert dict(design.parameters) == {"legs": 8, "femur": "beam_40", "cells": 2, "splay": 180,
                                       "scale": 1.5}
    assert type(dict(design.parameters)["scale"]) is float
    body = [c for c in connections(design) if c[0].startswith("body.")]
    assert body == [(f"body.p{i}", f"leg_{i}.hip.bottom", 180) for i in range(8)]
    assert [p.name for p in design.parts if p.name.startswith("leg_7.cell")] == \
        ["leg_7.cell_0", "leg_7.cell_1"]
    assert ("leg_7.cell_0.bottom", "leg_7.cell_1.top", 0) in connections(design)
    assert ("leg_7.cell_1.bottom", "leg_7.foot.mount", 0) in connections(design)
    assert {design.part(f"leg_{i}.femur").part_type for i in range(8)} == {"beam_40"}
    assert [o.servo for o in design.overrides] == ["leg_0.hip", "leg_4.hip"]
    assert len(design.parts) == 1 + 8 * 8


def test_members_compile_with_their_own_limbs_and_load_cells():
    four, eight = compile_design(load_design(FAMILY)), compile_design(load_design(FAMILY, {"legs": "8"}))
    assert len(four.limb_map.limbs) == 4 and len(eight.limb_map.limbs) == 8
    two_cells = compile_design(load_design(FAMILY, {"cells": "2"}))
    assert len(two_cells.limb_map.load_cells) == 8 and len(four.limb_map.load_cells) == 4


def test_a_member_records_its_values_and_differs_from_every_other_member():
    default = load_design(FAMILY)
    assert load_design(FAMILY, {"legs": "4", "scale": "1"}) == default  # the defaults, given
    same_build = load_design(FAMILY, {"scale": "2"})  # built alike: scale is read by no part
    assert same_build.parts == default.parts and same_build.connections == default.connections
    assert same_build != default and digest(same_build) != digest(default)
    assert digest(load_design(FAMILY, {"legs": "8"})) != digest(default)
    flat = design_to_yaml(same_build)
    assert "scale:" in flat and "${" not in flat and "repeat" not in flat
    assert parse_design(flat, "<flat>") == same_build  # the flat YAML says which member it is
    with pytest.raises(DesignError) as info:  # and is only that member
        parse_design(flat, "<flat>", {"scale": "1.0"})
    assert "is not one of its values: 2" in str(info.value)


def test_a_member_survives_being_replaced_and_keeps_its_values():
    member = load_design(FAMILY, {"legs": "8"})
    renamed = dataclasses.replace(member, name="other")
    assert isinstance(renamed, FamilyMember) and renamed.parameters == member.parameters


@pytest.mark.parametrize("name", DESIGNS)
def test_a_design_without_parameters_reads_as_before(name):
    """The family layer passes a design without parameters, ${} or repeats through untouched: the
    same Design as the reader alone makes, not a member, so its digest is what it was."""
    path = shipped_designs()[name]
    design = load_design(path)
    data, source = load_yaml(path.read_text(), str(path))
    alone = dsl._read(data, source, dsl.Reader(source, []), str(path))
    assert type(design) is Design and design.parameters == ()
    assert design == alone and digest(design) == digest(alone)
    assert "parameters" not in {f.name for f in dataclasses.fields(Design)}  # digests unchanged
    assert "parameters" not in design_to_yaml(design)


def test_a_repeat_without_parameters_counts_from_a_number():
    text = ("name: pair\nroot: body\nparts: {body: spine_round}\nrepeat:\n  - for: i\n    count: 2\n"
            "    parts: {\"hip_${i}\": ax12a}\n    connections:\n"
            "      - {from: \"body.p${i}\", to: \"hip_${i}.bottom\"}\n")
    design = parse_design(text)
    assert type(design) is Design and [p.name for p in design.parts] == ["body", "hip_0", "hip_1"]
    assert connections(design) == [("body.p0", "hip_0.bottom", 0), ("body.p1", "hip_1.bottom", 0)]


def test_a_description_and_the_parameters_are_kept_as_written():
    data_description = "legs=${legs} is not substituted here (a description is kept as written)"
    assert data_description in TEXT
    load_design(FAMILY)  # a ${} in the description is no error even where it would be one
    parse_design(changed("description: legs=${legs}", "description: ${no_such_name}"), "family.yaml")


RING = """name: ring_${legs}
parameters:
  legs: {type: int, default: 6, values: [5, 6]}
root: body
assemblies:
  leg:
    parts: {hip: ax12a, knee: ax12a, knee_hub: hub, femur: beam_40, ankle_hub: hub, cell: load_cell,
            foot: foot}
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
    servos:
      hip: {role: swing}
parts:
  body: printed_ring(ports=${legs})
repeat:
  - for: i
    count: ${legs}
    parts:
      leg_${i}: leg
    connections:
      - from: body.p${i}
        to: leg_${i}.mount
        turn: 180
"""


def test_a_printed_part_type_takes_its_arguments_from_the_parameters():
    for legs in (5, 6):
        design = parse_design(RING, "ring.yaml", {"legs": str(legs)})
        assert design.part("body").part_type == f"printed_ring(ports={legs})"
        assert len([p for p in design.parts if p.name.endswith(".hip")]) == legs


def test_every_member_of_a_family_on_a_printed_ring_compiles():
    for legs in (5, 6):
        c = compile_design(parse_design(RING, "ring.yaml", {"legs": str(legs)}))
        assert c.name == f"ring_{legs}" and len(c.limb_map.limbs) == legs


# --- design_parameters ---------------------------------------------------------------------

def test_design_parameters_lists_the_family_from_its_file_or_its_text():
    found = design_parameters(FAMILY)
    assert [p.name for p in found] == ["legs", "femur", "cells", "splay", "scale"]
    legs, femur, cells, _, scale = found
    assert (legs.kind, legs.default, legs.values, legs.description) == \
        (ParameterKind.INT, 4, (4, 8), "legs round the body")
    assert (femur.kind, femur.values) == (ParameterKind.STRING, ("beam_40", "beam_80"))
    assert (cells.low, cells.high, cells.values) == (1, 2, None)
    assert (scale.kind, scale.default, scale.low, scale.high) == (ParameterKind.FLOAT, 1.0, 0.5, 2.0)
    assert str(legs.location) == f"{FAMILY}:{where(TEXT, 'legs: {type')}"
    assert design_parameters(text=TEXT) == found
    assert design_parameters(shipped_designs()["quadruped"]) == ()
    with pytest.raises(DesignError):
        design_parameters(text=changed("default: 4, values", "default: 5, values"))
    with pytest.raises(TypeError):
        design_parameters()


# --- located problems -------------------------------------------------------------------

@pytest.mark.parametrize("old,new,code,at,words", [
    ("count: ${legs}", "count: ${legz}", "undefined-name", "${legz}",
     ["'legz'", "did you mean 'legs'", "cells, femur, legs, scale, splay"]),
    ("count: ${legs}", "count: ${legs +}", "expression-syntax", "${legs +}", ["not an expression"]),
    ("count: ${legs}", "count: ${legs // (cells - 1)}", "division-by-zero", "${legs //",
     ["divides by zero", "4 // 0"]),
    ("count: ${legs}", "count: ${legs / 2}", "bad-repeat", "${legs / 2}",
     ["non-negative integer, not 2.0", "from '${legs / 2}'"]),
    ("count: ${legs}", "count: -1", "bad-repeat", "count: |-1", ["non-negative integer, not -1"]),
    ("count: ${legs}", "count: ${legs * 1000}", "bad-repeat", "${legs * 1000}",
     ["4000", f"at most {MAX_PARTS}"]),
    ("count: ${legs}", "count: six", "bad-repeat", "count: |six", ["not 'six'"]),
    ("default: 4, values", "default: 5, values", "invalid-default", "default: |5, values",
     ["default of parameter 'legs', 5, is not one of its values: 4, 8"]),
    ("default: 1, range", "default: 3, range", "invalid-default", "default: |3, range",
     ["outside its range, 1 to 2"]),
    ("femur: {type: string, default: beam_80", "femur: {type: string, default: 80",
     "invalid-default", "default: |80, values", ["must be a string"]),
    ("{type: int, default: 180, values: [180]}", "{type: int, default: 180, values: [180], range: [0, 1]}",
     "bad-parameter", "range: [0, 1]", ["both 'values' and 'range'"]),
    ("{type: int, default: 1, range: [1, 2]", "{type: int, default: 1, range: [2, 1]",
     "bad-parameter", "range: |[2, 1]", ["write the lowest first"]),
    ("legs: {type: int,", "legs: {type: integer,", "invalid-choice", "type: |integer",
     ["did you mean 'int'"]),
    ("  scale: {type: float", "  sc-ale: {type: float", "bad-name", "sc-ale", ["'-'", "use '_'"]),
    ("  - for: i", "  - for: legs", "bad-repeat", "for: |legs", ["already a parameter"]),
    ("  - for: i", "  - for: i\n    repeat: []", "repeat-in-repeat", "repeat: []",
     ["a repeat inside a repeat is not supported"]),
    ("      leg_${i}: leg", "      leg_${i // 2}: leg", "duplicate-key", "leg_${i // 2}",
     ["'leg_0' appears twice", "two copies of its repeat"]),
    ("      leg_${i}: leg", "      leg_${i / 2}: leg", "bad-name", "leg_${i / 2}",
     ["'leg_0.0'", "from 'leg_${i / 2}' with i=0..3"]),
    ("        turn: ${splay}", "        turn: ${splay / 2}", "wrong-type", "${splay / 2}",
     ["must be an integer", "from '${splay / 2}' = 90.0 with splay=180"]),
])
def test_every_mistake_in_a_family_is_one_message_where_it_was_written(old, new, code, at, words):
    text = changed(old, new)
    found = [p for p in problems_of(text) if p.code == code]
    assert found, [str(p) for p in problems_of(text)]
    p = found[0]
    assert str(p.location) == f"family.yaml:{where(text, at)}", str(p)
    for w in words:
        assert w in p.message, p.message


@pytest.mark.parametrize("settings,code,words", [
    ({"legs": "six"}, "invalid-setting", ["'six' for parameter 'legs' must be an integer (one of 4, 8)"]),
    ({"legs": "6"}, "invalid-setting", ["'6' for parameter 'legs' is not one of its values: 4, 8"]),
    ({"legs": "4.0"}, "invalid-setting", ["must be an integer"]),
    ({"cells": "3"}, "invalid-setting", ["outside its range, 1 to 2"]),
    ({"scale": "nan"}, "invalid-setting", ["must be a number"]),
    ({"scale": "x" * 5000}, "invalid-setting", ["5000 characters"]),
    ({"lges": "8"}, "unknown-parameter", ["has no parameter 'lges' (did you mean 'legs'?)",
                                          "its parameters: cells, femur, legs, scale, splay"]),
])
def test_a_bad_setting_is_located_on_the_command_line(settings, code, words):
    [p] = problems_of(TEXT, settings)
    name, text = next(iter(settings.items()))
    assert p.code == code and p.location.file.startswith(f"--set {name}=") and p.location.line is None
    assert len(str(p)) < 300
    for w in words:
        assert w in p.message, p.message


def test_the_command_line_form_of_a_setting_is_checked():
    assert settings_from_arguments(["legs=8", "femur=beam_40", "note=a=b"]) == \
        {"legs": "8", "femur": "beam_40", "note": "a=b"}
    for bad, words in ((["legs"], "expected NAME=VALUE"), (["=8"], "expected NAME=VALUE"),
                       (["legs=4", "legs=8"], "set twice")):
        with pytest.raises(DesignError) as info:
            settings_from_arguments(bad)
        [p] = info.value.problems
        assert words in p.message and str(p.location) == f"--set {bad[-1]}"


def test_a_setting_for_a_design_of_no_family_says_it_has_none():
    [p] = problems_of(shipped_designs()["quadruped"].read_text(), {"legs": "6"}, "quadruped.yaml")
    assert p.code == "unknown-parameter" and "quadruped.yaml has no parameter 'legs'" in p.message
    assert "it declares none" in p.message


def test_a_value_a_template_makes_is_checked_where_the_template_was_written():
    text = changed("values: [beam_40, beam_80]", "values: [beam_40, beam_80, beam_99]")
    with pytest.raises(DesignError) as info:
        compile_design(parse_design(text, "family.yaml", {"femur": "beam_99"}))
    unknown = [p for p in info.value.problems if p.code == "unknown-part-type"]
    assert unknown and "'beam_99'" in str(unknown[0])
    assert str(unknown[0].location) == f"family.yaml:{where(text, '${femur}')}"
    text = changed("to: leg_${i}.mount", "to: leg_${i}.mounts")
    with pytest.raises(DesignError) as info:
        compile_design(parse_design(text, "family.yaml"))
    unknown = [p for p in info.value.problems if p.code == "unknown-part"]  # the alias leg_0.mounts
    assert len(unknown) == 4 and "connection names part 'leg_0'" in unknown[0].message
    assert {str(p.location) for p in unknown} == {f"family.yaml:{where(text, 'from: body.p')}"}


def test_repeats_cannot_make_a_design_too_large():
    many = "\n".join(f"      p{k}_${{i}}: hub" for k in range(300))
    text = ("name: big\nroot: body\nparts: {body: spine}\nrepeat:\n  - for: i\n    count: 400\n"
            f"    parts:\n{many}\n")
    [p] = problems_of(text)
    assert p.code == "too-large" and str(p.location) == f"family.yaml:{where(text, '400')}"
    text = ("name: big\nroot: body\nparts: {body: spine}\nrepeat:\n  - for: i\n    count: 400\n"
            "    parts: {\"a_${i}\": hub, \"b_${i}\": hub}\n")
    [p] = problems_of(text)
    assert p.code == "too-many-parts" and "801 parts" in p.message


# --- the command line ----------------------------------------------------------------------

def test_show_set_shows_that_member(capsys):
    assert main(["show", str(FAMILY), "--set", "legs=8", "--set", "cells=2"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("family_8: 8 limbs, 16 servos")
    assert "parameters: legs=8, femur=beam_80, cells=2, splay=180, scale=1.0" in out
    assert re.search(r"leg_7\.hip", out)
    assert main(["show", str(FAMILY), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["parameters"] == {"legs": 4, "femur": "beam_80", "cells": 1, "splay": 180, "scale": 1.0}
    assert main(["show", "quadruped", "--json"]) == 0
    assert "parameters" not in json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("argv,start", [
    (["--set", "legs=six"], "--set legs=six: 'six' for parameter 'legs' must be an integer"),
    (["--set", "legs"], "--set legs: expected NAME=VALUE"),
    (["--set", "lges=8"], "--set lges=8: "),
    (["--set", "legs=4", "--set", "legs=8"], "--set legs=8: parameter 'legs' is set twice"),
])
@pytest.mark.parametrize("command", ["show", "validate", "compile", "render", "learn", "walk", "run"])
def test_a_bad_set_is_one_message_and_exit_1_on_every_command_that_reads_a_design(
        capsys, tmp_path, command, argv, start):
    extra = ["-o", str(tmp_path / "out")] if command in ("compile", "learn", "walk", "run") else []
    if command == "render":
        extra = ["-o", str(tmp_path / "out.png")]
    code = main([command, str(FAMILY), *argv, *extra])
    err = capsys.readouterr().err
    lines = [l for l in err.splitlines() if l.strip()]
    assert code == 1 and "Traceback" not in err
    assert lines[0].startswith(start), err
    assert len(lines) <= 2  # validate adds its count of errors for the file
    assert not (tmp_path / "out").exists() and not (tmp_path / "out.png").exists()


def test_experiment_takes_set_too(capsys, tmp_path):
    code = main(["experiment", "init", str(FAMILY), "--set", "legs=6", "-o", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 1 and err.startswith("--set legs=6: '6' for parameter 'legs' is not one of")


def test_validate_sets_every_design_it_is_given(capsys):
    assert main(["validate", str(FAMILY), "--set", "legs=8"]) == 0
    assert main(["validate", str(FAMILY), "quadruped", "--set", "legs=8"]) == 1
    err = capsys.readouterr().err
    assert "--set legs=8: " in err and "quadruped.yaml has no parameter 'legs'" in err


# --- the guide's family -------------------------------------------------------------------

def guide_family() -> str:
    return re.search(r"<!-- family: radial -->\n```yaml\n(.*?)```", GUIDE, re.S).group(1)


def test_every_member_of_the_guides_family_compiles():
    text = guide_family()
    legs, femur = design_parameters(text=text, file="radial.yaml")
    for n in legs.values:
        for f in femur.values:
            c = compile_design(parse_design(text, "radial.yaml", {"legs": str(n), "femur": str(f)}))
            assert c.name == f"radial_{n}" and len(c.limb_map.limbs) == n
            assert {p.part_type for p in c.robot.design.parts if p.name.endswith(".femur")} == {f}


def test_the_messages_the_guides_family_section_quotes_are_modkits():
    quoted = [l for l in GUIDE.splitlines() if l.startswith("--set ")]
    assert len(quoted) == 2
    for line in quoted:
        argument = line.split(": ")[0].removeprefix("--set ")
        name, _, value = argument.partition("=")
        [p] = problems_of(guide_family(), {name: value}, "radial.yaml")
        assert str(p) == line


def test_the_guide_shows_the_cli_the_family_section_names(capsys, tmp_path):
    path = tmp_path / "radial.yaml"
    path.write_text(guide_family())
    assert main(["show", str(path), "--set", "legs=8"]) == 0
    assert "parameters: legs=8, femur=beam_80" in capsys.readouterr().out
    assert "parameters: legs=8, femur=beam_80" in GUIDE


def test_hostile_substitutions_are_refused_quickly_and_located():
    # a long string of ${} that make nothing: refused by its own length, before any is evaluated
    base = (REPO / "designs" / "quadruped_yaw_hip.yaml").read_text()  # its body is a 'spine'
    declared = "name: quadruped_yaw_hip\nparameters:\n  s: {type: string, default: ''}"
    family = base.replace("name: quadruped_yaw_hip", declared, 1)
    long = family.replace("  body: spine\n", '  body: "spine' + "${s}" * 30000 + '"\n', 1)
    with pytest.raises(DesignError) as info:
        parse_design(long, "long.yaml")
    (problem,) = info.value.problems
    assert problem.code == "expression-too-large" and "longer than 1000 characters" in problem.message
    assert problem.location.line == long.splitlines().index(next(
        line for line in long.splitlines() if line.startswith('  body: "spine'))) + 1
    # an anchor of many ${} written out again by hundreds of aliases: a budget of evaluations
    anchor = "x${s}" * 200
    lines = ["name: q", "parameters:", "  s: {type: string, default: ''}", "root: body",
             f'parts: {{body: &a "{anchor}"}}', "connections:"] + ["  - {from: *a, to: *a}"] * 500
    with pytest.raises(DesignError) as info:
        parse_design("\n".join(lines), "aliases.yaml")
    (problem,) = info.value.problems
    assert problem.code == "too-large" and "200,000 to evaluate" in problem.message


@pytest.mark.parametrize("pairs", [2, 3, 4, 5])
def test_every_member_of_the_shipped_legged_family_compiles_mirror_symmetric(pairs):
    family = REPO / "designs" / "families" / "legged.yaml"
    assert [p.name for p in design_parameters(family)] == ["pairs", "femur"]
    for femur in ("beam_40", "beam_80"):
        c = compile_design(load_design(family, {"pairs": str(pairs), "femur": femur}))
        assert c.name == f"legged_{2 * pairs}_{femur}" and c.warnings == ()
        assert c.limb_map.labelling == "sides"
        assert sorted(l.label for l in c.limb_map.limbs) == sorted(
            f"{side}{i}" for side in "RL" for i in range(1, pairs + 1))
        assert c.robot.design.parameters == (("pairs", pairs), ("femur", femur))
