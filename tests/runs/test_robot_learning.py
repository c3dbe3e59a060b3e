"""What the paper's robots learned (Fig. 3, 4a, 4b) against modkit's, matched by limb and role:
the tables as the paper prints them, the matching, and the rebuilt robots' physics."""

from __future__ import annotations

import types

import numpy as np
import pytest
from conftest import compiled

from modkit.runs import robot_learning as rl
from modkit.sim.learning import learn


def _result(table: rl.PaperTable, order: list[int], cells: tuple[str, ...], fig3=None, impact=None):
    """A stand-in learning result whose motors are ``table``'s in actuator ``order`` and whose
    cells are in ``cells``' order: its Jacobian is Fig. 3's (``fig3``) and its eq. (7) table
    ``impact`` (both in the table's layout), moved to where a learning result keeps them."""
    motors = [table.motors[k] for k in order]
    n_sensors = 3 * len(cells) + 6
    w_neg, w_pos = np.zeros((n_sensors, len(motors))), np.zeros((n_sensors, len(motors)))
    if fig3 is not None:
        rows = [3 * cells.index(c) + a for c in table.cells for a in range(3)]
        rows += [3 * len(cells) + a for a in range(6)]
        for j, k in enumerate(order):
            w_neg[rows, j], w_pos[rows, j] = fig3[:, 2 * k], fig3[:, 2 * k + 1]
    ours_impact = np.zeros((len(cells), len(motors)))
    if impact is not None:
        for j, k in enumerate(order):
            ours_impact[[cells.index(c) for c in table.cells], j] = impact[:, k]
    return types.SimpleNamespace(design="stand-in", limbs=cells, cells=cells, w_negative=w_neg,
                                 w_positive=w_pos, impact=ours_impact,
                                 structural_limb=tuple(l for l, _ in motors),
                                 motor_roles=tuple(r for _, r in motors))


def test_fig3_against_itself_agrees_whatever_the_motor_and_cell_order():
    order, cells = [5, 2, 7, 0, 3, 6, 1, 4], ("L2", "R1", "R2", "L1")
    a = rl.jacobian_agreement(_result(rl.FIG3_TABLE, order, cells, fig3=rl.FIG3))
    assert a is not None
    assert a.load_z_r == pytest.approx(1.0) and a.gyro_r == pytest.approx(1.0) and a.load_z_signs == 64
    assert a.gyro_r_unsigned == pytest.approx(1.0) and a.gyro_signs == (1, 1, 1)
    assert a.hips_roll_alike  # the robot's four hips: -100 to -86 of roll, both directions
    assert sorted(a.hip_roll) == sorted(rl.FIG3[15, [0, 1, 4, 5, 8, 9, 12, 13]])
    assert a.off_axis_ratio == pytest.approx(18 / 86) == pytest.approx(rl.ROBOT_OFF_AXIS)  # M2 -'s roll
    np.testing.assert_allclose(a.matrix[rl.LOAD], rl.FIG3[rl.LOAD], atol=1e-9)  # already at 100


def test_an_imu_turned_round_reads_two_axes_the_other_way_and_a_mixed_up_matrix_is_not_the_robots():
    turned = rl.FIG3.copy()
    turned[15:17] *= -1  # an IMU turned half round about its upright axis: roll and pitch reversed
    a = rl.jacobian_agreement(_result(rl.FIG3_TABLE, list(range(8)), rl.FIG3_TABLE.cells, fig3=turned))
    assert a is not None and a.gyro_signs == (-1, -1, 1) and a.gyro_r == pytest.approx(1.0)
    assert a.gyro_r_unsigned < 0.0 and a.hips_roll_alike  # still one sign, the other way
    mirrored = rl.FIG3.copy()
    mirrored[15] *= -1  # roll alone reversed: no way of mounting a right-handed IMU does that
    m = rl.jacobian_agreement(_result(rl.FIG3_TABLE, list(range(8)), rl.FIG3_TABLE.cells, fig3=mirrored))
    assert m is not None and m.gyro_r < 0.99 and all(np.prod(s) == 1 for s in rl.MOUNTINGS)
    swapped = rl.FIG3.copy()
    swapped[:, 0:2], swapped[:, 2:4] = rl.FIG3[:, 2:4], rl.FIG3[:, 0:2]  # L1's hip and knee mixed up
    b = rl.jacobian_agreement(_result(rl.FIG3_TABLE, list(range(8)), rl.FIG3_TABLE.cells, fig3=swapped))
    assert b is not None and b.gyro_r < 0.9 and not b.hips_roll_alike  # the gyro tells hip from knee,
    assert b.load_z_r > 0.95  # the load cells do not, the robot's L1 hip and knee load them alike


