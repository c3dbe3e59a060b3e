"""The URDF writer (modkit/export/urdf.py): a link per link with the summed inertial, servo joints
revolute with the catalogue's limits, a fixed joint in each load cell, meshes below the folder
asked for, and the ``<mujoco>`` element that tells MuJoCo's importer where they are. Written with
lxml, without yourdfpy or trimesh (issue 28), and byte for byte the document yourdfpy wrote
(urdf_reference.py) for every shipped design and printed family member."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import trimesh.transformations as tra
from conftest import REPO, compiled
from urdf_reference import yourdfpy_urdf_xml

from modkit import geometry as geo
from modkit.assembly.inertia import link_inertial
from modkit.catalogue.part_type import Sourced
from modkit.design.dsl import load_design
from modkit.export.compiler import compile_design
from modkit.export.urdf import build_urdf, rpy, urdf_xml

FAMILIES = REPO / "designs" / "families"


@pytest.fixture(scope="module")
def robot():
    return compiled("hexapod").robot


def test_links_carry_the_summed_inertials_and_joints_the_servos_limits(robot):
    urdf = build_urdf(robot)
    assert urdf.name == robot.design.name
    assert [link.name for link in urdf.links] == [link.name for link in robot.links]
    for link in urdf.links:
        inertial = link_inertial(robot.bodies_in(link.name))
        assert link.inertial.mass == pytest.approx(inertial.mass)
        np.testing.assert_allclose(link.inertial.com, inertial.com)
        np.testing.assert_allclose(link.inertial.inertia, inertial.inertia)
    joints = {j.name: j for j in urdf.joints}
    assert {n for n, j in joints.items() if j.type == "revolute"} == set(robot.servos)
    assert {n for n, j in joints.items() if j.type == "fixed"} == {f"{c}.sensor" for c in robot.load_cells}
    for joint in robot.revolute_joints:
        limit, servo = joints[joint.name].limit, joint.servo
        assert (limit.lower, limit.upper) == servo.range.value
        assert (limit.effort, limit.velocity) == (servo.stall_torque.value, servo.no_load_speed.value)
        np.testing.assert_allclose(joints[joint.name].axis, joint.axis)
    assert all(j.axis is None and j.limit is None and j.dynamics is None
               for j in joints.values() if j.type == "fixed")


def test_meshes_are_named_below_the_folder_asked_for_and_the_importer_is_told(robot):
    root = ET.fromstring(urdf_xml(build_urdf(robot, "shapes"), "shapes"))
    meshes = {m.get("filename") for m in root.iter("mesh")}
    assert meshes == {f"shapes/{b.mesh_name}.stl" for b in robot.bodies + robot.connectors}
    (compiler,) = root.findall("mujoco/compiler")
    assert compiler.get("meshdir") == "shapes" and compiler.get("angle") == "radian"
    assert root.get("name") == robot.design.name
    collisions = sum(len(b.body.shapes) for b in robot.bodies + robot.connectors)
    assert len(root.findall("link/collision")) == collisions  # every primitive shape


def test_the_document_is_byte_for_byte_the_one_yourdfpy_wrote(design_name):
    robot = compiled(design_name).robot
    assert urdf_xml(build_urdf(robot)) == yourdfpy_urdf_xml(robot)
    assert compiled(design_name).urdf_bytes == yourdfpy_urdf_xml(robot)


def test_below_another_mesh_folder_too(robot):
    assert urdf_xml(build_urdf(robot, "shapes"), "shapes") == yourdfpy_urdf_xml(robot, "shapes")


@pytest.mark.parametrize("family,settings", [
    ("legged.yaml", None),
    ("printed_legged.yaml", None),
    ("printed_legged.yaml", {"pairs": "2", "femur_length": "0.2", "spacing": "0.125"}),
    ("printed_legged.yaml", {"pairs": "5", "femur_length": "0.0351", "spacing": "0.0937"})])
def test_family_members_and_printed_parts_are_written_as_yourdfpy_wrote_them(family, settings):
    robot = compile_design(load_design(FAMILIES / family, settings)).robot
    assert urdf_xml(build_urdf(robot)) == yourdfpy_urdf_xml(robot)


def _whole_numbers(robot):
    """``robot`` with the servos' colour and torque, and their range's lower end, as a part file
    may give them: whole numbers (``color: [1, 0, 0, 1]``), and the other parts' colour mixed."""
    bodies = tuple(dataclasses.replace(b, part_type=dataclasses.replace(
        b.part_type, color=(1, 0, 0, 1) if b.part_type.servo else (0, 0.5, 1, 1)))
        for b in robot.bodies)
    joints = []
    for j in robot.joints:
        servo = j.part_type.servo
        if servo is not None:
            servo = dataclasses.replace(servo, stall_torque=Sourced(2, "whole"),
                                        range=Sourced((-2, servo.range.value[1]), "whole below"))
        joints.append(dataclasses.replace(j, part_type=dataclasses.replace(j.part_type, servo=servo)))
    return dataclasses.replace(robot, bodies=bodies, joints=tuple(joints))


