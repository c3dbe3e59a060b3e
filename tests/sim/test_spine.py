"""An actuated spine (issue 12): a servo of no limb gets the body role, eq. (7) does not count
it, and it is driven from the limbs' phases by a coupling learned from its twitches."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import compiled

import modkit
from modkit.controller.body import BodyDrive, body_coupling
from modkit.controller.errors import ControllerError
from modkit.design.graph import Role
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, summarize, walk


def test_the_body_rule_unloads_the_limbs_in_swing_in_proportion():
    w = np.zeros((6, 2))
    w[2, 1], w[5, 1] = 3.0, -1.0  # the body servo (motor 1) loads limb 0 and unloads limb 1
    c = body_coupling(w, [2, 5], 1)
    assert c == pytest.approx([-0.75, 0.25]) and np.sum(np.abs(c)) == pytest.approx(1.0)
    drive = BodyDrive(1, c, amplitude=0.2)
    # limb 0 in swing (sin = 1), limb 1 in stance (sin = -1): bend against limb 0's load
    assert drive.target(np.array([math.pi / 2, -math.pi / 2])) == pytest.approx(0.2 * (-0.75 - 0.25))
    assert abs(drive.target(np.random.default_rng(0).uniform(0, 6.3, 2))) <= 0.2
    with pytest.raises(ControllerError, match="changed no limb's load"):
        body_coupling(w, [2, 5], 0)


@pytest.fixture(scope="module")
def spine():
    robot = compiled("spine_quadruped")
    return robot, learn(robot, record_history=False)


def test_a_servo_between_two_bodies_is_a_body_servo_not_a_miss(spine):
    robot, learning = spine
    role = robot.limb_map.servo("spine_servo")
    assert role.role is Role.BODY and role.limb is None
    assert not [w for w in robot.warnings if w.subject == "spine_servo"]
    assert learning.limb_motors == 8
    assert learning.agreement[list(learning.motors).index("spine_servo")] is None
    assert learning.body_motors == ("spine_servo",) and learning.body_coupling.shape == (1, 4)
    c = dict(zip(learning.limbs, learning.body_coupling[0]))
    assert np.sign(c["R2"]) == np.sign(c["L1"]) == -np.sign(c["R1"]) == -np.sign(c["L2"])  # diagonals


def test_the_spine_driven_bends_with_the_gait_and_held_does_not(spine):
    robot, learning = spine
    at = robot.limb_map.addresses.qpos["spine_servo"]
    bends = {}
    for name, coupling in (("held", None), ("driven", learning.body_coupling)):
        record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=30.0),
                      keep_qpos=True, body_coupling=coupling)
        assert summarize(record).gait == "(R1L2)(R2L1)" and record.failure is None
        late = record.times > 10.0
        bends[name] = math.degrees(float(np.ptp(record.qpos[late, at])))
    # held, the compliant servo gives a few degrees; driven, it bends about its +-20 degrees
    assert bends["held"] < 10.0 and bends["driven"] > 30.0, bends


def test_the_body_role_is_for_servos_of_no_limb(tmp_path):
    text = (modkit.shipped.shipped_designs()["quadruped_yaw_hip"].read_text()  # its servo names
            + "servos:\n  hip_fl: {role: body}\n")
    design = tmp_path / "bad.yaml"
    design.write_text(text)
    with pytest.raises(modkit.DesignError, match="servo 'hip_fl' is in limb L1: the body role is for servos"):
        modkit.compile_design(design)


def test_run_drives_the_spine_unless_told_to_hold_it(tmp_path):
    import json

    from modkit.cli import main

    for flags, driven in (([], True), (["--hold-body"], False)):
        out = tmp_path / ("held" if flags else "driven")
        assert main(["run", "spine_quadruped", "--duration", "8", "--no-video", "-q", "-o", str(out),
                     *flags]) == 0
        doc = json.loads((out / "summary.json").read_text())
        assert (doc["body_coupling"] is not None) == driven
        assert "**Body servo spine_servo** (of no limb)" in (out / "report.md").read_text()
