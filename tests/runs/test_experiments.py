"""Robustness experiments: each event does what it says, and every kind runs from the CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import compiled

from modkit import controller
from modkit.cli import main
from modkit.runs.experiments import Case, run_case, run_cases
from modkit.runs.request import Coefficients, RunRequest
from modkit.sim import events as ev
from modkit.sim.events import EventSchedule, UnknownLimb
from modkit.sim.runtime import Simulation

SIMPLE = tuple(map(tuple, controller.simple_tegotae(4)))


def case(name="q", design="designs/quadruped.yaml", events=(), duration=12.0, seed=0) -> Case:
    c = compiled("quadruped")
    sigma = controller.sigma_from_k(np.array(SIMPLE), math.pi, c.limb_map.weight)
    return Case(name, RunRequest(design, seed=seed, duration=duration, events=events,
                                 start=(0.0, math.pi, 0.0, math.pi),
                                 coefficients=Coefficients(np.array(SIMPLE), sigma, "simple")))


def test_a_push_moves_the_body_sideways():
    calm = run_case(case())
    # 10 N for half a second (measured: the body 18 cm to the left by 5 s). 15 N tips the
    # quadruped as built over (at 4.52 s: its body stands 123 mm high, 10 mm above the yaw-hip
    # quadruped's, and its centre of mass 104 mm against 86), where the yaw-hip quadruped slides
    pushed = run_case(case(events=(ev.Push(4.0, 0.5, (0.0, 10.0, 0.0)),)))
    i = np.searchsorted(calm.times, 5.0)
    assert pushed.body[i, 1] - calm.body[i, 1] > 0.005  # m, towards +y
    assert pushed.result.before is not None and pushed.result.after is not None


def test_extra_load_shows_in_the_load_cells():
    out = run_case(case(events=(ev.ExtraLoad(4.0, 0.3),)))
    weight = compiled("quadruped").limb_map.weight
    before = out.normal_forces[(out.times > 1) & (out.times < 4)].sum(axis=1).mean()
    after = out.normal_forces[out.times > 6].sum(axis=1).mean()
    assert before == pytest.approx(weight, rel=0.08)
    assert after - before == pytest.approx(0.3 * 9.81, rel=0.15)


def test_amputated_limbs_no_longer_carry_the_body():
    out = run_case(case(events=(ev.Amputation(4.0, ("R1", "L2")),), duration=16.0))
    late = out.normal_forces[out.times > 8]
    cols = [out.limbs.index(l) for l in ("R1", "L2")]
    # folded by 60 degrees, the 16 g below each sensor pulls it sideways (tare error ~0.1 N)
    # and swings; a standing foot carries about 2 N
    assert np.all(np.abs(late[:, cols]).mean(axis=0) < 0.25)
    assert np.all(np.abs(late[:, cols]) < 1.0)
    # (on two diagonal legs the quadruped's body rests on the floor: nothing to check there)
    groups = [l for g in out.result.after.groups for l in g]
    assert sorted(groups) == ["L1", "R2"]


def test_blocked_limb_holds_and_lost_sensors_read_zero():
    c = compiled("quadruped")
    sim = Simulation(c)
    names = [s.name for s in c.limb_map.servos]
    schedule = EventSchedule((ev.BlockLimb(0.1, 0.2, ("L1",)), ev.SensorLoss(0.1, ("R2",))),
                             sim, names, c.limb_map)
    blocked = [names.index(s) for s in c.limb_map.limb("L1").servos]
    sim.reset()
    # held a few ticks at the neutral pose first: the first contact solution of four feet can
    # put the weight on two of them (measured on the quadruped: R2 0.08 N at the reset, 2.07 N
    # five ticks later)
    for _ in range(5):
        frame = sim.step(np.zeros(len(names)))
    wild = np.full(len(names), 0.3)
    early = schedule.act(wild, 0.0)
    assert np.all(early == 0.3)
    during = schedule.act(wild, 0.15)
    assert np.allclose(during[blocked], [sim.servo_angle(k) for k in blocked])
    assert np.all(np.delete(during, blocked) == 0.3)
    assert np.all(schedule.act(wild, 0.35) == 0.3)  # released
    seen = schedule.sense(frame)
    r2 = [l.label for l in c.limb_map.limbs].index("R2")
    assert seen.normal_forces[r2] == 0 and np.all(seen.load_forces[r2] == 0)
    assert frame.normal_forces[r2] > 1  # the robot itself still stands on it
    with pytest.raises(UnknownLimb, match="no limb R3"):
        EventSchedule((ev.SensorLoss(0, ("R3",)),), sim, names, c.limb_map).validate()


def test_runs_in_a_pool_match_runs_in_process():
    cases = [case(name=f"r{i}", duration=6.0, seed=i) for i in range(3)]
    pooled = run_cases(cases, workers=2)
    alone = run_cases(cases, workers=1)
    for a, b in zip(pooled, alone):
        assert np.array_equal(a.phases, b.phases)
        assert a.result.after == b.result.after


KINDS = [
    ("init", ["--runs", "2", "--phases", "zero"]),
    ("push", ["--at", "4", "--newtons", "5"]),
    ("block", ["--at", "4", "--limbs", "L1"]),
    ("load", ["--at", "4", "--mass", "0.1"]),
    ("sensor-loss", ["--keep-each"]),
    ("amputate", ["--at", "4", "--limbs", "R1"]),
    ("sweep", ["--omega", "3.14,6.28", "--sigma-scale", "1"]),
]


@pytest.mark.parametrize("design", ["quadruped", "hexapod", "quadruped_unequal"])
@pytest.mark.parametrize("kind,options", KINDS, ids=[k for k, _ in KINDS])
def test_every_experiment_kind_runs_from_the_cli(tmp_path, design, kind, options):
    out = tmp_path / kind
    code = main(["experiment", kind, design, "--coefficients", "simple", "--duration", "10",
                 "--workers", "2", "-o", str(out), "-q", *options])
    assert code == 0
    doc = json.loads((out / "experiment.json").read_text())
    n_limbs = 6 if design == "hexapod" else 4
    expected = {"init": 3, "sensor-loss": n_limbs, "sweep": 2}.get(kind, 1)
    assert doc["kind"] == kind and len(doc["cases"]) == expected
    for c in doc["cases"]:
        assert c["failure"] is None
        labels = [l for g in c["after"]["groups"] for l in g]
        lost = 1 if kind == "amputate" else 0
        assert len(labels) == n_limbs - lost
        if kind in ("push", "block", "load", "amputate"):
            assert c["before"]["gait"]
    assert (out / "event_gait_diagram.png").stat().st_size > 10_000
    assert "| case |" in (out / "report.md").read_text()


def test_experiment_errors_are_one_message(capsys):
    assert main(["experiment", "amputate", "quadruped", "--coefficients", "simple", "-q"]) == 1
    assert "needs --limbs" in capsys.readouterr().err
    assert main(["experiment", "block", "quadruped", "--coefficients", "simple", "--limbs", "R3",
                 "-q"]) == 1
    assert "no limb R3" in capsys.readouterr().err


def test_reproduce_covers_every_result_of_the_paper(tmp_path, monkeypatch, capfd):
    import modkit.runs.reproduce as rep

    monkeypatch.setattr(rep, "RANDOM_STARTS", 1)
    monkeypatch.setattr(rep, "QUAD_S", 10.0)
    monkeypatch.setattr(rep, "HEX_S", 10.0)
    monkeypatch.setattr(rep, "AMPUTATION_AT", 5.0)
    assert main(["reproduce", "-o", str(tmp_path / "reproduction.md"), "--workers", "2", "--json"]) == 0
    written = json.loads(capfd.readouterr().out)  # one document on stdout, nothing else
    path = Path(written["report"])
    assert path == tmp_path / "reproduction.md" and Path(written["results"]).is_file()
    text = path.read_text()
    for heading in ("## Learning", "## Gait convergence (section V-A)", "## Table I",
                    "## Robustness (section V-B)", "### Table II", "### Amputation",
                    "## Gait transitions (section V-C)", "## Parameters and versions",
                    "### The learned K against the real robots' K", "## Directions (beyond the paper)",
                    "### The learned Jacobian against the real robots' (Fig. 3, Fig. 4)"):
        assert heading in text
    directions = text[text.index("## Directions"):text.index("## Parameters")]
    for command in ("quadruped heading 90", "quadruped turn left", "hexapod turn right"):
        row = next(line for line in directions.splitlines() if line.startswith(f"| {command} |"))
        assert "cm/s" in row or "deg/s" in row
    for paper_value in ("about 10 s", "4.9 cm/s", "4.6 cm/s", "6.2 cm/s", "5.6 cm/s", "37 m",
                        "(R1L3)(R2R3L1), L2 not sync", "bipod, about 50 s"):
        assert paper_value in text
    # the figures it embeds are written beside it
    images = [line[line.index("](") + 2:-1] for line in text.splitlines() if line.startswith("![")]
    assert len(images) == 12  # the paper's Fig. 3-8, and Fig. 3, 4a, 4b, 5b, 6b against modkit's
    assert {"figures/quadruped_fig3_against_robot.png", "figures/quadruped_fig4a_against_robot.png",
            "figures/hexapod_fig4b_against_robot.png"} <= set(images)
    assert all((tmp_path / image).stat().st_size > 10_000 for image in images)
    raw = json.loads(path.with_suffix(".json").read_text())
    # every walk but an amputation ends as a walk: the hexapod as built can lean or fall with two
    # limbs gone (measured: R2+L3 falls 1.4 s after this test's early amputation, R1+L2 leans 35
    # degrees), and the report says so where it gives the gait after
    failed = {c["case"]["name"]: c["failure"] for c in raw["cases"] if c["failure"]}
    assert all(name.startswith("hexapod amputate ") for name in failed), failed
    for name, why in failed.items():
        lost = name.removeprefix("hexapod amputate ")
        row = next(line for line in text.splitlines() if line.startswith(f"| {lost} |"))
        assert f"stopped: {why}" in row
    assert {c["case"]["seed"] for c in raw["cases"]} >= {0}
