"""Messages a person can act on: did-you-mean for design names, one message per distinct
problem, YAML syntax errors on the line of the mistake, one error at a sub-assembly instance
left unconnected, help for every option, and output folders with the user's permissions."""

from __future__ import annotations

import argparse
import os
import re
from pathlib import Path

import pytest
import yaml

from modkit import DesignBuilder, PartInstance, SubAssembly
from modkit.cli import main
from modkit.cli.commands import parser
from modkit.design.graph import AssemblyConnection
from modkit.errors import DesignError, Problem, SourceLocation, deduplicated
from modkit.export.compiler import compile_design, validate
from modkit.io import yamlsource
from modkit.io.outputs import OutputFolder
from modkit.io.yamlsource import YamlSyntaxError, load_yaml
from modkit.shipped import resolve_design, shipped_designs

REPO = Path(__file__).resolve().parents[2]
# the yaw-hip quadruped's text: the tests below edit its part, port and connection names
QUADRUPED = (REPO / "designs" / "quadruped_yaw_hip.yaml").read_text()


def errors_of(capsys, *argv) -> list[str]:
    code = main(list(argv))
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    return err.splitlines()


def line_of(text: str, piece: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if piece in line)


# --- did you mean: design names ------------------------------------------------------------

def test_a_misspelt_shipped_design_is_suggested(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (line,) = errors_of(capsys, "compile", "hexapd", "-o", str(tmp_path / "out"))
    assert line.startswith("hexapd: cannot read a design: No such file or directory, and no shipped "
                           "design has this name (did you mean 'hexapod'?); shipped designs: ")
    shipped = line.split("shipped designs: ")[1].split(" (`modkit designs`)")[0].split(", ")
    assert {"hexapod", "quadruped", "quadruped_unequal"} <= set(shipped) and shipped == sorted(shipped)
    assert not (tmp_path / "out").exists()


def test_a_misspelt_design_file_is_suggested_from_its_folder(tmp_path, capsys):
    (tmp_path / "walker.yaml").write_text(QUADRUPED)
    (line,) = errors_of(capsys, "validate", str(tmp_path / "wlaker.yaml"))[:1]
    assert f"did you mean '{tmp_path / 'walker.yaml'}'?" in line


def test_validate_reports_each_unknown_design_and_checks_the_others(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["validate", "quadrupd", "quadruped", "zzzz"])
    captured = capsys.readouterr()
    assert code == 1
    assert "did you mean 'quadruped'?" in captured.err and "zzzz: cannot read a design" in captured.err
    assert "quadruped.yaml: ok" in captured.out


def test_a_file_or_a_shipped_name_resolves_as_before(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert resolve_design("quadruped") == shipped_designs()["quadruped"]
    (tmp_path / "quadruped").write_text("mine")  # a file of that name comes first
    assert resolve_design("quadruped") == Path("quadruped")
    with pytest.raises(DesignError) as info:
        resolve_design("nothing/like/it.yaml")
    assert info.value.problems[0].code == "unknown-design"


# --- one message per distinct problem -----------------------------------------------------

def test_a_bad_part_type_in_a_sub_assembly_used_four_times_is_one_message(tmp_path, capsys):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("femur: beam_40", "femur: beam_4O"))
    where = f"{design}:{line_of(design.read_text(), 'beam_4O')}:14: "
    for command in (["compile", str(design), "-o", str(tmp_path / "out")], ["validate", str(design)]):
        lines = [l for l in errors_of(capsys, *command) if "error(s)" not in l]
        assert len(lines) == 1, lines
        assert lines[0].startswith(where + "part 'leg_fl.femur': unknown part type 'beam_4O' (did you "
                                   "mean 'beam_40'?)")
        assert lines[0].endswith("(reported once for the 4 uses of this line by sub-assembly instances)")
    with pytest.raises(DesignError) as info:  # the error's own problems, for programs
        compile_design(design)
    assert len(info.value.problems) == 1


def test_two_different_mistakes_on_one_line_stay_two(tmp_path):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("{from: knee.horn, to: knee_hub.nx}",
                                        "{from: knee.hron, to: knee_hub.nxx}", 1))  # in lower_leg
    problems = [p for p in validate(design) if p.code == "unknown-port"]
    assert len(problems) == 2, problems  # each for both instances of lower_leg, leg_fl and leg_rr
    assert all("reported once for the 2 uses of this line" in p.message for p in problems)
    assert {re.search(r"no port '(\w+)'", p.message)[1] for p in problems} == {"hron", "nxx"}