def test_robots_laid_out_otherwise_are_not_compared():
    r = _result(rl.FIG3_TABLE, list(range(8)), rl.FIG3_TABLE.cells, fig3=rl.FIG3)
    r.motor_roles = ("lift",) * 8  # no knees
    assert rl.jacobian_agreement(r) is None
    hexapod = _result(rl.FIG4B_TABLE, list(range(12)), rl.FIG4B_TABLE.cells)
    assert rl.jacobian_agreement(hexapod) is None  # Fig. 3 is the quadruped's
    assert rl.impact_agreement(hexapod, "octopod") is None


@pytest.mark.parametrize("table", [rl.FIG4A_TABLE, rl.FIG4B_TABLE])
def test_the_robots_motor_numbering_puts_each_motor_on_the_limb_its_table_marks(table):
    """The paper marks each motor's largest impact, its own limb's cell: the numbering taken from
    hardware-data.md (quadruped) and the firmware's limbs_X_6 (hexapod) agrees with it."""
    largest = [table.cells[i] for i in np.argmax(table.values, axis=0)]
    assert largest == [limb for limb, _ in table.motors]
    joints = [r for _, r in table.motors]
    assert joints.count(rl.HIP) == joints.count(rl.KNEE) == len(table.cells)


def test_eq7_against_itself_agrees_limb_by_limb_and_rescaled():
    order = [11, 0, 5, 3, 8, 1, 10, 2, 7, 4, 9, 6]
    a = rl.impact_agreement(_result(rl.FIG4B_TABLE, order, ("L1", "L2", "L3", "R1", "R2", "R3"),
                                    impact=rl.FIG4B / 10), "hexapod")
    assert a is not None and a.figure == "Fig. 4b" and a.r == pytest.approx(1.0)
    assert set(a.by_limb) == set(rl.FIG4B_TABLE.cells)
    assert all(v == pytest.approx(1.0) for v in a.by_limb.values())
    np.testing.assert_allclose(a.matrix, rl.FIG4B)  # to the paper's largest


@pytest.fixture(scope="module")
def as_built():
    return {name: rl.jacobian_agreement(learn(compiled(name), seed=0, record_history=False))
            for name in ("quadruped", "quadruped_yaw_hip")}


def test_the_rebuilt_quadrupeds_hips_roll_the_body_one_way_as_the_robots_did(as_built):
    """Fig. 3's hips all roll the body one way; the hips turned alike (designs/quadruped.yaml) do,
    the earlier model's mirrored yaw hips do not; its load-cell z rows follow the robot's."""
    new, old = as_built["quadruped"], as_built["quadruped_yaw_hip"]
    assert new is not None and old is not None
    assert new.hips_roll_alike and not old.hips_roll_alike
    assert new.load_z_r > 0.6 > 0.2 > old.load_z_r and new.load_z_signs > 56 > old.load_z_signs
    assert new.gyro_r > old.gyro_r


def test_the_comparison_figures_are_drawn_for_the_layouts_the_paper_has(tmp_path):
    r = _result(rl.FIG3_TABLE, list(range(8)), rl.FIG3_TABLE.cells, fig3=rl.FIG3, impact=rl.FIG4A)
    paths = rl.comparison_figures(r, "quadruped", lambda name: tmp_path / name)
    assert set(paths) == {"jacobian", "impact"} and all(p.stat().st_size > 10_000 for p in paths.values())
    assert paths["impact"].name == "stand-in_fig4a_against_robot.png"
    assert set(rl.comparison_figures(r, "hexapod", lambda name: tmp_path / name)) == set()


def test_the_papers_tables_cannot_be_changed_by_a_reader():
    with pytest.raises(ValueError):
        rl.FIG3[0, 0] = 0.0


def test_the_rebuilt_quadrupeds_signs_are_the_firmwares_and_the_hexapods_middle_hips_are_not():
    """The firmware flips eq. (4)-(5)'s signs per limb (changeDirs): the quadruped as built flips
    where it does; on the hexapod the firmware flips the middle hips against their side's front and
    rear ones, so the robot's middle hips were turned the other way (horns forward). Turned so on
    the long body, a middle leg runs into the front one (modkit validate): the shipped hexapod keeps
    them alike, a difference its docs state (docs/physics.md)."""
    assert rl.sign_conflicts(compiled("quadruped").limb_map, "quadruped") == ()
    assert rl.sign_conflicts(compiled("hexapod").limb_map, "hexapod") == (("L2", rl.HIP), ("R2", rl.HIP))
    assert rl.sign_conflicts(compiled("starfish4").limb_map, "quadruped") == ()  # other limbs: no table
