"""Walking in a commanded direction: each limb's push from its own load cell while it twitched,
the propelling servos' signed shares for a heading or a turn, and the walks they make."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import compiled

from modkit.cli import main
from modkit.controller.errors import ControllerError
from modkit.controller.steering import limb_pushes
from modkit.runs.request import Command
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


def motion(pushes, shares) -> np.ndarray:
    """How the body moves (forward, left, turn) with each limb swung by its share."""
    return np.vstack([pushes.direction.T, pushes.lever]) @ shares


def test_a_heading_swings_the_limbs_so_that_their_pushes_add_up_to_it_and_nothing_else():
    pushes = square_robot([(2.0, 1.0), (2.0, -1.0), (-2.0, 1.0), (-2.0, -1.0)])
    # the moments x f_y - y f_x: foot (-1, -1) pushing (2, 1) turns the body by -1 + 2 = +1
    assert np.allclose(pushes.moment, [1.0, 1.0, 3.0, 3.0])
    assert np.allclose(pushes.lever, np.array([1.0, 1.0, 3.0, 3.0]) / math.sqrt(5))
    for heading in (0.0, math.pi / 4, math.pi / 2, 2.0):
        shares = pushes.heading_drive(heading)
        assert np.max(np.abs(shares)) == pytest.approx(1.0)
        moved = motion(pushes, shares)
        assert moved[:2] / np.linalg.norm(moved[:2]) == pytest.approx([math.cos(heading), math.sin(heading)])
        assert moved[2] == pytest.approx(0.0, abs=1e-12)  # no turn
    ahead = pushes.heading_drive(0.0)  # the far limbs' pushes turn the body more: they swing less
    assert np.all(np.sign(ahead) == [1, 1, -1, -1]) and abs(ahead[2]) < abs(ahead[0])
    for direction in (1, -1):
        moved = motion(pushes, pushes.turning_drive(direction))
        assert moved[:2] == pytest.approx([0.0, 0.0], abs=1e-12) and direction * moved[2] > 0
    # the smallest shares that do it: the least-norm solution, scaled
    a = np.vstack([pushes.direction.T, pushes.lever])
    least = np.linalg.lstsq(a, [0.0, 1.0, 0.0], rcond=None)[0]
    assert pushes.heading_drive(math.pi / 2) == pytest.approx(least / np.max(np.abs(least)))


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


# The quadruped as built swings every foot fore and aft, so the steering cannot walk it
# sideways: its learned pushes lean only 10 degrees off its forward axis, and the wrong way
# (measured: heading 90 walks it at -1.0 cm/s, 161 degrees off; heading 30, 68 degrees off; a
# waypoint 0.3 m straight ahead is missed in 40 s, the navigator's corrections sending it
# further off). The tests of walking sideways, crabbing and following waypoints use the yaw-hip
# quadruped, whose swing pushes lean 26 degrees off its axis and do add up sideways (heading 90:
# +2.7 cm/s, 8 degrees off).
@pytest.fixture(scope="module")
def yaw_hip_quadruped():
    robot = compiled("quadruped_yaw_hip")
    return robot, learn(robot, record_history=False)


def commanded(robot, learning, command: Command):
    record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=15.0),
                  swing_drive=command.drive(robot, learning.jacobian))
    summary = summarize(record)
    return {**summary.to_dict(), **command.measures(record, summary)}


def test_heading_0_from_the_twitches_swings_as_the_limb_map_does(quadruped):
    robot, learning = quadruped
    signs = [d.swing_sign for d in motor_map(robot).limbs]
    assert np.array_equal(np.sign(steering.drive(robot, learning.jacobian, 0.0)), signs)


def test_the_quadruped_walks_sideways_and_turns_both_ways_from_its_one_twitch_session(yaw_hip_quadruped):
    robot, learning = yaw_hip_quadruped
    left = commanded(robot, learning, Command(heading=90.0))
    assert abs(left["heading_error"]) < 15 and left["speed_along_command"] > 0.02
    for turn, sign in (("left", 1), ("right", -1)):
        assert sign * commanded(robot, learning, Command(turn=turn))["yaw_rate"] > 10


def test_the_quadruped_as_built_turns_both_ways(quadruped):
    """Its knees swing the feet fore and aft, the front ones against the rear ones: a turn."""
    robot, learning = quadruped
    for turn, sign in (("left", 1), ("right", -1)):
        # measured: +9.2 and -9.1 deg/s (the yaw-hip quadruped: 17 both ways)
        assert sign * commanded(robot, learning, Command(turn=turn))["yaw_rate"] > 5


def test_a_robot_that_cannot_crab_is_told_so_before_it_walks_at_a_slant(quadruped, yaw_hip_quadruped,
                                                                         tmp_path, capsys):
    """The quadruped as built pushes across its forward axis at a few per cent of along it; the
    yaw-hip one, which walks sideways, at about half: a heading off the axis warns the first."""
    (built, built_learning), (yaw, yaw_learning) = quadruped, yaw_hip_quadruped
    across, best = steering.crabbing(built, built_learning.jacobian)
    assert across < 0.3 and min(best % 180, 180 - best % 180) < 15  # measured: 0.17, 0 degrees
    assert steering.crabbing(yaw, yaw_learning.jacobian)[0] > 0.4  # measured: 0.48
    run = ["run", "quadruped", "--no-video", "--duration", "1", "--force", "-o", str(tmp_path / "q")]
    assert main([*run, "--heading", "90"]) == 0
    assert "warning: quadruped's limbs push the body across heading 0" in capsys.readouterr().err
    assert main([*run, "--heading", "180"]) == 0  # straight back: no warning
    assert "warning" not in capsys.readouterr().err


def test_a_direction_without_learned_coefficients_is_one_message(capsys):
    assert main(["walk", "quadruped", "--coefficients", "simple", "--heading", "90", "--no-video",
                 "-q", "--duration", "1"]) == 1
    err = capsys.readouterr().err
    assert "--heading needs coefficients learned by this run" in err and "Traceback" not in err


def test_the_quadruped_walks_a_square_of_waypoints_and_comes_back_to_its_start(yaw_hip_quadruped):
    robot, learning = yaw_hip_quadruped
    command = Command(waypoints=((0.5, 0.0), (0.5, 0.5), (0.0, 0.5), (0.0, 0.0)))
    navigator = command.navigator(robot, learning.jacobian)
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


@pytest.mark.parametrize("route", ["0,0", "0.05,0;0,0.05"])
def test_waypoints_reached_where_the_walk_starts_are_refused_before_any_work(route, tmp_path, capsys):
    """Every point within reach of the start: the walk would end at its first tick (it was an
    internal error, exit 70, after twitching)."""
    out = tmp_path / "o"
    assert main(["walk", "quadruped", "--waypoints", route, "--no-video", "-q", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"--waypoints '{route}': every point is within 8 cm of the start" in err
    assert not out.exists()


def test_a_walk_of_no_ticks_is_judged_a_failure_not_an_error(quadruped):
    """What would have raised 'too short to summarize' is a failure the report can state."""
    from modkit.sim.walking import judged

    robot, learning = quadruped
    record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=1.0))
    empty = dataclasses.replace(record, times=record.times[:1])
    summary, failure = judged(empty)
    assert summary is None and "too short to judge" in failure


def test_the_starfish_walks_along_each_of_its_four_axes():
    robot = compiled("starfish4")
    learning = learn(robot, record_history=False)
    for heading in (0.0, 90.0, 180.0, 270.0):
        command = Command(heading=heading)
        record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=20.0),
                      swing_drive=command.drive(robot, learning.jacobian))
        went = command.measures(record, summarize(record))
        assert abs(went["heading_error"]) < 15 and went["speed_along_command"] > 0.02, (heading, went)


def test_a_commanded_case_reports_how_it_followed_the_command(yaw_hip_quadruped):
    from modkit.runs.experiments import Case, run_case
    from modkit.runs.request import Coefficients, RunRequest

    robot, learning = yaw_hip_quadruped
    case = Case("sideways", RunRequest(str(robot.robot.design.file), duration=15.0,
                                       command=Command(heading=90.0),
                                       coefficients=Coefficients.learned(learning)))
    result = run_case(case).result
    assert result.command is not None and abs(result.command["heading_error"]) < 15
    assert result.to_dict()["command"]["speed_along_command"] > 0.02


def test_a_change_of_direction_is_blended_not_jumped():
    pushes = square_robot([(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)])  # as strong any way
    nav = steering.Navigator(pushes, np.array([1.0, 0.0]), [(1.0, 0.0), (1.0, 1.0)], every=1, blend=1.0)
    upright = np.array([1.0, 0.0, 0.0, 0.0])
    first = nav.update(0.0, upright, np.zeros(3))
    assert np.allclose(first, pushes.heading_drive(0.0))  # straight at the first point, from standing
    nav.update(0.1, upright, np.array([0.95, 0.0, 0.0]))  # within 8 cm: reached
    assert len(nav.reached) == 1
    aim = pushes.heading_drive(math.atan2(1.0, 0.05))  # the second point is to the left
    shares = [nav.update(0.1 + 0.1 * k, upright, np.array([0.95, 0.0, 0.0])) for k in range(1, 12)]
    steps = [np.abs(b - a).max() for a, b in zip([first] + shares, shares)]
    assert max(steps) < 0.5 * np.abs(aim - first).max()  # no jump
    assert np.allclose(shares[-1], aim, atol=0.1)  # and there after a second


def test_a_waypoint_run_reports_its_path_and_draws_it(tmp_path):
    out = tmp_path / "run"
    # the yaw-hip quadruped: the quadruped as built misses even a waypoint straight ahead (above)
    assert main(["run", "quadruped_yaw_hip", "--waypoints", "0.3,0", "--duration", "40", "--no-video",
                 "-q", "--output", str(out)]) == 0
    report = (out / "report.md").read_text()
    assert "Sent through 1 waypoint, it reached 1" in report
    assert "![directions](directions.png)" in report and "![walk_path](walk_path.png)" in report
    assert (out / "directions.png").stat().st_size > 20_000
    import json

    doc = json.loads((out / "summary.json").read_text())
    assert doc["waypoints"][0]["distance"] < 0.08 and doc["path_length"] > 0.2


def test_the_video_marks_the_waypoints_on_the_floor_until_reached():
    import mujoco

    from modkit.report.video import REACHED, WAITING, Marks, _add_marks

    robot = compiled("quadruped")
    scene = mujoco.MjvScene(robot.model, maxgeom=200)
    data = mujoco.MjData(robot.model)
    mujoco.mj_forward(robot.model, data)
    marks = Marks(np.array([[0.5, 0.0], [0.5, 0.5]]), (10, 10_000))
    for frame, colours in ((0, [WAITING, WAITING]), (10, [REACHED, WAITING])):
        mujoco.mjv_updateScene(robot.model, data, mujoco.MjvOption(), mujoco.MjvPerturb(),
                               mujoco.MjvCamera(), mujoco.mjtCatBit.mjCAT_ALL, scene)
        before = scene.ngeom
        _add_marks(scene, marks, frame)
        assert scene.ngeom == before + 2
        added = [scene.geoms[before + i] for i in range(2)]
        assert [tuple(np.round(g.pos[:2], 3)) for g in added] == [(0.5, 0.0), (0.5, 0.5)]
        assert all(np.allclose(g.rgba, c) for g, c in zip(added, colours))


def test_a_crabbing_walk_reports_its_crab_angle_as_its_path_shows_it(yaw_hip_quadruped):
    robot, learning = yaw_hip_quadruped
    command = Command(heading=30.0)  # sent 30 degrees to the left of its forward axis: it crabs
    record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=30.0),
                  swing_drive=command.drive(robot, learning.jacobian))
    summary = summarize(record)
    keep = record.times >= summary.measured_from
    # the path, step by step, in the frame of the body's axis at that step (it turns a little)
    axis = np.unwrap(record.heading)[keep][:-1] + math.atan2(record.forward[1], record.forward[0])
    dx, dy = np.diff(record.body[keep][:, :2], axis=0).T
    along = float(np.sum(dx * np.cos(axis) + dy * np.sin(axis)))
    across = float(np.sum(-dx * np.sin(axis) + dy * np.cos(axis)))
    assert abs(summary.yaw_rate) < 1.0  # nearly straight
    assert summary.crab_angle == pytest.approx(math.degrees(math.atan2(across, along)), abs=1.0)
    assert summary.to_dict()["crab_angle"] == summary.crab_angle and summary.crab_angle > 15
