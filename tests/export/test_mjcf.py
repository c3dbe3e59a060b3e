"""The MuJoCo scene (modkit/export/mjcf.py): one body per link posed as assembled in the neutral
keyframe, the servos' actuators and joints with the catalogue's numbers, robot geoms that meet
the floor only, and the names it reports there to be found."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import compiled

from modkit.assembly.meshes import robot_meshes
from modkit.controller.protocol import CONTROL_PERIOD
from modkit.export.mjcf import (
    COLLISION_GROUP,
    ROBOT_CONAFFINITY,
    ROBOT_CONTYPE,
    TIMESTEP,
    build_spec,
    shape_geom_name,
)


@pytest.fixture(scope="module")
def scene():
    robot = compiled("quadruped").robot
    spec, names = build_spec(robot, robot_meshes(robot))
    return robot, spec.compile(), names


def test_the_neutral_keyframe_poses_every_link_as_assembled(scene):
    robot, model, _ = scene
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("neutral").id)
    mujoco.mj_forward(model, data)
    assert model.nbody == len(robot.links) + 1  # and the world
    for link in robot.links:
        body = model.body(link.name).id
        np.testing.assert_allclose(data.xpos[body], link.world[:3, 3], atol=1e-12)
        np.testing.assert_allclose(data.xmat[body].reshape(3, 3), link.world[:3, :3], atol=1e-12)
    assert np.all(data.ctrl == 0.0)


def test_each_servo_has_its_hinge_and_actuator_with_the_catalogues_numbers(scene):
    robot, model, names = scene
    assert set(names.joints) == set(names.actuators) == set(robot.servos)
    for joint in robot.revolute_joints:
        servo = joint.servo
        hinge = model.joint(names.joints[joint.name])
        assert hinge.type == mujoco.mjtJoint.mjJNT_HINGE
        assert hinge.damping[0] == pytest.approx(servo.damping.value)
        # damping is what stops a saturated servo: the damping identified from the real servo's
        # step recordings (parts/ax12a.yaml) stops it at 1.5 / 0.192 = 7.8 rad/s, faster than the
        # datasheet's no-load speed (6.18 rad/s; the recordings' full-command speeds: 6.3-7.5)
        assert servo.stall_torque.value / servo.damping.value == pytest.approx(7.8, abs=0.05)
        assert servo.stall_torque.value / servo.damping.value > servo.no_load_speed.value
        assert hinge.armature[0] == pytest.approx(servo.armature.value)
        assert hinge.frictionloss[0] == pytest.approx(servo.frictionloss.value)
        np.testing.assert_allclose(hinge.range, servo.range.value)
        actuator = model.actuator(names.actuators[joint.name])
        assert actuator.gainprm[0] == pytest.approx(servo.kp.value)
        np.testing.assert_allclose(actuator.forcerange, [-servo.stall_torque.value, servo.stall_torque.value])


def test_robot_geoms_meet_the_floor_and_not_each_other(scene):
    robot, model, names = scene
    floor = model.geom(names.floor)
    collision = [g for g in range(model.ngeom) if model.geom_group[g] == COLLISION_GROUP]
    assert collision
    for g in collision:
        assert (model.geom_contype[g], model.geom_conaffinity[g]) == (ROBOT_CONTYPE, ROBOT_CONAFFINITY)
    meets = lambda a_type, a_aff, b_type, b_aff: bool(a_type & b_aff or b_type & a_aff)
    assert meets(ROBOT_CONTYPE, ROBOT_CONAFFINITY, floor.contype[0], floor.conaffinity[0])
    assert not meets(ROBOT_CONTYPE, ROBOT_CONAFFINITY, ROBOT_CONTYPE, ROBOT_CONAFFINITY)


def test_the_names_it_reports_are_in_the_model(scene):
    robot, model, names = scene
    assert model.opt.timestep == TIMESTEP and CONTROL_PERIOD / TIMESTEP == pytest.approx(10)
    assert model.body(names.root_body).id == 1
    for sensor in [*names.forces.values(), *names.imu.values()]:
        model.sensor(sensor)  # KeyError if it is not there
    assert set(names.forces) == set(robot.load_cells) and set(names.feet) == set(robot.feet)
    for foot, geom in names.feet.items():
        assert geom == shape_geom_name(foot, robot.bodies_of(foot)[0].body.name, 0)
        assert model.geom(geom).type == mujoco.mjtGeom.mjGEOM_SPHERE  # the rubber dome
