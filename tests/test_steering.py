"""Walking in a commanded direction: each limb's push from its own load cell while it twitched,
the propelling servos' signed shares for a heading or a turn, and the walks they make."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import compiled

from modkit.cli import main
from modkit.controller.errors import ControllerError
from modkit.controller.steering import limb_pushes
from modkit.runs.pipeline import Command
from modkit.sim import steering
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, motor_map, summarize, walk


def square_robot(tangents):
    """Four feet at the corners of a square; each limb's swing pushes along its tangent."""
    feet = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    jacobian = np.zeros((12, 8))
    for i, (fx, fy) in enumerate(tangents):
        jacobian[3 * i:3 * i + 2, 4 + i] = fx, fy
    return limb_pushes(jacobian, [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(4)], [4, 5, 6, 7],
                       np.repeat(np.eye(3)[None], 4, axis=0), feet)


def test_a_heading_swings_each_limb_by_its_share_of_the_push_that_way():
    pushes = square_robot([(2.0, 1.0), (2.0, -1.0), (-2.0, 1.0), (-2.0, -1.0)])
    assert np.allclose(pushes.heading_drive(0.0), [1, 1, -1, -1])
    assert np.allclose(pushes.heading_drive(math.pi / 2), [1, -1, 1, -1])
    assert np.allclose(pushes.heading_drive(math.pi / 4), np.array([3, 1, -1, -3]) / 3)
    # the moments x f_y - y f_x: foot (-1, -1) pushing (2, 1) turns the body by -1 + 2 = +1
    assert np.allclose(pushes.moment, [1.0, 1.0, 3.0, 3.0])
    assert np.allclose(pushes.turning_drive(-1), np.array([-1, -1, -3, -3]) / 3)


def test_a_direction_no_limb_can_push_is_refused():
    pushes = square_robot([(1.0, 0.0)] * 4)
    with pytest.raises(ControllerError, match="no limb's propelling servo pushes"):
        pushes.heading_drive(math.pi / 2)
    with pytest.raises(ControllerError, match=r"\+1 \(left\) or -1"):
        pushes.turning_drive(0)


@pytest.fixture(scope="module")
def quadruped():
    robot = compiled("quadruped")
    return robot, learn(robot, record_history=False)


def commanded(robot, learning, command: Command):
    record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=15.0),
                  swing_drive=command.drive(robot, learning))
    return command.measures(record, summarize(record))


def test_heading_0_from_the_twitches_swings_as_the_limb_map_does(quadruped):
    robot, learning = quadruped
    signs = [d.swing_sign for d in motor_map(robot).limbs]
    assert np.array_equal(np.sign(steering.drive(robot, learning.jacobian, 0.0)), signs)


def test_the_quadruped_walks_sideways_and_turns_both_ways_from_its_one_twitch_session(quadruped):
    robot, learning = quadruped
    left = commanded(robot, learning, Command(heading=90.0))
    assert abs(left["heading_error"]) < 15 and left["speed_along_command"] > 0.02
    for turn, sign in (("left", 1), ("right", -1)):
        assert sign * commanded(robot, learning, Command(turn=turn))["yaw_rate"] > 10


def test_a_direction_without_learned_coefficients_is_one_message(capsys):
    assert main(["walk", "quadruped", "--coefficients", "simple", "--heading", "90", "--no-video",
                 "-q", "--duration", "1"]) == 1
    err = capsys.readouterr().err
    assert "--heading needs coefficients learned by this run" in err and "Traceback" not in err


def test_the_quadruped_walks_a_square_of_waypoints_and_comes_back_to_its_start(quadruped):
    robot, learning = quadruped
    command = Command(waypoints=((0.5, 0.0), (0.5, 0.5), (0.0, 0.5), (0.0, 0.0)))
    navigator = command.navigator(robot, learning)
    record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=150.0),
                  navigator=navigator)
    path = command.path_measures(record, navigator)
    assert navigator.done and record.times[-1] < 150.0  # the walk ended at the last waypoint
    assert all(w["distance"] < 0.08 for w in path["waypoints"]) and path["end_from_start"] < 0.15


def test_bad_waypoints_are_one_message(capsys):
    for bad in ("1,0;1", "1,0;x,2", "500,0", ""):
        assert main(["run", "quadruped", "--waypoints", bad, "--no-video", "-q"]) != 0
    err = capsys.readouterr().err
    assert "--waypoints" in err and "metres forward and to the left" in err and "Traceback" not in err