def test_deduplicated_keeps_problems_without_a_line_apart():
    a = Problem("unknown-part-type", "part 'leg_a.x': unknown part type 'q'", None)
    b = Problem("unknown-part-type", "part 'leg_b.x': unknown part type 'q'", None)
    at = SourceLocation("d.yaml", 3, 5)
    same = [Problem(p.code, p.message, at) for p in (a, b)]
    assert deduplicated([a, b]) == [a, b]
    assert len(deduplicated(same)) == 1
    assert deduplicated([a, a]) == [a]  # identical to the letter: once, unchanged


# --- YAML syntax errors on the line of the mistake ------------------------------------------

PARSERS = [yaml.SafeLoader] + ([yaml.CSafeLoader] if hasattr(yaml, "CSafeLoader") else [])


@pytest.fixture(params=PARSERS, ids=lambda p: p.__name__)
def parser_class(request, monkeypatch):
    monkeypatch.setattr(yamlsource, "_PARSER", request.param)
    return request.param


@pytest.mark.parametrize("text, where, noticed", [
    # an unclosed '{': PyYAML notices at the next line; the mistake is the '{' (its context_mark)
    ("a:\n  - {x: 1, y: 2\n  - {x: 3}\n", (2, 5), "noticed at line 3, column 5"),
    ("a: [1, 2\nb: 3\n", (1, 4), "noticed at line 2"),
    ('name: "quad\nforward: +x\n', (1, 7), "noticed at line 3"),  # an unclosed quote
    ("parts:\n  body: spine\n  hip ax12a\n", (3, 3), "noticed at line 4"),  # a key without ':'
    # the problem_mark is right when the context is a block: the enclosing mapping's start
    ("parts:\n    body: spine\n  hip: ax12a\n", (3, 3), None),
    ("parts:\n  body: spine\n    hip: ax12a\n", (3, 8), None),
    ("a: {x: 1]\n", (1, 9), None),  # on one line, the problem's own column is the closer one
])
def test_a_syntax_error_points_at_the_line_of_the_mistake(parser_class, text, where, noticed):
    with pytest.raises(YamlSyntaxError) as info:
        load_yaml(text, "x.yaml")
    problem = info.value.problem
    assert problem.code == "yaml-syntax" and problem.location == SourceLocation("x.yaml", *where)
    assert (noticed in problem.message) if noticed else ("noticed" not in problem.message)


def test_the_syntax_error_of_a_design_is_on_its_line(tmp_path, capsys):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("to: hip_fl.bottom, turn: 180}", "to: hip_fl.bottom, turn: 180"))
    (line, _) = errors_of(capsys, "validate", str(design))
    assert line.startswith(f"{design}:{line_of(QUADRUPED, 'to: hip_fl.bottom')}:5: YAML syntax error: "
                           "did not find expected ',' or '}'")


# --- a sub-assembly instance left unconnected: one error, at the instance --------------------

def test_a_dropped_connection_of_an_instance_is_one_error_at_the_instance(tmp_path, capsys):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("  - {from: hip_fr.horn, to: leg_fr.mount, turn: 270}\n", ""))
    for command in (["compile", str(design), "-o", str(tmp_path / "out")], ["validate", str(design)]):
        lines = [l for l in errors_of(capsys, *command) if "error(s)" not in l]
        assert lines == [f"{design}:{line_of(QUADRUPED, 'leg_fr: lower_leg_mirrored')}:11: part 'leg_fr' "
                         "(assembly 'lower_leg_mirrored') is not connected to the root 'body'; no "
                         "connection names it: connect one of its ports (mount) to the robot"]


