"""Link inertials (modkit/assembly/inertia.py): a link's bodies summed about its centre of mass,
by the parallel-axis theorem for bodies off it and rotated with bodies turned in it; every link
together weighs the robot, and MuJoCo's model carries the same masses."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import compiled

from modkit import geometry as geo
from modkit.assembly.inertia import link_inertial


@pytest.fixture(scope="module")
def body():
    """The yaw-hip quadruped's central body (the spine's one body), as if alone in a link at its
    origin."""
    spine = next(b for b in compiled("quadruped_yaw_hip").robot.bodies if b.part_type.name == "spine")
    return dataclasses.replace(spine, in_link=np.eye(4))


def test_one_body_at_the_link_origin_is_its_own_mass_properties(body):
    mp = body.body.mass_properties
    inertial = link_inertial((body,))
    assert inertial.mass == pytest.approx(mp.mass)
    np.testing.assert_allclose(inertial.com, mp.com, atol=1e-15)
    np.testing.assert_allclose(inertial.inertia, mp.inertia_matrix, atol=1e-15)


def test_two_bodies_either_side_add_the_parallel_axis_term(body):
    d = 0.1
    mp = body.body.mass_properties
    pair = tuple(dataclasses.replace(body, in_link=geo.translation([s * d, 0.0, 0.0])) for s in (1, -1))
    inertial = link_inertial(pair)
    assert inertial.mass == pytest.approx(2 * mp.mass)
    np.testing.assert_allclose(inertial.com, mp.com, atol=1e-12)  # midway: the body's own com
    expected = 2 * mp.inertia_matrix + 2 * mp.mass * d ** 2 * np.diag([0.0, 1.0, 1.0])
    np.testing.assert_allclose(inertial.inertia, expected, rtol=1e-9, atol=1e-15)


def test_a_body_turned_in_its_link_has_its_inertia_turned(body):
    R = geo.axis_angle([0.0, 0.0, 1.0], math.pi / 2)
    mp = body.body.mass_properties
    turned = link_inertial((dataclasses.replace(body, in_link=geo.transform(R, [0.0, 0.0, 0.0])),))
    np.testing.assert_allclose(turned.inertia, R @ mp.inertia_matrix @ R.T, atol=1e-15)
    # the spine is longer (x) than wide (y): turned a quarter, its moments about x and y swap
    assert turned.inertia[0, 0] == pytest.approx(mp.inertia_matrix[1, 1])
    assert turned.inertia[1, 1] == pytest.approx(mp.inertia_matrix[0, 0])
    np.testing.assert_allclose(turned.inertia, turned.inertia.T)


def test_the_links_weigh_the_robot_and_the_model_has_their_masses(design_name):
    c = compiled(design_name)
    robot = c.robot
    inertials = {link.name: link_inertial(robot.bodies_in(link.name)) for link in robot.links}
    assert sum(i.mass for i in inertials.values()) == pytest.approx(robot.total_mass)
    for name, inertial in inertials.items():
        assert c.model.body_mass[c.model.body(name).id] == pytest.approx(inertial.mass), name
        assert np.all(np.linalg.eigvalsh(inertial.inertia) > 0), name
