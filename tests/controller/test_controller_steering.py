"""Steering from the twitches (controller/steering.py), on synthetic Jacobians: each limb's push
is its propelling motor's weights on its own cell, turned into the body's frame; the shares for
a heading or a turn are the least-norm ones whose pushes make that motion and nothing else,
whatever the pushes' sizes; and bad inputs are refused by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from modkit.controller.errors import ControllerError, ShapeError
from modkit.controller.steering import LimbPushes, limb_pushes


def rot_z(degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def random_robot(rng, n: int) -> LimbPushes:
    """``n`` feet around the centre, each limb pushing some way; every cell mounted turned."""
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    feet = np.column_stack([np.cos(angles), np.sin(angles)]) * rng.uniform(0.1, 0.3, (n, 1))
    jacobian = rng.normal(size=(3 * n, 2 * n))
    turns = rng.choice([0.0, 90.0, 180.0, 270.0], n)
    return limb_pushes(jacobian, [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(n)],
                       [n + i for i in range(n)], np.array([rot_z(t) for t in turns]), feet)


def body_motion(pushes: LimbPushes, shares: np.ndarray) -> np.ndarray:
    """(forward, left, turn) that the limbs swung by ``shares`` give, the module's A times e."""
    return np.vstack([pushes.direction.T, pushes.lever]) @ shares


def test_a_push_is_the_propelling_motors_weights_on_its_own_cell_turned_into_the_body():
    jacobian = np.zeros((6, 4))
    jacobian[0:3, 2] = [3.0, 4.0, 50.0]  # limb 0's cell, its propelling motor 2; z is left out
    jacobian[3:6, 3] = [0.0, 2.0, -7.0]  # limb 1's cell, motor 3
    jacobian[0:3, 3] = [9.0, 9.0, 9.0]  # motor 3 on the other limb's cell: not its push
    jacobian[3:6, 0] = [5.0, 5.0, 5.0]  # a lift motor: not a push
    feet = np.array([[0.2, 0.1], [-0.2, -0.1]])
    pushes = limb_pushes(jacobian, [(0, 1, 2), (3, 4, 5)], [2, 3], np.array([np.eye(3), rot_z(90)]), feet)
    # the second cell is mounted a quarter turn round: its +y is the body's -x
    assert pushes.force == pytest.approx(np.array([[3.0, 4.0], [-2.0, 0.0]]))
    assert pushes.direction == pytest.approx(np.array([[0.6, 0.8], [-1.0, 0.0]]))
    # the moment about the centre, x f_y - y f_x, and the lever of the unit push
    assert pushes.moment == pytest.approx([0.2 * 4.0 - 0.1 * 3.0, -0.2 * 0.0 - (-0.1) * (-2.0)])
    assert pushes.lever == pytest.approx([0.2 * 0.8 - 0.1 * 0.6, -0.1])
    assert pushes.along(0.0) == pytest.approx([3.0, -2.0])
    assert pushes.along(math.pi / 2) == pytest.approx([4.0, 0.0])


def test_a_limb_that_pushes_nowhere_has_no_direction_and_gets_no_share():
    feet = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])
    jacobian = np.zeros((12, 4))
    for i, f in enumerate([(1.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 0.0)]):
        jacobian[3 * i:3 * i + 2, i] = f
    jacobian[9:12, 0] = 1.0  # motor 0 on limb 3's cell: not limb 3's propelling motor
    pushes = limb_pushes(jacobian, [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(4)], range(4),
                         np.repeat(np.eye(3)[None], 4, axis=0), feet)
    assert np.all(pushes.direction[3] == 0.0) and pushes.lever[3] == 0.0
    shares = pushes.heading_drive(0.0)
    assert shares[3] == 0.0 and np.max(np.abs(shares)) == pytest.approx(1.0)


