"""The URDF writer (modkit/export/urdf.py): a link per link with the summed inertial, servo joints
revolute with the catalogue's limits, a fixed joint in each load cell, meshes below the folder
asked for, and the ``<mujoco>`` element that tells MuJoCo's importer where they are."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import compiled

from modkit.assembly.inertia import link_inertial
from modkit.export.urdf import build_urdf, urdf_xml


@pytest.fixture(scope="module")
def robot():
    return compiled("hexapod").robot


def test_links_carry_the_summed_inertials_and_joints_the_servos_limits(robot):
    urdf = build_urdf(robot).robot
    assert [link.name for link in urdf.links] == [link.name for link in robot.links]
    for link in urdf.links:
        inertial = link_inertial(robot.bodies_in(link.name))
        assert link.inertial.mass == pytest.approx(inertial.mass)
        np.testing.assert_allclose(link.inertial.origin[:3, 3], inertial.com)
        np.testing.assert_allclose(link.inertial.inertia, inertial.inertia)
    joints = {j.name: j for j in urdf.joints}
    assert {n for n, j in joints.items() if j.type == "revolute"} == set(robot.servos)
    assert {n for n, j in joints.items() if j.type == "fixed"} == {f"{c}.sensor" for c in robot.load_cells}
    for joint in robot.revolute_joints:
        limit, servo = joints[joint.name].limit, joint.servo
        assert (limit.lower, limit.upper) == servo.range.value
        assert (limit.effort, limit.velocity) == (servo.stall_torque.value, servo.no_load_speed.value)
        np.testing.assert_allclose(joints[joint.name].axis, joint.axis)


def test_meshes_are_named_below_the_folder_asked_for_and_the_importer_is_told(robot):
    root = ET.fromstring(urdf_xml(build_urdf(robot, "shapes"), "shapes"))
    meshes = {m.get("filename") for m in root.iter("mesh")}
    assert meshes == {f"shapes/{b.mesh_name}.stl" for b in robot.bodies + robot.connectors}
    (compiler,) = root.findall("mujoco/compiler")
    assert compiler.get("meshdir") == "shapes" and compiler.get("angle") == "radian"
    assert root.get("name") == robot.design.name
    collisions = sum(len(b.body.shapes) for b in robot.bodies + robot.connectors)
    assert len(root.findall("link/collision")) == collisions  # every primitive shape
