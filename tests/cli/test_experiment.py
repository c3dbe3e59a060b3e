"""``modkit experiment`` (modkit/cli/experiment.py): the walks each kind of experiment makes from
its options, read by the real parser: their names, starts, seeds, events and coefficients; the
options that cannot make a walk refused before any; and a sweep's gait map, a row per omega and
a column per sigma scale, each cell the walk that ran with those values."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import compiled

from modkit.cli.commands import main, parser
from modkit.cli.experiment import DIRECTIONS, KINDS, build_cases, sweep_table
from modkit.io.options import DEFAULT_SEED, WALK_SECONDS
from modkit.runs.experiments import Case
from modkit.runs.inputs import simple_coefficients
from modkit.runs.request import RunError
from modkit.sim import events as ev

LABELS = ("R2", "R1", "L1", "L2")  # the quadruped's limbs, counter-clockwise


@pytest.fixture(scope="module")
def quadruped():
    robot = compiled("quadruped")
    assert tuple(l.label for l in robot.limb_map.limbs) == LABELS
    return robot, simple_coefficients(robot)


def args(kind: str, *options: str):
    return parser().parse_args(["experiment", kind, "quadruped", *options])


def cases(quadruped, kind: str, *options: str) -> list[Case]:
    robot, coefficients = quadruped
    return build_cases(args(kind, *options), robot, coefficients)


def test_every_case_walks_the_design_with_the_coefficients_given_for_the_walks_length(quadruped):
    robot, coefficients = quadruped
    for kind, options in (("init", ["--runs", "2"]), ("push", []), ("block", ["--limbs", "L1"]),
                          ("load", []), ("sensor-loss", ["--keep-each"]), ("amputate", ["--limbs", "R1"])):
        for case in cases(quadruped, kind, *options, "--duration", "45"):
            r = case.request
            assert r.design is robot.robot.design and r.catalogue is robot.robot.catalogue
            assert r.coefficients is coefficients and r.duration == 45.0 and not r.learns
    assert {c.request.duration for c in cases(quadruped, "load")} == {WALK_SECONDS}


def test_init_walks_the_given_phases_then_random_ones_each_from_its_own_seed(quadruped):
    made = cases(quadruped, "init", "--runs", "3", "--seed", "5", "--phases", "trot",
                 "--phases", "0,1,2,3")
    assert [c.name for c in made] == ["given trot", "given 0,1,2,3", "random 0", "random 1", "random 2"]
    assert made[0].request.start == pytest.approx((math.pi, 0.0, math.pi, 0.0))  # R2 with L1
    assert made[1].request.start == pytest.approx((0.0, 1.0, 2.0, 3.0))
    assert [c.request.seed for c in made] == [5, 5, 5, 6, 7]
    for i, case in enumerate(made[2:]):
        drawn = np.random.default_rng(5 + i).uniform(0.0, 2 * math.pi, 4)  # as --init random draws
        assert case.request.start == pytest.approx(tuple(drawn))
    assert len({c.request.start for c in made}) == 5
    assert cases(quadruped, "init")[0].request.seed == DEFAULT_SEED
    assert len(cases(quadruped, "init")) == 10  # --runs' default


@pytest.mark.parametrize("direction", DIRECTIONS)
def test_a_push_is_as_hard_as_asked_along_its_axis_for_as_long(quadruped, direction):
    [case] = cases(quadruped, "push", "--newtons", "25", f"--direction={direction}", "--at", "12",
                   "--for", "0.5")
    [push] = case.request.events
    assert isinstance(push, ev.Push) and (push.at, push.duration) == (12.0, 0.5)
    assert push.force == pytest.approx(tuple(25.0 * np.array(DIRECTIONS[direction])))
    assert case.name == f"push 25 N {direction} for 0.5 s at 12 s"


@pytest.mark.parametrize("direction", ["-x", "-y"])
def test_a_push_backwards_or_to_the_right_can_be_asked_for_as_the_help_shows_it(capsys, direction):
    """``--direction {x,y,z,-x,-y}``, the help says; ``--direction -x`` must be read as that
    choice (as ``--init -1,0,0,0`` is read as phases). The bad ``--limbs`` then stops the
    experiment before any walk: a message and exit 1."""
    code = main(["experiment", "push", "quadruped", "--direction", direction, "--coefficients",
                 "simple", "--limbs", "X9", "-q"])
    err = capsys.readouterr().err
    assert code == 1 and "--limbs: no limb X9" in err, err


def test_each_event_kind_has_its_default_length_and_its_limbs(quadruped):
    [push] = cases(quadruped, "push")
    assert push.request.events == (ev.Push(30.0, 0.3, (0.0, 10.0, 0.0)),)
    [block] = cases(quadruped, "block", "--limbs", "L1,R2")
    assert block.request.events == (ev.BlockLimb(30.0, 3.0, ("L1", "R2")),)
    assert block.name == "block L1+R2 for 3 s at 30 s"
    [load] = cases(quadruped, "load", "--mass", "0.5", "--at", "10")
    assert load.request.events == (ev.ExtraLoad(10.0, 0.5),) and load.name == "+0.5 kg at 10 s"
    [cut] = cases(quadruped, "amputate", "--limbs", "R1", "--at", "20")
    assert cut.request.events == (ev.Amputation(20.0, ("R1",)),)
    [lost] = cases(quadruped, "sensor-loss", "--limbs", "L2", "--at", "5")
    assert lost.request.events == (ev.SensorLoss(5.0, ("L2",)),)


def test_keeping_each_load_cell_is_a_walk_per_limb_that_loses_every_other_from_the_start(quadruped):
    made = cases(quadruped, "sensor-loss", "--keep-each")
    assert [c.name for c in made] == [f"only load cell {l} kept" for l in LABELS]
    for keep, case in zip(LABELS, made):
        [loss] = case.request.events
        assert loss.at == 0.0 and set(loss.limbs) == set(LABELS) - {keep}


def test_a_sweep_is_every_omega_with_every_sigma_scale_omega_first(quadruped):
    robot, coefficients = quadruped
    made = cases(quadruped, "sweep", "--omega", "1.5,3", "--sigma-scale", "0.5,1,2")
    assert [c.name for c in made] == [f"omega {w:.2f}, sigma x{s:g}" for w in (1.5, 3.0) for s in (0.5, 1, 2)]
    assert [c.request.omega for c in made] == [1.5] * 3 + [3.0] * 3
    assert [c.request.coefficients.sigma / coefficients.sigma for c in made] == pytest.approx([0.5, 1, 2] * 2)
    assert all(np.array_equal(c.request.coefficients.k, coefficients.k) for c in made)
    assert coefficients.sigma == simple_coefficients(robot).sigma  # the given ones left as they were


@pytest.mark.parametrize("kind, options, words", [
    ("block", ["--limbs", "L1,X9"], "--limbs: no limb X9; quadruped has R2, R1, L1, L2"),
    ("amputate", [], "experiment amputate needs --limbs (limbs: R2, R1, L1, L2)"),
    ("block", [], "experiment block needs --limbs"),
    ("sensor-loss", [], "experiment sensor-loss needs --limbs"),
    ("push", ["--at", "59.9", "--for", "0.3"],
     "--at 59.9 --for 0.3: the event must end within the 60 s walk"),
    ("block", ["--limbs", "L1", "--duration", "20", "--at", "18"],
     "--at 18 --for 3: the event must end within the 20 s walk (--duration)"),
    ("load", ["--duration", "20", "--at", "21"], "--at 21: the event must end within the 20 s walk"),
    ("init", ["--phases", "0,1"], "--phases '0,1': expected zero, random, trot, tripod, bipod, or 4"),
    ("sweep", ["--omega", "0,1"], "--omega '0,1': expected comma-separated numbers"),
    ("sweep", ["--sigma-scale", "x"], "--sigma-scale 'x': expected comma-separated numbers"),
])
def test_options_that_make_no_walk_are_refused_saying_why(quadruped, kind, options, words):
    with pytest.raises(RunError) as info:
        cases(quadruped, kind, *options)
    assert words in str(info.value)


def test_an_event_may_end_as_the_walk_does_and_init_has_no_event_to_end(quadruped):
    [block] = cases(quadruped, "block", "--limbs", "L1", "--duration", "20", "--at", "17")
    assert block.request.events[0].at + block.request.events[0].duration == 20.0
    assert len(cases(quadruped, "init", "--runs", "1", "--at", "3600", "--duration", "10")) == 1
    assert len(cases(quadruped, "sensor-loss", "--keep-each", "--at", "3600", "--duration", "10")) == 4


def outcome(gait: str | None):
    """What the gait map reads of a walk's outcome: the gait after (None: it failed)."""
    after = None if gait is None else SimpleNamespace(gait=gait)
    return SimpleNamespace(result=SimpleNamespace(after=after))