def test_a_part_cut_off_with_an_instance_names_both(tmp_path):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("  - {from: body.right_front, to: hip_fr.bottom, turn: 180}\n", ""))
    problems = validate(design)
    assert [(p.code, p.subject, p.location.line) for p in problems] == [
        ("disconnected", "hip_fr", line_of(QUADRUPED, "hip_fr: ax12a")),
        ("disconnected", "leg_fr", line_of(QUADRUPED, "leg_fr: lower_leg_mirrored"))]
    assert "joined only to leg_fr, not connected either" in problems[0].message


def test_a_built_design_with_an_unconnected_instance_is_one_error():
    leg = SubAssembly("leg", (PartInstance("hip", "ax12a"), PartInstance("knee", "ax12a"),
                              PartInstance("cell", "load_cell"), PartInstance("foot", "foot")),
                      (AssemblyConnection("hip.horn", "knee.left", 90),
                       AssemblyConnection("knee.horn", "cell.top"),
                       AssemblyConnection("cell.bottom", "foot.mount")),
                      (("mount", "hip.bottom"),))
    b = DesignBuilder("two_legs", root="body", root_type="spine")
    b.use("leg_a", leg)
    b.use("leg_b", leg)
    b.connect("body.left_front", "leg_a.mount", 180)
    with pytest.raises(DesignError) as info:
        compile_design(b.build())
    (problem,) = info.value.problems
    assert problem.code == "disconnected" and problem.subject == "leg_b"
    assert problem.message.startswith("sub-assembly 'leg_b' (4 parts: leg_b.cell, leg_b.foot, "
                                      "leg_b.hip, leg_b.knee) is not connected to the root 'body'")


def test_a_stray_part_is_still_its_own_error(tmp_path):
    design = tmp_path / "q.yaml"
    design.write_text(QUADRUPED.replace("  body: spine\n", "  body: spine\n  stray: hub\n"))
    (problem,) = validate(design)
    assert problem.code == "disconnected" and problem.subject == "stray"
    assert problem.location.line == line_of(QUADRUPED, "body: spine") + 1


# --- help for every option, a description for every command ---------------------------------

def _parsers(p: argparse.ArgumentParser, name: str = "modkit"):
    yield name, p
    for action in p._actions:
        if isinstance(action, argparse._SubParsersAction):
            for command, sub in action.choices.items():
                yield from _parsers(sub, f"{name} {command}")


def test_every_option_has_help_and_every_command_a_description():
    found = list(_parsers(parser()))
    assert len(found) > 10
    for name, p in found:
        assert p.description, f"`{name}` has no description"
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                continue
            what = "/".join(action.option_strings) or action.dest
            assert action.help and action.help != argparse.SUPPRESS, f"`{name} {what}` has no help"


def test_experiment_seed_and_coefficients_are_explained(capsys):
    with pytest.raises(SystemExit):
        main(["experiment", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--seed SEED fixes the sensor noise" in text
    assert "--coefficients learned|simple|FILE learned by twitching" in text


# --- output folders with the user's own permissions -----------------------------------------

@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_output_folders_and_files_get_the_umask_default(tmp_path, umask):
    previous = os.umask(umask)
    try:
        compiled_into = tmp_path / "new" / "deeper" / "build"  # three folders made
        assert main(["compile", "quadruped", "--no-picture", "-q", "-o", str(compiled_into)]) == 0
        with OutputFolder.claim(tmp_path / "run", "walk") as folder:
            folder.write_text("figures/inner/note.txt", "x")
    finally:
        os.umask(previous)
    folders = [tmp_path / "new", tmp_path / "new" / "deeper", compiled_into, compiled_into / "meshes",
               tmp_path / "run", tmp_path / "run" / "figures", tmp_path / "run" / "figures" / "inner"]
    assert {oct(d.stat().st_mode & 0o777) for d in folders} == {oct(0o777 & ~umask)}
    files = [p for p in (*compiled_into.rglob("*"), *(tmp_path / "run").rglob("*")) if p.is_file()]
    assert files and {oct(p.stat().st_mode & 0o777) for p in files} == {oct(0o666 & ~umask)}