def test_whole_numbers_stay_whole_as_yourdfpy_wrote_them(robot):
    """A vector of integers is written as integers, one with a fraction among them as floats, a
    single integer as an integer: numpy's and Python's ``str``, what yourdfpy wrote."""
    whole = _whole_numbers(robot)
    text = urdf_xml(build_urdf(whole))
    assert text == yourdfpy_urdf_xml(whole)
    root = ET.fromstring(text)
    colours = {m.get("name"): m.find("color").get("rgba") for m in root.findall("material")}
    assert colours["ax12a"] == "1 0 0 1" and colours["foot"] == "0.0 0.5 1.0 1.0"
    limits = [j.find("limit") for j in root.findall("joint") if j.get("type") == "revolute"]
    assert {(limit.get("effort"), limit.get("lower")) for limit in limits} == {("2", "-2")}


def _from_rpy(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), URDF's meaning of an origin's ``rpy``."""
    z, y, x = np.eye(3)[::-1]
    return geo.axis_angle(z, yaw) @ geo.axis_angle(y, pitch) @ geo.axis_angle(x, roll)


def _rotations():
    """Seeded random rotations, the same turned to a pitch of exactly +-90 degrees (gimbal lock,
    where cos(pitch) is rounding noise or zero), and the quarter turns of the kit's ports."""
    rng = np.random.default_rng(28)
    for _ in range(200):
        yield geo.axis_angle(rng.normal(size=3), rng.uniform(-np.pi, np.pi))
    for _ in range(50):
        roll, yaw = rng.uniform(-np.pi, np.pi, size=2)
        pitch = rng.choice([-np.pi / 2, np.pi / 2])
        yield _from_rpy(roll, pitch, yaw)
    quarter = [np.round(geo.axis_angle(axis, k * np.pi / 2)) for axis in np.eye(3) for k in range(4)]
    for a in quarter:
        for b in quarter:
            yield a @ b


def test_rpy_is_trimeshs_euler_angles_to_the_last_bit_and_rebuilds_the_rotation():
    """URDF's roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) equal trimesh's ``euler_from_matrix``
    as text (a -0.0 is not a 0.0), so the origins read as yourdfpy wrote them, gimbal lock included."""
    locked = 0
    for R in _rotations():
        T = geo.transform(R, (0.1, -0.2, 0.3))
        angles = rpy(T)
        assert list(map(str, angles)) == list(map(str, tra.euler_from_matrix(T)))
        roll, pitch, yaw = angles
        np.testing.assert_allclose(_from_rpy(roll, pitch, yaw), R, atol=1e-9)
        locked += yaw == 0.0 and abs(abs(pitch) - np.pi / 2) < 1e-7
    assert locked >= 50


def test_writing_a_urdf_imports_neither_yourdfpy_nor_trimesh():
    """Issue 28: yourdfpy and trimesh cost 0.7-0.9 s of CPU to import; a kit design compiles
    without trimesh (tests/catalogue/test_derived.py), and its URDF is written without either."""
    code = ("import hashlib, json, sys; from modkit import compile_design; from modkit.shipped import "
            "shipped_designs; data = compile_design(shipped_designs()['quadruped']).urdf_bytes; "
            "print(json.dumps([hashlib.sha256(data).hexdigest(), sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('yourdfpy', 'trimesh'))]))")
    out = subprocess.run([sys.executable, "-c", f"import sys; sys.path.insert(0, {str(REPO)!r}); {code}"],
                         capture_output=True, text=True, check=True, cwd=REPO)
    digest, heavy = json.loads(out.stdout)
    assert heavy == []
    assert digest == hashlib.sha256(yourdfpy_urdf_xml(compiled("quadruped").robot)).hexdigest()