def test_the_gait_map_puts_each_walk_in_its_omegas_row_and_sigma_scales_column(quadruped):
    a = args("sweep", "--omega", "1.5,3", "--sigma-scale", "0.5,1,2")
    made = cases(quadruped, "sweep", "--omega", "1.5,3", "--sigma-scale", "0.5,1,2")
    gaits = [c.name.replace(", ", "/") for c in made]  # each walk's gait names the walk
    lines = sweep_table([outcome(g) for g in gaits[:5]] + [outcome(None)], a)
    assert lines[:3] == ["", "Gait map (rows: omega in rad/s, columns: sigma scale):", ""]
    assert lines[3:] == ["| omega | x0.5 | x1 | x2 |", "|---|---|---|---|",
                         "| 1.50 | omega 1.50/sigma x0.5 | omega 1.50/sigma x1 | omega 1.50/sigma x2 |",
                         "| 3.00 | omega 3.00/sigma x0.5 | omega 3.00/sigma x1 | - |"]
    with pytest.raises(RunError, match="--omega 'fast'"):
        sweep_table([], args("sweep", "--omega", "fast"))


def test_every_kind_the_parser_takes_makes_walks(quadruped):
    for kind in KINDS:
        made = cases(quadruped, kind, "--limbs", "L1")
        assert made and all(isinstance(c, Case) for c in made), kind
        events = {type(e) for c in made for e in c.request.events}
        assert events == {"init": set(), "sweep": set(), "push": {ev.Push}, "block": {ev.BlockLimb},
                          "load": {ev.ExtraLoad}, "sensor-loss": {ev.SensorLoss},
                          "amputate": {ev.Amputation}}[kind]
    assert len(cases(quadruped, "sweep")) == 9  # three omegas by three sigma scales by default
