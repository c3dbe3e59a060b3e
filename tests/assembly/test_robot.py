"""Assembly (modkit/assembly/robot.py): every connection puts the child's port on the parent's, one
connector further along its normal, facing it, turned by the connection's turn; rigid bodies are
grouped into links hung from the servos' and load cells' joints, parent before child; the robot
stands on its lowest foot; and ``check_references`` finds every reference problem of a design
made in Python, where no YAML reader has checked its names."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import LEG, with_second_leg

from modkit.assembly.robot import FOOT_GAP, GROUND_TOLERANCE, Robot, assemble, check_references
from modkit.design.dsl import parse_design
from modkit.design.graph import DesignBuilder
from modkit.errors import DesignError


@pytest.fixture(scope="module")
def leg(catalogue) -> Robot:
    return assemble(parse_design(LEG, "probe.yaml"), catalogue)


def port_world(robot: Robot, ref) -> np.ndarray:
    """World pose (4x4) of the port ``ref`` (a PortRef) at the neutral pose."""
    body = robot.bodies_of(ref.part)[0]  # every body of a part carries the part's pose
    return body.world @ body.part_type.port(ref.port).frame()


def test_every_connection_puts_the_childs_port_one_connector_out_facing_the_parents(leg, catalogue):
    length = float(catalogue.connector.length.value)
    assert leg.design.connections  # the probe leg has seven
    for c in leg.design.connections:
        a, b = port_world(leg, c.a), port_world(leg, c.b)
        normal_a, normal_b = a[:3, 2], b[:3, 2]
        assert b[:3, 3] == pytest.approx(a[:3, 3] + length * normal_a, abs=1e-12), str(c.a)
        assert normal_b == pytest.approx(-normal_a, abs=1e-12)  # facing each other
        # the child's reference axis is the parent's turned by the connection's turn about its normal
        turned = math.cos(math.radians(c.turn)) * a[:3, 0] + math.sin(math.radians(c.turn)) * a[:3, 1]
        assert b[:3, 0] == pytest.approx(turned, abs=1e-12), f"{c.a} - {c.b} turned {c.turn}"


def test_the_robot_stands_on_its_lowest_foot_and_nothing_reaches_below_it(leg):
    assert leg.lowest_point("foot")[2] == pytest.approx(0.0, abs=1e-12)
    for part in leg.design.parts:
        assert leg.lowest_point(part.name)[2] >= -GROUND_TOLERANCE, part.name
    # the body is lifted off the floor by the leg: its frame sits above the foot
    assert leg.link("body").world[2, 3] > 0.05
    assert leg.forward() == pytest.approx([1.0, 0.0, 0.0])  # forward: +x of the root, unturned
    assert leg.warnings == ()


def test_links_hang_from_the_servo_and_load_cell_joints_parent_before_child(leg):
    assert [(l.name, l.parent_joint) for l in leg.links] == [
        ("body", None), ("hip", "hip"), ("knee", "knee"), ("cell.sensor", "cell.sensor")]
    assert [(j.name, j.revolute, j.parent, j.child) for j in leg.joints] == [
        ("hip", True, "body", "hip"), ("knee", True, "hip", "knee"),
        ("cell.sensor", False, "knee", "cell.sensor")]
    assert [j.name for j in leg.revolute_joints] == ["hip", "knee"] == list(leg.servos)
    assert (leg.feet, leg.load_cells, leg.root_part) == (("foot",), ("cell",), "body")
    for j in leg.joints:  # each joint's origin is its child link's frame in its parent's
        assert leg.link(j.child).world == pytest.approx(leg.link(j.parent).world @ j.origin, abs=1e-12)
        point, axis = leg.joint_world(j)
        assert np.linalg.norm(axis) == pytest.approx(1.0)
        assert point == pytest.approx(leg.link(j.child).world[:3, 3])
    for j in leg.revolute_joints:  # a servo's joint sits on its axis point, turning about its axis
        part = leg.bodies_of(j.part)[0].world
        assert leg.joint_world(j)[0] == pytest.approx((part @ [*j.servo.point.value, 1.0])[:3], abs=1e-12)
        assert leg.joint_world(j)[1] == pytest.approx(part[:3, :3] @ np.array(j.servo.axis), abs=1e-12)
    assert leg.sensing_link("cell") == "cell.sensor"
    assert [j.name for j in leg.link_path("cell.sensor")] == ["hip", "knee", "cell.sensor"]
    assert leg.subtree("knee") == {"knee", "cell.sensor"}
    assert leg.subtree("body") == {l.name for l in leg.links}
    assert leg.joint("knee").parent == "hip"


def test_every_body_is_placed_in_its_link_and_every_connection_is_a_connector(leg, catalogue):
    assert [(b.part, b.body.name, b.link) for b in leg.bodies_of("hip")] == [
        ("hip", "case", "body"), ("hip", "horn", "hip")]  # the case rides on the body, the horn turns
    assert {b.link for b in leg.bodies_of("foot")} == {"cell.sensor"}  # below the sensing plane
    for b in leg.bodies + leg.connectors:
        assert leg.link(b.link).world @ b.in_link == pytest.approx(b.world, abs=1e-12), b.part
    assert len(leg.connectors) == len(leg.design.connections)
    parts = sum(catalogue[p.part_type].mass for p in leg.design.parts)
    connectors = len(leg.design.connections) * catalogue.connector.mass
    assert leg.total_mass == pytest.approx(parts + connectors)
    in_knee = leg.bodies_in("knee")  # the knee's horn and what hangs rigidly from it, connectors too
    assert sorted(b.part for b in in_knee if b not in leg.connectors) == [
        "ankle", "cell", "femur", "hub", "knee"]
    assert sorted(b.part for b in in_knee if b in leg.connectors) == [
        "ankle.px~cell.top", "femur.end_b~ankle.ny", "hub.pz~femur.end_a", "knee.horn~hub.nx"]


def test_a_foot_hanging_above_the_floor_is_a_located_warning_not_an_error(catalogue):
    robot = assemble(parse_design(with_second_leg(femur="beam_40", hip_turn=90, knee_port="left",
                                                  knee_turn=270, ankle_port="px"), "two.yaml"), catalogue)
    [w] = robot.warnings
    assert (w.code, w.subject, w.is_error) == ("foot-off-floor", "foot2", False)
    gap = robot.lowest_point("foot2")[2]
    assert gap > FOOT_GAP and f"{gap * 1000:.1f} mm above the floor" in w.message
    assert w.location.file == "two.yaml" and w.location.line == with_second_leg().splitlines().index(
        "  foot2: foot") + 1


def built(turn=90, root_type="spine"):
    """A design made in Python with five mistakes that no reader has seen."""
    b = DesignBuilder("probe", root="body", root_type=root_type)
    b.add("hip", "ax12a")
    b.add("foot", "fot")  # no such part type
    b.connect("body.left_mid", "hip.bottm", turn=turn)  # no such port
    b.connect("hip.horn", "hip.back")  # itself
    b.connect("body.left_mid", "foot.mount")  # body.left_mid again
    b.connect("hip.horn", "knee.left")  # no part 'knee' (and hip.horn again)
    b.override("elbow", role="lift")  # no such servo
    return b.build()


def test_check_references_finds_every_mistake_of_a_built_design_at_once(catalogue):
    problems = check_references(built(), catalogue)
    found = {(p.code, p.subject) for p in problems}
    assert found == {("unknown-part-type", "fot"), ("unknown-port", "hip.bottm"),
                     ("self-connection", "hip"), ("port-used-twice", "body.left_mid"),
                     ("port-used-twice", "hip.horn"), ("unknown-part", "knee"),
                     ("unknown-servo", "elbow")}
    by_code = {p.code: p for p in problems}
    assert "did you mean 'bottom'" in by_code["unknown-port"].message
    assert by_code["unknown-port"].message.endswith("its ports are: horn, back, bottom, left, right")
    assert "did you mean 'foot'" in by_code["unknown-part-type"].message
    assert "connector" not in by_code["unknown-part-type"].valid  # every type but the connector
    assert by_code["unknown-part"].valid == ("body", "foot", "hip")
    assert "valid servos: hip" in by_code["unknown-servo"].message
    with pytest.raises(DesignError) as info:  # assemble refuses before posing anything
        assemble(built(), catalogue)
    assert {(p.code, p.subject) for p in info.value.problems} == found


@pytest.mark.parametrize("turn", [45, -90, 360, True, 90.5])
def test_a_turn_that_is_not_a_connector_step_is_refused_even_true(catalogue, turn):
    [bad] = [p for p in check_references(built(turn=turn), catalogue) if p.code == "bad-turn"]
    assert bad.valid == ("0", "90", "180", "270") and "not one of the connector's steps" in bad.message


def test_a_root_that_is_no_central_body_is_refused_with_the_body_types(catalogue):
    [p] = [p for p in check_references(built(root_type="hub"), catalogue) if p.code == "no-body"]
    assert p.subject == "body" and "root 'body' is a structure" in p.message
    assert "spine" in p.valid and "hub" not in p.valid


def test_names_are_checked_first_and_alone(catalogue):
    b = DesignBuilder("my robot", root="body", root_type="spine")
    b.add("hip 1", "ax12a")
    b.connect("body.left mid", "hip 1.bottom")
    problems = check_references(b.build(), catalogue)
    assert sorted((p.code, p.subject) for p in problems) == [
        ("bad-name", "'hip 1'"), ("bad-name", "'my robot'"), ("bad-port-ref", "'body.left mid'")]
    assert all("a name of letters, digits" in p.message for p in problems)


def test_a_design_that_references_well_is_unchanged_by_the_check(catalogue):
    design = parse_design(LEG, "probe.yaml")
    assert check_references(design, catalogue) == []
    b = DesignBuilder("probe", root="body", root_type="spine")
    b.add("hip", "ax12a")
    b.add("foot", "foot")
    b.connect("body.left_mid", "hip.bottom", turn=180)
    b.connect("hip.horn", "foot.mount")
    assert check_references(b.build(), catalogue) == []
    robot = assemble(b.build(), catalogue)
    assert robot.lowest_point("foot")[2] == pytest.approx(0.0, abs=1e-12)


def test_a_loop_and_a_part_cut_off_are_refused_together(catalogue):
    b = DesignBuilder("probe", root="body", root_type="spine")
    b.add("hub", "hub")
    b.add("stray", "hub")
    b.connect("body.left_mid", "hub.ny")
    b.connect("hub.px", "body.front")  # back to the body: a loop
    with pytest.raises(DesignError) as info:
        assemble(b.build(), catalogue)
    assert sorted((p.code, p.subject) for p in info.value.problems) == [
        ("closed-loop", "hub.px-body.front"), ("disconnected", "stray")]
