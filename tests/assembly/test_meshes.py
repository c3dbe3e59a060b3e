"""Meshes of the part bodies (modkit/assembly/meshes.py): one binary STL per part type and body
the robot uses, closed, the size of the body's shapes, and made once per part type."""

from __future__ import annotations

import io
import struct

import numpy as np
import trimesh
from conftest import compiled

from modkit.assembly.meshes import robot_meshes
from modkit.catalogue.shapes import body_mesh


def test_one_mesh_per_part_type_and_body_the_robot_uses(design_name):
    robot = compiled(design_name).robot
    meshes = robot_meshes(robot)
    assert set(meshes) == {b.mesh_name for b in robot.bodies + robot.connectors}
    for name, data in meshes.items():
        (triangles,) = struct.unpack("<I", data[80:84])  # a binary STL: header, count, 50 bytes each
        assert triangles > 0 and len(data) == 84 + 50 * triangles, name


def test_a_mesh_is_closed_and_spans_the_bodys_shapes(catalogue):
    shapes = catalogue.parts["spine"].body("main").shapes
    assert {s.kind.value for s in shapes} == {"box"} and {s.axis for s in shapes} == {"z"}
    mesh = trimesh.load(io.BytesIO(body_mesh(shapes)), file_type="stl")
    assert mesh.is_watertight
    low = np.min([np.array(s.pos) - np.array(s.size) / 2 for s in shapes], axis=0)
    high = np.max([np.array(s.pos) + np.array(s.size) / 2 for s in shapes], axis=0)
    np.testing.assert_allclose(mesh.bounds, [low, high], atol=1e-9)
    largest = max(np.prod(s.size) for s in shapes)
    assert largest <= mesh.volume <= sum(np.prod(s.size) for s in shapes)  # overlaps counted once


def test_a_part_types_mesh_is_made_once():
    robot = compiled("hexapod").robot
    first = robot_meshes(robot)
    again = robot_meshes(robot)
    assert all(again[name] is data for name, data in first.items())
