"""The command line's own modules, each on what it does: the console's streams and its one JSON
document, what every command reads from its arguments, the parser's commands, ``show``'s table
and ``learn``'s eq. (7) table."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import pytest
from conftest import compiled

from modkit.cli.common import family_settings, parameters_text, run_folder
from modkit.cli.console import Console
from modkit.cli.design_commands import limb_rows
from modkit.cli.parser import DESIGN, parser
from modkit.cli.run_commands import limb_table
from modkit.errors import DesignError


def test_the_console_prints_by_verbosity_and_keeps_stdout_for_the_document(capsys):
    quiet = Console(-1)
    quiet.info("results")
    quiet.error("an error")
    assert capsys.readouterr() == ("", "an error\n")
    doc = Console(1, document_mode=True)
    doc.info("for people")
    doc.detail("details")
    doc.document({"k": [1, 2]})
    out, err = capsys.readouterr()
    assert json.loads(out) == {"k": [1, 2]} and err == "for people\ndetails\n"
    with pytest.raises(RuntimeError, match="second JSON document"):
        doc.document({})


def test_a_command_that_fails_before_its_document_prints_one_saying_so(capsys):
    out = Console(0, document_mode=True)
    out.error("design.yaml:3:1: no part 'x'")
    assert out.failed("run", 1) == 1
    printed, _ = capsys.readouterr()
    assert json.loads(printed) == {"command": "run", "exit": 1, "errors": ["design.yaml:3:1: no part 'x'"]}
    assert Console(0, document_mode=True).failed("run", 0) == 0 and capsys.readouterr().out == ""


def test_the_arguments_name_the_family_member_and_the_run_folder():
    assert family_settings(SimpleNamespace(settings=["legs=6", "leg=long"])) == {"legs": "6", "leg": "long"}
    with pytest.raises(DesignError):
        family_settings(SimpleNamespace(settings=["legs"]))
    robot = compiled("quadruped")
    assert run_folder(SimpleNamespace(output=None), robot) == Path("runs") / "quadruped"
    assert run_folder(SimpleNamespace(output="here"), robot) == Path("here")
    assert parameters_text(SimpleNamespace(parameters=(("legs", 6), ("leg", "leg")))) == "legs=6, leg=leg"


def test_the_parser_has_every_command_and_each_design_argument_says_what_it_takes():
    p = parser()
    sub = next(a for a in p._actions if a.dest == "command")
    assert list(sub.choices) == ["compile", "render", "validate", "show", "view", "learn", "walk", "run",
                                 "experiment", "reproduce", "sweep", "robot", "export", "search", "parts",
                                 "designs"]
    for name in ("show", "learn", "walk", "run"):
        design = next(a for a in sub.choices[name]._actions if a.dest == "design")
        assert design.help == DESIGN
    args = p.parse_args(["walk", "quadruped", "--init=-1,0,0,0", "--fixed", "trot"])
    assert (args.init, args.fixed, args.coefficients) == ("-1,0,0,0", "trot", "learned")


def test_show_lists_every_servo_of_every_limb_with_its_role_and_sign():
    m = compiled("quadruped").limb_map
    rows = limb_rows(m)
    assert len(rows) == sum(len(l.servos) for l in m.limbs) == 8
    for limb in m.limbs:
        roles = {r[2]: r[3] for r in rows if r[0] == limb.label}
        assert roles == {limb.lift: "lift", limb.swing: "swing"}
    assert {r[4] for r in rows} <= {"+1", "-1"}


def test_learns_table_says_eq_7_and_the_own_cell_against_the_best_other():
    result = SimpleNamespace(motors=("hip", "knee", "spine"), structural_limb=("R1", "R1", None),
                             assigned_limb=("R1", "L1", None), agreement=(True, False, None),
                             own_cell_margin=(1.5, 0.8, math.nan))
    lines = limb_table(result).splitlines()
    assert lines[0].split() == ["motor", "limb", "(map)", "limb", "(eq.", "7)", "agree", "own", "/",
                                "best", "other"]
    assert lines[2].split() == ["hip", "R1", "R1", "yes", "150", "%"]
    assert lines[3].split() == ["knee", "R1", "L1", "no", "80", "%"]
    assert lines[4].split() == ["spine", "-", "body", "-", "-"]


def test_ctrl_c_while_the_parser_is_built_ends_the_command_with_one_line(monkeypatch, capsys):
    """Building the parser imports every command's options, before the command's own handlers
    are in place: a Ctrl-C then is exit 130 and one line, not a traceback (seen once in a full
    suite under load, the interrupt landing in modkit.cli.experiment's import)."""
    import modkit.cli.commands as commands
    from modkit.signals import INTERRUPTED_STARTING

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(commands, "parser", interrupted)
    assert commands.main(["designs"]) == 130
    assert capsys.readouterr().err == INTERRUPTED_STARTING + "\n"
