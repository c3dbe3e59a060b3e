"""The options several commands share (modkit/cli/options.py): ``--seed``, ``--duration``,
``--cycles`` and ``--workers`` declared once, each with its range (modkit/io/options.py) and its
default from the same constants the settings dataclasses take, so that every command that has
one means the same by it."""

from __future__ import annotations

import argparse

import pytest

from modkit.cli import options as cli_options
from modkit.cli.commands import parser
from modkit.controller.twitch import TwitchProtocol
from modkit.io import options as opt
from modkit.io.options import DEFAULT_SEED, TWITCH_CYCLES, WALK_SECONDS
from modkit.runs.request import LearningSettings, RunRequest
from modkit.runs.sweep import RunSettings, SweepError
from modkit.sim.walking import WalkSettings

# each shared option, and the commands that take it with the words they need besides
COMMANDS = {"walk": ["walk", "quadruped"], "run": ["run", "quadruped"], "learn": ["learn", "quadruped"],
            "experiment": ["experiment", "push", "quadruped"], "sweep": ["sweep", "quadruped"],
            "reproduce": ["reproduce"]}
SHARED = {"seed": ("walk", "run", "learn", "experiment"),
          "duration": ("walk", "run", "experiment", "sweep"),
          "cycles": ("learn", "sweep"),
          "workers": ("experiment", "sweep", "reproduce")}
DEFAULTS = {"seed": DEFAULT_SEED, "duration": WALK_SECONDS, "cycles": TWITCH_CYCLES, "workers": None}


def subparser(command: str) -> argparse.ArgumentParser:
    sub = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[command]


def action(command: str, dest: str) -> argparse.Action | None:
    return next((a for a in subparser(command)._actions if a.dest == dest), None)


def test_modkit_run_walks_as_long_as_a_walk_and_a_request_do_by_default():
    args = parser().parse_args(["run", "quadruped"])
    assert args.duration == WALK_SECONDS == WalkSettings().duration == RunRequest("quadruped").duration
    assert args.seed == DEFAULT_SEED == RunRequest("quadruped").seed == WalkSettings().seed


def test_the_twitch_cycles_are_the_protocols_the_requests_and_the_sweeps():
    assert TwitchProtocol().cycles == TWITCH_CYCLES == LearningSettings().cycles == RunSettings().cycles
    assert LearningSettings().protocol == TwitchProtocol()
    assert parser().parse_args(["learn", "quadruped"]).cycles == TWITCH_CYCLES
    assert RunSettings().duration == WALK_SECONDS


@pytest.mark.parametrize("dest", SHARED)
def test_every_command_with_a_shared_option_has_the_same_default_and_reads_it_alike(dest):
    for command in COMMANDS:  # the option is where it belongs and nowhere else
        assert (action(command, dest) is not None) == (command in SHARED[dest]), (command, dest)
    for command in SHARED[dest]:
        args = parser().parse_args(COMMANDS[command])
        assert getattr(args, dest) == DEFAULTS[dest], command
        a = action(command, dest)
        assert a.type is not None and a.type.__name__ == ("float" if dest == "duration" else "int")
        assert a.option_strings == [f"--{dest}"]
        text = "12" if dest != "duration" else "12.5"
        parsed = getattr(parser().parse_args([*COMMANDS[command], f"--{dest}", text]), dest)
        assert parsed == (12.5 if dest == "duration" else 12)
        assert type(parsed) is (float if dest == "duration" else int)


@pytest.mark.parametrize("dest, bad, words", [
    ("duration", "0.5", "'0.5' must be a number from 1 to 3600 (s)"),
    ("duration", "nan", "'nan' must be a number from 1 to 3600 (s)"),
    ("seed", "-1", "'-1' must be an integer from 0 to 4294967295"),
    ("cycles", "101", "'101' must be an integer from 1 to 100"),
    ("workers", "0", "'0' must be an integer from 1 to 256"),
])
def test_a_value_outside_the_range_is_refused_by_every_command_in_the_same_words(capsys, dest, bad, words):
    for command in SHARED[dest]:
        with pytest.raises(SystemExit) as info:
            parser().parse_args([*COMMANDS[command], f"--{dest}", bad])
        err = capsys.readouterr().err
        assert info.value.code == 2 and f"argument --{dest}: {words}" in err, (command, err)


def test_the_highest_and_lowest_valid_values_are_taken():
    p = parser()
    assert p.parse_args(["walk", "q", "--duration", "1", "--seed", str(2 ** 32 - 1)]).duration == 1.0
    assert p.parse_args(["walk", "q", "--duration", "3600"]).duration == 3600.0
    assert p.parse_args(["sweep", "q", "--cycles", "100", "--workers", "256"]).cycles == 100
    assert p.parse_args(["learn", "q", "--cycles", "1"]).cycles == 1


def test_the_sweeps_settings_take_the_range_the_command_line_does():
    """A sweep's RunSettings checks again what the command line checked: the same bounds."""
    for cycles in (int(opt.CYCLES.low), int(opt.CYCLES.high)):
        assert RunSettings(cycles=cycles).cycles == cycles
    for duration in (opt.DURATION.low, opt.DURATION.high):
        assert RunSettings(duration=duration).duration == duration
    for bad in ({"cycles": int(opt.CYCLES.low) - 1}, {"cycles": int(opt.CYCLES.high) + 1},
                {"duration": opt.DURATION.low - 0.5}, {"duration": opt.DURATION.high + 1}):
        with pytest.raises(SweepError):
            RunSettings(**bad)


def test_the_help_says_the_range_and_the_default():
    p = argparse.ArgumentParser()
    cli_options.add_seed(p, "the sensor noise")
    cli_options.add_duration(p, "of each walk")
    cli_options.add_cycles(p)
    cli_options.add_workers(p, "processes at once")
    helps = {a.dest: a.help for a in p._actions}
    assert helps["seed"] == f"fixes the sensor noise (default {DEFAULT_SEED})"
    assert helps["duration"] == f"seconds of walking of each walk, 1-3600 (default {WALK_SECONDS:g})"
    assert helps["cycles"] == f"twitch cycles per direction, 1-100 (default {TWITCH_CYCLES})"
    assert helps["workers"] == "processes at once"
    assert p.parse_args([]) == argparse.Namespace(seed=DEFAULT_SEED, duration=WALK_SECONDS,
                                                  cycles=TWITCH_CYCLES, workers=None)
    bare = argparse.ArgumentParser()
    cli_options.add_duration(bare)
    assert bare._actions[-1].help == f"seconds of walking, 1-3600 (default {WALK_SECONDS:g})"
    assert action("sweep", "duration").help.startswith("seconds of walking of each run, ")
    assert action("experiment", "duration").help.startswith("seconds of walking of each walk, ")


def test_the_defaults_are_read_from_the_one_place_they_are_declared(monkeypatch):
    monkeypatch.setattr(opt, "WALK_SECONDS", 12.0)
    monkeypatch.setattr(opt, "TWITCH_CYCLES", 2)
    monkeypatch.setattr(opt, "DEFAULT_SEED", 7)
    for command in ("walk", "run", "experiment", "sweep"):
        assert parser().parse_args(COMMANDS[command]).duration == 12.0, command
    for command in ("learn", "sweep"):
        assert parser().parse_args(COMMANDS[command]).cycles == 2, command
    assert parser().parse_args(COMMANDS["learn"]).seed == 7
    assert "(default 12)" in action("walk", "duration").help
