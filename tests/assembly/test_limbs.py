"""The derived limb/sensor map."""

from __future__ import annotations

import shutil

import mujoco
import numpy as np
import pytest
from conftest import compiled

import modkit
from modkit.design.graph import DesignBuilder, Role


def test_quadruped_map_matches_the_paper():
    m = compiled("quadruped").limb_map
    assert m.labelling == "sides"
    assert {l.label: l.ccw_index for l in m.limbs} == {"R2": 1, "R1": 2, "L1": 3, "L2": 4}
    check_two_servo_limbs(m, 4)


def test_hexapod_map_matches_the_paper():
    m = compiled("hexapod").limb_map
    assert {l.label: l.ccw_index for l in m.limbs} == {
        "R3": 1, "R2": 2, "R1": 3, "L1": 4, "L2": 5, "L3": 6}
    check_two_servo_limbs(m, 6)


def test_labels_follow_the_feet_symmetry():
    from modkit.assembly.limbs import feet_symmetry

    offset = np.array([[0.276, -0.046], [0.046, 0.276], [-0.276, 0.046], [-0.046, -0.276]])
    assert feet_symmetry(offset) == "radial"  # a quarter turn maps it onto itself, not a mirror
    rectangle = np.array([[0.116, 0.186], [0.116, -0.186], [-0.116, 0.186], [-0.116, -0.186]])
    assert feet_symmetry(rectangle) == "sides"
    one_long = np.array([[0.116, 0.186], [0.116, -0.186], [-0.116, 0.226], [-0.116, -0.186]])
    assert feet_symmetry(one_long) is None
    assert feet_symmetry(np.array([[0.2, 0.0], [0.0, 0.2], [-0.2, 0.0], [0.0, -0.2]])) == "radial"
    m = compiled("starfish4").limb_map  # two feet each side of the forward axis, but a starfish
    assert m.labelling == "radial" and [l.label for l in m.limbs] == ["P4", "P1", "P2", "P3"]
    assert compiled("quadruped_unequal").limb_map.labelling == "sides"  # no symmetry: by its sides


def check_two_servo_limbs(m, n):
    assert len(m.limbs) == n and len(m.servos) == 2 * n
    cells = [l.load_cell.part for l in m.limbs]
    assert len(set(cells)) == n
    for limb in m.limbs:
        roles = sorted(m.servo(s).role.value for s in limb.servos)
        assert roles == ["lift", "swing"]
        assert limb.load_cell.part.split(".")[0] == limb.foot.split(".")[0]
        lift, swing = m.servo(limb.lift), m.servo(limb.swing)
        assert lift.sign * lift.foot_velocity[0] > 0  # positive lift raises the foot
        assert swing.sign * swing.foot_velocity[1] > 0  # positive swing moves it forward
    fronts = [l for l in m.limbs if l.label.endswith("1")]
    assert all(f.foot_position[0] > 0 for f in fronts)


def test_every_shipped_design_has_one_lift_and_one_swing_per_limb(design_name):
    m = compiled(design_name).limb_map
    assert len(m.limbs) >= 3
    for limb in m.limbs:
        assert limb.lift and limb.swing and limb.load_cell, limb.label
    labels = [l.label for l in m.limbs]
    assert len(set(labels)) == len(labels)
    assert sorted(l.ccw_index for l in m.limbs) == list(range(1, len(m.limbs) + 1))


def leg_under_hub(turn: int) -> modkit.Design:
    """A body with one leg hanging from a hub: the hip's mounting turns about the vertical."""
    b = DesignBuilder("probe", root="body", root_type="spine")
    for name, kind in (("hub", "hub"), ("hip", "ax12a"), ("knee", "ax12a"), ("kh", "hub"),
                       ("femur", "beam_80"), ("ah", "hub"), ("cell", "load_cell"), ("foot", "foot")):
        b.add(name, kind)
    b.connect("body.left_mid", "hub.ny")
    b.connect("hub.nz", "hip.back", turn)
    for a, c, t in (("hip.horn", "knee.left", 90), ("knee.horn", "kh.nx", 0),
                    ("kh.pz", "femur.end_a", 0), ("femur.end_b", "ah.ny", 0),
                    ("ah.px", "cell.top", 0), ("cell.bottom", "foot.mount", 0)):
        b.connect(a, c, t)
    return b.build()


def test_turning_a_leg_mounting_by_180_flips_a_sign_not_a_role():
    robots = {t: modkit.compile_design(leg_under_hub(t)) for t in (270, 90)}
    a, b = (robots[t].limb_map for t in (270, 90))
    assert a.limbs[0].foot_position[1] > 0.1 > b.limbs[0].foot_position[1]  # out, then in
    for servo in ("hip", "knee"):
        assert a.servo(servo).role is b.servo(servo).role
    assert {a.servo("hip").role, a.servo("knee").role} == {Role.LIFT, Role.SWING}
    swing = a.limb(a.limbs[0].label).swing
    flipped = [s for s in ("hip", "knee") if a.servo(s).sign != b.servo(s).sign]
    assert flipped == [swing]


def material_point(model, data, geom, local):
    return data.geom_xpos[geom] + data.geom_xmat[geom].reshape(3, 3) @ local


@pytest.mark.parametrize("name", ["quadruped", "hexapod"])
def test_analytic_foot_jacobian_matches_finite_differences(name):
    c = compiled(name)
    model, data = c.model, mujoco.MjData(c.model)
    m = c.limb_map
    f = np.array(m.forward)
    left = np.cross([0, 0, 1], f)
    h = 1e-6
    for limb in m.limbs:
        geom = model.geom(f"{limb.foot}/main/0").id
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_kinematics(model, data)
        # the foot's ground-contact point at the neutral pose, fixed to the foot
        local = data.geom_xmat[geom].reshape(3, 3).T @ (np.array(limb.foot_position)
                                                         - data.geom_xpos[geom])
        for s in limb.servos:
            adr = m.addresses.qpos[s]
            points = []
            for dq in (-h, h):
                mujoco.mj_resetDataKeyframe(model, data, 0)
                data.qpos[adr] += dq
                mujoco.mj_kinematics(model, data)
                points.append(material_point(model, data, geom, local))
            v = (points[1] - points[0]) / (2 * h)
            numeric = np.array([v[2], v @ f, v @ left])
            assert np.allclose(numeric, m.servo(s).foot_velocity, atol=1e-5), (limb.label, s)


def test_a_design_whose_feet_are_no_feet_is_told_so(tmp_path):
    # a catalogue in which the foot is a plain structure: the robot stands on nothing (found by
    # the fuzz run, seed 1 case 1512, which once crashed labelling no feet)
    from conftest import REPO

    parts = tmp_path / "parts"
    shutil.copytree(REPO / "parts", parts)
    foot = parts / "foot.yaml"
    foot.write_text(foot.read_text().replace("\nkind: foot\n", "\nkind: structure\n"))
    with pytest.raises(modkit.DesignError) as info:
        modkit.compile_design(REPO / "designs" / "quadruped.yaml", modkit.load_catalogue(parts))
    codes = [p.code for p in info.value.problems]
    assert codes[0] == "no-feet" and "limb-without-foot" in codes
