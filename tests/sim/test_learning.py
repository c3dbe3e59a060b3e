"""Twitch learning in simulation: the routine, determinism and the result file."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import REPO, compiled

from modkit.cli import main
from modkit.controller.frame import SensorFrame
from modkit.controller.probing import STILL_FRAMES, TwitchRoutine, within_range
from modkit.controller.servo import HOLDING, RECENTRING, TWITCH_MOVING, TWITCH_SOFT
from modkit.controller.twitch import TwitchProtocol
from modkit.sim.learning import learn

SHORT = TwitchProtocol(cycles=1)


def still_frame(t: float, n: int) -> SensorFrame:
    return SensorFrame(t, np.zeros(n), np.zeros((2, 3)), np.zeros(2), np.zeros(3),
                       np.array([0, 0, 9.81]), np.array([1.0, 0, 0, 0]))


def test_twitch_routine_follows_the_robots_protocol():
    """hardware-data.md: hold 500 ms, ramp 500 ms, return 500 ms, re-centre 1500 ms, at 25 ms;
    the twitching servo at TWITCH_MOVING, the others soft, all re-centred at RECENTRING."""
    p = TwitchProtocol(cycles=2)
    r = TwitchRoutine(p, 3)
    settle, hold, ramp, back, period = 40, 20, 20, 20, 120
    assert r.total_ticks == settle + 2 * 3 * 2 * period
    targets, settings = [], []
    tick = 0
    while not r.done:
        frame = still_frame(tick * 0.025, 3)
        frame = SensorFrame(frame.time, np.full(3, 0.05), frame.load_forces, frame.normal_forces,
                            frame.gyro, frame.accelerometer, frame.orientation)
        targets.append(r.step(frame))
        settings.append(r.settings)
        tick += 1
    targets = np.array(targets)
    first = settle + hold
    assert np.all(targets[settle:first] == 0)
    assert np.allclose(targets[first:first + ramp, 0], -p.amplitude * np.arange(1, 21) / 20)
    assert p.amplitude == pytest.approx(math.radians(20 * 1.4 * 300 / 1024))  # 8.2 deg
    assert np.allclose(targets[first:first + ramp, 1:], 0)
    # the return: every servo from where it reads (0.05 rad here) to neutral in 20 samples
    returning = 0.05 * (20 - np.arange(1, 21))[:, None] / 20
    assert np.allclose(targets[first + ramp:first + ramp + back], returning)
    assert np.all(targets[first + ramp + back:settle + period] == 0)
    assert settings[settle] == (HOLDING,) * 3
    assert settings[first] == (TWITCH_MOVING, TWITCH_SOFT, TWITCH_SOFT)
    assert settings[first + ramp] == (TWITCH_MOVING, TWITCH_SOFT, TWITCH_SOFT)
    assert settings[first + ramp + back] == (RECENTRING,) * 3
    assert settings[settle + 2 * period + hold][1] == TWITCH_MOVING  # the second motor's ramp
    assert len(r.recordings) == 12
    assert all(len(rec.time) == STILL_FRAMES + 20 for rec in r.recordings)


def test_out_of_range_load_readings_are_replaced_by_the_one_before():
    forces = np.zeros((4, 1, 3))
    forces[:, 0, 2] = [3.0, 80.0, -60.0, 4.0]
    forces[0, 0, 0] = 51.0
    out = within_range(forces, 50.0)
    assert list(out[:, 0, 2]) == [3.0, 3.0, 3.0, 4.0] and out[0, 0, 0] == 0.0
    assert forces[1, 0, 2] == 80.0  # the recording itself is left as it was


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
    assert r.simulated_time == pytest.approx(1.0 + 12 * 2 * 3.0, abs=0.05)  # the robots: 3 s a twitch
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

    from modkit.cli.run_commands import limb_table
    from modkit.sim.learning import LearningResult

    result = SimpleNamespace(limbs=("R1", "L1"), motors=("a", "b"), structural_limb=("R1", "L1"),
                             cell_limbs=("R1", "L1"), assigned_limb=("R1", "R1"),
                             impact=np.array([[12.0, 10.0], [8.0, 9.0]]), agreement=(True, False))
    result.own_cell_margin = LearningResult.own_cell_margin.fget(result)
    rows = [line.split() for line in limb_table(result).splitlines()[2:]]
    assert rows[0] == ["a", "R1", "R1", "yes", "150", "%"]  # wins: 12 against 8
    assert rows[1] == ["b", "L1", "R1", "no", "90", "%"]  # loses: 9 against 10



def test_learn_compares_the_paper_robots_k_with_the_real_robots(tmp_path, capsys):
    """The shipped quadruped is the paper's: `learn` reports how its K agrees with the robot's;
    a copy of it elsewhere is another robot, and gets no comparison."""
    assert main(["learn", "quadruped", "-o", str(tmp_path / "a"), "--cycles", "1", "--no-figures"]) == 0
    said = capsys.readouterr().out
    assert "against the real quadruped's K" in said and "16/16 signs alike" in said
    assert "against the real quadruped's Jacobian (paper, Fig. 3, by limb and role)" in said
    assert "every hip rolls the body one way: yes" in said
    assert "against the real quadruped's eq. (7) table (paper, Fig. 4a)" in said
    assert not list((tmp_path / "a").glob("*_against_robot.png"))  # --no-figures
    assert main(["learn", "hexapod_yaw_hip", "-o", str(tmp_path / "h"), "--cycles", "1"]) == 0
    said = capsys.readouterr().out  # the earlier model of the hexapod is compared with the robot too
    assert "against the real hexapod's K" in said and "(paper, Fig. 4b)" in said and "Fig. 3" not in said
    assert (tmp_path / "h" / "hexapod_yaw_hip_fig4b_against_robot.png").is_file()
    copy = tmp_path / "copy.yaml"
    copy.write_text((REPO / "designs/quadruped.yaml").read_text())
    assert main(["learn", str(copy), "-o", str(tmp_path / "b"), "--cycles", "1", "--no-figures"]) == 0
    assert "against the real" not in capsys.readouterr().out
