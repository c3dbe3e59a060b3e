"""What twitching in simulation produces: feet that stay put, a response that is the same in both
twitch directions, and motors assigned to their own limbs (paper, III-B)."""

from __future__ import annotations

import numpy as np
from conftest import compiled

from modkit.controller.servo import PAPER_SOFT
from modkit.controller.twitch import TwitchProtocol
from modkit.sim.learning import learn

TWO_CYCLES = TwitchProtocol(cycles=2)


def test_quadruped_twitches_keep_the_feet_in_place_and_respond_linearly():
    r = learn(compiled("quadruped"), record_history=False)  # the robots' 5 cycles
    # m, seen between twitches. Measured: 8.0-8.6 mm, every foot alike: the robot creeps
    # forward, 0.7-0.9 mm with each pair of twitches of a rear hip (its lift servo) and 1.6 mm a
    # cycle; the yaw-hip quadruped's feet stay within 2.9 mm, and with the catalogue's servo
    # before its identification (frictionloss 0.1) this robot's within 6.4 mm
    assert r.foot_drift.max() < 0.01
    # the paper: "very similar in the two directions". Measured: its swing (knee) twitches
    # r 0.95; its lift (hip) twitches 0.24, for the lifted foot leaves the ground in one
    # direction (learning.direction_agreement), which leaves all of them together at 0.34
    assert r.direction_agreement_by_role["swing"] > 0.9
    # a knee (swing) twitch is felt by its own limb's cell and the other cell on the same side,
    # about equally: the own cell is the highest or within 10 % of it
    limbs = list(r.limbs)
    for j, role in enumerate(r.motor_roles):
        if role == "swing":
            own = r.impact[limbs.index(r.structural_limb[j]), j]
            assert own >= 0.9 * r.impact[:, j].max(), r.motors[j]


def test_the_papers_soft_margin_lets_the_joints_rattle_and_the_learning_fail():
    """The robots twitched with a 0.6 deg soft margin (hardware-data.md); the paper's 15 deg (an
    earlier firmware value) leaves the joints free within the band, held by gearbox friction
    alone: the response stops being linear and eq. (7) no longer finds the limbs."""
    robots = learn(compiled("quadruped"), protocol=TWO_CYCLES, record_history=False)
    paper = learn(compiled("quadruped"), protocol=TWO_CYCLES, record_history=False, soft=PAPER_SOFT)
    assert sum(paper.agreement) < sum(robots.agreement)
    assert paper.direction_agreement < robots.direction_agreement


def test_hexapod_motors_are_assigned_to_their_own_limbs_and_its_k_is_local():
    r = learn(compiled("hexapod"), record_history=False)  # the paper's 5 cycles
    assert all(r.agreement), list(zip(r.motors, r.assigned_limb))  # eq. (7), Fig. 4b
    k = np.abs(r.k)
    assert all(k[i, i] == k[i].max() for i in range(6))  # the diagonal dominates each row
    assert r.direction_agreement_by_role["swing"] > 0.7  # swing twitches respond alike both ways (0.74)
    # the paper's Fig. 6 and the robot's matrix: strong negative coupling between the exterior
    # diagonal limbs, among the two strongest of the row
    order = list(r.limbs)
    for a, b in (("R1", "L3"), ("R3", "L1")):
        i, j = order.index(a), order.index(b)
        assert r.k[i, j] < 0
        others = sorted((k[i, c] for c in range(6) if c != i), reverse=True)
        assert k[i, j] >= others[1], (a, b)
