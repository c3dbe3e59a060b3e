"""Twitch learning in simulation: the routine, determinism and the result file."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import compiled

from modkit.cli import main
from modkit.controller.frame import SensorFrame
from modkit.controller.probing import STILL_FRAMES, TwitchRoutine
from modkit.controller.twitch import TwitchProtocol
from modkit.sim.learning import learn

SHORT = TwitchProtocol(cycles=1)


def still_frame(t: float, n: int) -> SensorFrame:
    return SensorFrame(t, np.zeros(n), np.zeros((2, 3)), np.zeros(2), np.zeros(3),
                       np.array([0, 0, 9.81]), np.array([1.0, 0, 0, 0]))


def test_twitch_routine_follows_the_protocol():
    p = TwitchProtocol(cycles=2)
    r = TwitchRoutine(p, 3, compliance_margin=0.2)
    assert r.total_ticks == 50 + 2 * 3 * 2 * (25 + 50)
    targets, compliance = [], []
    tick = 0
    while not r.done:
        targets.append(r.step(still_frame(tick * 0.02, 3)))
        compliance.append(r.compliance.copy())
        tick += 1
    targets, compliance = np.array(targets), np.array(compliance)
    first_ramp = targets[50:75, 0]
    assert np.allclose(first_ramp, -np.radians(10) * np.arange(1, 26) / 25)
    assert np.all(targets[75:125] == 0)
    assert np.allclose(targets[125:150, 0], np.radians(10) * np.arange(1, 26) / 25)
    assert np.allclose(targets[50:75, 1:], 0)
    # the twitching servo is stiff, the others compliant; the next one stiffens a rest ahead
    assert np.all(compliance[50:75, 0] == 0) and np.all(compliance[50:75, 1:] == 0.2)
    assert np.all(compliance[200:275, 1] == 0)
    assert len(r.recordings) == 12
    assert all(len(rec.time) == STILL_FRAMES + 25 for rec in r.recordings)


def test_same_design_and_seed_give_identical_results():
    a = learn(compiled("quadruped"), seed=3, protocol=SHORT, record_history=False)
    b = learn(compiled("quadruped"), seed=3, protocol=SHORT, record_history=False)
    c = learn(compiled("quadruped"), seed=4, protocol=SHORT, record_history=False)
    assert np.array_equal(a.jacobian, b.jacobian) and np.array_equal(a.k, b.k)
    assert a.sigma == b.sigma
    assert not np.array_equal(a.jacobian, c.jacobian)


def test_learning_result_has_the_papers_shapes_and_limits():
    r = learn(compiled("hexapod"), seed=0, protocol=SHORT, record_history=False)
    n_lc, n_m = 6, 12
    assert r.jacobian.shape == (3 * n_lc + 6, n_m)
    assert r.learning.jacobian.interleaved.shape == (3 * n_lc + 6, 2 * n_m)
    assert r.impact.shape == (n_lc, n_m)
    assert r.k.shape == (n_lc, n_lc) and np.max(np.abs(r.k)) == pytest.approx(1.0)
    assert np.all(np.diag(r.k) < 0)  # eq. (8): the diagonal carries the sign correction
    assert r.simulated_time == pytest.approx(1.0 + 12 * 2 * 1.5, abs=0.05)
    # sigma from omega / 2 = sigma |tr K| / n N_robot
    assert r.sigma * abs(np.trace(r.k)) / 6 * r.weight == pytest.approx(math.pi / 2)


def test_learn_command_writes_the_result_and_figures(tmp_path, capsys):
    out = tmp_path / "learn"
    assert main(["learn", "quadruped", "-o", str(out), "--cycles", "1", "--amplitude", "4", "-q"]) == 0
    doc = json.loads((out / "learning.json").read_text())
    assert doc["seed"] == 0 and doc["versions"]["mujoco"]
    assert doc["parameters"]["protocol"]["cycles"] == 1
    assert doc["parameters"]["protocol"]["amplitude"] == pytest.approx(math.radians(4))
    assert len(doc["k"]) == 4 and len(doc["assigned_limb"]) == 8
    for name in ("fig2a_twitch", "fig2b_convergence", "fig3_jacobian", "fig4_limb_assignment",
                 "fig5_tegotae"):
        assert (out / f"{name}.png").stat().st_size > 10_000


def test_limb_table_gives_the_own_cell_against_the_best_other():
    from types import SimpleNamespace

    from modkit.cli.commands import _limb_table
    from modkit.sim.learning import LearningResult

    result = SimpleNamespace(limbs=("R1", "L1"), motors=("a", "b"), structural_limb=("R1", "L1"),
                             assigned_limb=("R1", "R1"), impact=np.array([[12.0, 10.0], [8.0, 9.0]]))
    result.own_cell_margin = LearningResult.own_cell_margin.fget(result)
    rows = [line.split() for line in _limb_table(result).splitlines()[2:]]
    assert rows[0] == ["a", "R1", "R1", "yes", "150", "%"]  # wins: 12 against 8
    assert rows[1] == ["b", "L1", "R1", "no", "90", "%"]  # loses: 9 against 10