@pytest.mark.parametrize("seed", range(8))
def test_the_shares_move_the_body_only_the_way_commanded(seed):
    rng = np.random.default_rng(seed)
    pushes = random_robot(rng, int(rng.integers(4, 9)))
    for heading in rng.uniform(-math.pi, math.pi, 3):
        shares = pushes.heading_drive(heading)
        assert np.max(np.abs(shares)) == pytest.approx(1.0)  # the limb that swings most swings fully
        moved = body_motion(pushes, shares)
        assert moved[2] == pytest.approx(0.0, abs=1e-9)  # no turn
        assert moved[:2] @ [-math.sin(heading), math.cos(heading)] == pytest.approx(0.0, abs=1e-9)
        assert moved[:2] @ [math.cos(heading), math.sin(heading)] > 0  # along it, not back
        # the least-norm shares that make it: no other share vector of that motion is shorter
        a = np.vstack([pushes.direction.T, pushes.lever])
        null = np.linalg.svd(a)[2][3:].T  # moving along the null space changes nothing
        other = shares + null @ rng.normal(size=null.shape[1])
        assert body_motion(pushes, other) == pytest.approx(moved)
        assert np.linalg.norm(other) > np.linalg.norm(shares)
    for direction in (1, -1):
        moved = body_motion(pushes, pushes.turning_drive(direction))
        assert moved[:2] == pytest.approx([0.0, 0.0], abs=1e-9) and direction * moved[2] > 0


@pytest.mark.parametrize("seed", range(4))
def test_how_hard_a_limb_pushes_does_not_change_its_share(seed):
    """The push's size is the load its foot carries, not how far it moves the body: left out."""
    rng = np.random.default_rng(100 + seed)
    pushes = random_robot(rng, 6)
    heavier = LimbPushes(pushes.force * rng.uniform(0.2, 5.0, (6, 1)), pushes.moment, pushes.feet)
    for heading in (0.0, 1.0, -2.5):
        assert heavier.heading_drive(heading) == pytest.approx(pushes.heading_drive(heading))
    assert heavier.turning_drive(1) == pytest.approx(pushes.turning_drive(1))


def test_a_mirrored_robot_steers_mirrored():
    rng = np.random.default_rng(7)
    pushes = random_robot(rng, 6)
    flip = np.array([1.0, -1.0])  # left and right swapped
    mirrored = LimbPushes(pushes.force * flip, -pushes.moment, pushes.feet * flip)
    for heading in (0.3, 1.2):
        assert mirrored.heading_drive(-heading) == pytest.approx(pushes.heading_drive(heading))
    assert mirrored.turning_drive(-1) == pytest.approx(pushes.turning_drive(1))


def test_bad_inputs_are_refused_by_name():
    rows, eye = [(0, 1, 2), (3, 4, 5)], np.repeat(np.eye(3)[None], 2, axis=0)
    feet = np.zeros((2, 2))
    with pytest.raises(ShapeError) as info:
        limb_pushes(np.zeros(6), rows, [0, 1], eye, feet)
    assert info.value.quantity == "jacobian" and info.value.expected_shape == (None, None)
    with pytest.raises(ShapeError) as info:
        limb_pushes(np.zeros((6, 2)), rows, [0, 1], np.eye(3)[None], feet)  # one rotation, two limbs
    assert info.value.quantity == "cell_to_body" and info.value.shape == (1, 3, 3)
    with pytest.raises(ShapeError, match="feet"):
        limb_pushes(np.zeros((6, 2)), rows, [0, 1], eye, np.zeros((3, 2)))
    with pytest.raises(ControllerError, match="load_cell_rows: needs one"):
        limb_pushes(np.zeros((6, 2)), [(0, 1), (3, 4)], [0, 1], eye, feet)
    nan = np.zeros((6, 2))
    nan[1, 1] = np.nan
    with pytest.raises(ControllerError, match="jacobian: contains NaN"):
        limb_pushes(nan, rows, [0, 1], eye, feet)
    still = limb_pushes(np.zeros((6, 2)), rows, [0, 1], eye, feet)  # no limb pushes at all
    with pytest.raises(ControllerError, match="turning: no limb's propelling servo pushes"):
        still.turning_drive(1)
    with pytest.raises(ControllerError) as info:
        still.turning_drive(2)
    assert info.value.quantity == "direction" and info.value.value == 2


def test_the_strength_along_a_heading_sums_the_pushes_and_the_best_heading_is_their_line():
    feet = np.array([[0.1, 0.1], [0.1, -0.1], [-0.1, 0.1], [-0.1, -0.1]])
    force = np.array([[2.0, 0.2], [2.0, -0.2], [-1.0, 0.1], [-1.0, -0.1]])  # fore and aft, a little across
    pushes = LimbPushes(force, feet[:, 0] * force[:, 1] - feet[:, 1] * force[:, 0], feet)
    assert pushes.strength(0.0) == pytest.approx(6.0) and pushes.strength(math.pi / 2) == pytest.approx(0.6)
    assert pushes.strength(math.pi) == pytest.approx(pushes.strength(0.0))  # a line, both ways
    assert pushes.best_heading() in (0.0, pytest.approx(math.pi))
