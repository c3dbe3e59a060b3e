"""The part catalogue, tested as data."""

from __future__ import annotations

import numpy as np
import pytest

from modkit import geometry as geo
from modkit.assembly.robot import assemble
from modkit.catalogue.parts import PartKind, load_catalogue
from modkit.catalogue.shapes import Shape, ShapeKind, mass_properties
from modkit.design.graph import DesignBuilder


def sourced_fields(part):
    for b in part.bodies:
        yield f"{b.name}.mass", b.mass
    if part.servo:
        for name in ("point", "range", "resolution", "stall_torque", "no_load_speed", "kp",
                     "damping", "armature", "frictionloss"):
            yield name, getattr(part.servo, name)
    if part.contact:
        yield "friction", part.contact.friction
        yield "solref", part.contact.solref
    if part.length:
        yield "length", part.length


def test_every_number_has_a_source(catalogue):
    for part in catalogue.parts.values():
        for name, q in sourced_fields(part):
            assert q.source.strip(), f"{part.name}.{name} has no source"
        for b in part.bodies:
            assert b.geometry_source.strip(), f"{part.name}.{b.name} geometry has no source"


def test_kit_parts_are_present_with_documented_masses(catalogue):
    kinds = {p.kind for p in catalogue.parts.values()}
    assert kinds == set(PartKind)
    servo = catalogue["ax12a"]
    assert servo.mass == pytest.approx(0.0546)  # Robotis e-manual
    assert len(servo.ports) <= 5 and any(p.body == "horn" for p in servo.ports)
    assert servo.servo.stall_torque.value == pytest.approx(1.5)
    assert servo.servo.range.value == pytest.approx((-2.618, 2.618))
    for p in catalogue.parts.values():
        if p.kind in (PartKind.BODY, PartKind.STRUCTURE):
            assert len(p.ports) <= 8


def test_port_frames_are_orthonormal(catalogue):
    for part in catalogue.parts.values():
        names = [p.name for p in part.ports]
        assert len(names) == len(set(names))
        for p in part.ports:
            R = p.frame()[:3, :3]
            assert np.allclose(R.T @ R, np.eye(3), atol=1e-9), (part.name, p.name)
            assert np.linalg.det(R) == pytest.approx(1.0)
            assert p.body in [b.name for b in part.bodies]


def test_every_port_of_every_part_can_be_mated(catalogue):
    """Connect each port to the body's front port: the two port frames then face
    each other one connector length apart, with their reference axes aligned."""
    L = catalogue.connector.length.value
    for part in catalogue.parts.values():
        if part.kind is PartKind.CONNECTOR:
            continue
        for port in part.ports:
            for turn in (0, 90):
                b = DesignBuilder("probe", root="body", root_type="spine")
                b.add("x", part.name)
                b.connect("body.front", f"x.{port.name}", turn)
                robot = assemble(b.build(), catalogue)
                body = robot.bodies_of("body")[0].world @ catalogue["spine"].port("front").frame()
                child = robot.bodies_of("x")[0].world @ port.frame()
                assert np.allclose(child[:3, 3], body[:3, 3] + L * body[:3, 2], atol=1e-9)
                assert np.allclose(child[:3, 2], -body[:3, 2], atol=1e-9)
                expected_ref = geo.axis_angle(body[:3, 2], np.radians(turn)) @ body[:3, 0]
                assert np.allclose(child[:3, 0], expected_ref, atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_box_inertia_matches_the_analytic_formula(seed):
    rng = np.random.default_rng(seed)
    size = tuple(rng.uniform(0.01, 0.1, 3))
    mass = float(rng.uniform(0.01, 1.0))
    mp = mass_properties((Shape(ShapeKind.BOX, size, tuple(rng.uniform(-0.1, 0.1, 3))),), mass)
    a, b, c = size
    expected = mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    assert np.allclose(np.diag(mp.inertia_matrix), expected, rtol=1e-9)
    assert mp.mass == mass


def test_half_sphere_mass_properties():
    """Centre of mass of a solid half-sphere lies 3r/8 from its flat face."""
    r = 0.012
    mp = mass_properties((Shape(ShapeKind.HEMISPHERE, (r,)),), 0.006)
    assert mp.com[2] == pytest.approx(-3 * r / 8, rel=0.02)
    assert mp.inertia_matrix[2, 2] == pytest.approx(2 / 5 * 0.006 * r * r, rel=0.02)


def test_a_broken_part_file_is_reported_with_its_location(tmp_path, catalogue):
    for p in catalogue.parts.values():
        (tmp_path / f"{p.name}.yaml").write_text(open(p.file).read())
    text = (tmp_path / "hub.yaml").read_text().replace("mass: {value: 0.006", "mass: {valu: 0.006")
    (tmp_path / "hub.yaml").write_text(text)
    from modkit.errors import CatalogueError

    with pytest.raises(CatalogueError) as err:
        load_catalogue(tmp_path)
    messages = [str(p) for p in err.value.problems]
    assert any("hub.yaml:9:12:" in m and "no field 'valu'" in m and "value" in m for m in messages)
