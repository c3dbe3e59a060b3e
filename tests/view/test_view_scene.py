"""Issue 30: the marks ``modkit view`` draws over the robot, as ``modkit render`` marks its
picture: every limb's label and paper index at its foot, coloured by stance in a replay; the
servos in their role's colour, the twitching one labelled; the load cells; the forward arrow
along the design's forward axis, turning with the body; the waypoints."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from conftest import compiled

from modkit.design.graph import Role
from modkit.report.render import ROLE_STYLE
from modkit.report.video import STANCE_RGB, SWING_RGB
from modkit.view.scene import Moment, ViewScene, marks


@pytest.fixture(scope="module")
def hexapod():
    robot = compiled("hexapod")
    data = mujoco.MjData(robot.model)
    mujoco.mj_resetDataKeyframe(robot.model, data, 0)
    mujoco.mj_kinematics(robot.model, data)
    return robot, ViewScene.of(robot.model, robot.limb_map), data


def _labelled(geoms) -> dict[str, mujoco.MjvGeom]:
    return {g.label: g for g in geoms if g.label}


def test_every_limb_is_labelled_at_its_foot_with_its_paper_index(hexapod):
    robot, scene, data = hexapod
    geoms = _labelled(marks(scene, data))
    for limb in robot.limb_map.limbs:
        g = geoms[f"{limb.label} ({limb.ccw_index})"]
        assert np.linalg.norm(g.pos[:2] - np.array(limb.foot_position[:2])) < 0.02  # the foot, as mapped


def test_the_servos_take_their_roles_colours_and_the_cells_are_marked(hexapod):
    robot, scene, data = hexapod
    geoms = marks(scene, data)
    m = robot.limb_map
    spheres = [g for g in geoms if g.type == mujoco.mjtGeom.mjGEOM_SPHERE]
    servo_marks = spheres[len(m.limbs):]
    assert len(servo_marks) == len(m.servos)
    for s, g in zip(m.servos, servo_marks):
        want = ROLE_STYLE[s.role][1].lstrip("#")
        assert np.allclose(g.rgba[:3], [int(want[i:i + 2], 16) / 255 for i in (0, 2, 4)], atol=1e-6)
        assert np.allclose(g.pos, data.xanchor[robot.index.joints[s.name]])
    assert {s.role for s in m.servos} >= {Role.LIFT, Role.SWING}
    boxes = [g for g in geoms if g.type == mujoco.mjtGeom.mjGEOM_BOX]
    assert len(boxes) == len(m.addresses.forces)


def test_the_forward_arrow_points_the_designs_forward_way_and_turns_with_the_body(hexapod):
    robot, scene, data = hexapod
    arrow = _labelled(marks(scene, data))["forward"]
    direction = np.asarray(arrow.mat).reshape(3, 3)[:, 2]
    assert np.allclose(direction, robot.limb_map.forward, atol=1e-6)
    turned = mujoco.MjData(robot.model)
    turned.qpos[:] = data.qpos
    yaw = math.radians(90)
    turned.qpos[3:7] = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
    mujoco.mj_kinematics(robot.model, turned)
    direction = np.asarray(_labelled(marks(scene, turned))["forward"].mat).reshape(3, 3)[:, 2]
    f = np.asarray(robot.limb_map.forward)
    assert np.allclose(direction, [-f[1], f[0], 0.0], atol=1e-6)


def test_a_replayed_moment_colours_the_feet_by_stance_and_labels_the_twitch(hexapod):
    robot, scene, data = hexapod
    n = len(robot.limb_map.limbs)
    stance = tuple(i % 2 == 0 for i in range(n))
    feet = marks(scene, data, Moment(stance=stance))[:n]
    for down, g in zip(stance, feet):
        assert np.allclose(g.rgba[:3], STANCE_RGB if down else SWING_RGB)
    geoms = _labelled(marks(scene, data, Moment(twitch=(3, -1))))
    name = robot.limb_map.servos[3].name
    twitching = geoms[f"twitch {name} -"]
    assert twitching.size[0] > marks(scene, data)[n + 3].size[0]  # larger than the others


def test_waypoints_lie_on_the_floor_and_labels_can_be_left_out(hexapod):
    _, scene, data = hexapod
    geoms = marks(scene, data, Moment(waypoints=((0.5, 0.0), (0.5, 0.5))))
    points = {g.label: g for g in geoms if g.label.startswith("waypoint")}
    assert set(points) == {"waypoint 1", "waypoint 2"} and points["waypoint 2"].pos[1] == 0.5
    assert not any(g.label for g in marks(scene, data, Moment(waypoints=((1.0, 1.0),)), labels=False))
