"""Design-time warnings for a servo whose derived role is ambiguous (modkit/assembly/limbs.py):
a swing servo that moves its foot mostly sideways, a lift servo that moves it almost as much
forward as up."""

from __future__ import annotations

import re

import pytest
from conftest import DESIGNS, compiled

from modkit import compile_design
from modkit.assembly.limbs import AMBIGUOUS_RATIO, _ambiguous_role
from modkit.cli import main
from modkit.design.dsl import parse_design
from modkit.design.graph import Role

LEG = """name: probe
root: body
assemblies:
  leg:
    parts: {{hip: ax12a, knee: ax12a, knee_hub: hub, femur: beam_80, ankle_hub: hub,
            cell: load_cell, foot: foot}}
    connections:
      - {{from: hip.horn, to: knee.left, turn: {turn}}}
      - {{from: knee.horn, to: knee_hub.nx}}
      - {{from: knee_hub.pz, to: femur.end_a}}
      - {{from: femur.end_b, to: ankle_hub.ny}}
      - {{from: ankle_hub.px, to: cell.top}}
      - {{from: cell.bottom, to: foot.mount}}
    ports: {{mount: hip.bottom}}
parts: {{body: spine, leg_fl: leg}}
connections:
  - {{from: body.left_front, to: leg_fl.mount, turn: 180}}
{servos}"""


def probe(turn: int, servos: str = ""):
    return compile_design(parse_design(LEG.format(turn=turn, servos=servos), "probe.yaml"))


def test_a_hip_that_swings_its_foot_mostly_sideways_is_warned_about_with_its_numbers():
    c = probe(0)  # the shank points forward from the hip: the hip moves the foot sideways
    [w] = [w for w in c.warnings if w.code == "ambiguous-role"]
    hip = c.limb_map.servo("leg_fl.hip")
    assert hip.role is Role.SWING and not w.is_error and w.subject == "leg_fl.hip"
    up, forward, lateral = (abs(x) * 1000 for x in hip.foot_velocity)
    assert lateral > forward > 0
    m = re.search(r"moves the foot (\d+) mm/rad forward, (\d+) sideways and (\d+) up: mostly "
                  r"sideways", str(w))
    assert m, str(w)
    assert [int(g) for g in m.groups()] == [round(forward), round(lateral), round(up)]
    assert str(w).startswith("probe.yaml:5:") and "warning:" in str(w)
    assert "servos: {leg_fl.hip: {role: swing}}" in str(w)


def test_the_same_leg_turned_to_point_out_sideways_is_not():
    assert [w.code for w in probe(90).warnings] == []


def test_an_override_that_sets_the_role_confirms_it_and_one_that_sets_only_the_sign_does_not():
    confirmed = probe(0, "servos:\n  leg_fl.hip: {role: swing}\n")
    assert [w.code for w in confirmed.warnings] == []
    assert confirmed.limb_map.servo("leg_fl.hip").overridden
    signed = probe(0, "servos:\n  leg_fl.hip: {sign: 1}\n")
    assert [w.code for w in signed.warnings] == ["ambiguous-role"]


def test_validate_prints_the_warning_and_exits_0(tmp_path, capsys):
    path = tmp_path / "probe.yaml"
    path.write_text(LEG.format(turn=0, servos=""))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr()
    assert f"{path}:5:" in out.out and "mostly sideways, so its role is ambiguous" in out.out


@pytest.mark.parametrize("velocity,role,words", [
    ((0.0, 0.036, 0.101), Role.SWING, "36 mm/rad forward, 101 sideways and 0 up: mostly sideways"),
    ((0.060, 0.055, 0.0), Role.LIFT, "almost as much forward as vertically"),
    ((0.080, 0.100, 0.0), Role.LIFT, "mostly forward"),
])
def test_the_message_says_how_the_role_is_ambiguous(velocity, role, words):
    problem = _ambiguous_role("s", role, "L1", velocity, None)
    assert problem is not None and words in problem.message


@pytest.mark.parametrize("velocity,role", [((0.0, 0.138, 0.046), Role.SWING),
                                           ((0.124, 0.0, 0.064), Role.LIFT),
                                           ((0.0, AMBIGUOUS_RATIO * 0.05, 0.05), Role.SWING)])
def test_a_clear_role_is_not_ambiguous(velocity, role):
    assert _ambiguous_role("s", role, "L1", velocity, None) is None


@pytest.mark.parametrize("name", DESIGNS)
def test_no_shipped_design_has_a_servo_of_ambiguous_role(name):
    ambiguous = {w.subject for w in compiled(name).warnings if w.code == "ambiguous-role"}
    assert ambiguous == set()
