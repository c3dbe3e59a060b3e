"""What twitching in simulation produces: feet that stay put, a response that is the same in both
twitch directions, and motors assigned to their own limbs (paper, III-B)."""

from __future__ import annotations

import math

import numpy as np
from conftest import compiled

from modkit.controller.twitch import TwitchProtocol
from modkit.sim.learning import learn

TWO_CYCLES = TwitchProtocol(cycles=2)


def test_quadruped_twitches_keep_the_feet_in_place_and_respond_linearly():
    r = learn(compiled("quadruped"), protocol=TWO_CYCLES, record_history=False)
    assert r.foot_drift.max() < 0.010  # m, seen between twitches (a dead band: 18-34 mm)
    assert r.direction_agreement > 0.6  # the paper: "very similar in the two directions"
    # a hip (swing) twitch is felt by its own limb's cell and the other cell on the same side,
    # about equally: the own cell is the highest or within 10 % of it
    limbs = list(r.limbs)
    for j, role in enumerate(r.motor_roles):
        if role == "swing":
            own = r.impact[limbs.index(r.structural_limb[j]), j]
            assert own >= 0.9 * r.impact[:, j].max(), r.motors[j]


def test_a_dead_band_without_gearbox_friction_lets_the_feet_slip():
    """Why learning twitches without a compliance margin (modkit/learning.py)."""
    free = learn(compiled("quadruped"), protocol=TWO_CYCLES, record_history=False)
    band = learn(compiled("quadruped"), protocol=TWO_CYCLES, record_history=False,
                 compliance_margin=math.radians(5))
    assert band.foot_drift.max() > 3 * free.foot_drift.max()
    assert band.direction_agreement < free.direction_agreement - 0.3


def test_hexapod_motors_are_assigned_to_their_own_limbs_and_its_k_is_local():
    r = learn(compiled("hexapod"), record_history=False)  # the paper's 5 cycles
    assert all(r.agreement), list(zip(r.motors, r.assigned_limb))  # eq. (7), Fig. 4b
    k = np.abs(r.k)
    assert all(k[i, i] == k[i].max() for i in range(6))  # the diagonal dominates each row
    # swing twitches respond alike in both directions; a lift twitch that raises the foot lifts
    # it off the ground (five limbs carry the robot), so one direction sees far less load change
    assert r.direction_agreement_by_role["swing"] > 0.7
    cells = [row for l in range(6) for row in (3 * l, 3 * l + 1, 3 * l + 2)]
    for name in r.lift_motors:
        j = r.motors.index(name)
        small, large = sorted([np.linalg.norm(r.w_negative[cells, j]),
                               np.linalg.norm(r.w_positive[cells, j])])
        assert small < 0.5 * large, name
    # the paper's Fig. 6: strong coupling between the diagonal exterior limbs
    order = list(r.limbs)
    for a, b in (("R1", "L3"), ("R3", "L1")):
        row = k[order.index(a)]
        others = [row[j] for j, l in enumerate(order) if l not in (a, b)]
        assert row[order.index(b)] > max(others)
