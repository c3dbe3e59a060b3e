"""Load cells anywhere, any number (issue 12): every cell in the limb map, the Jacobian and K,
eq. (8)'s sign from a limb's own cells, and a walk that loses one cell of every limb."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import compiled

from modkit.cli import main
from modkit.sim import events as ev
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, summarize, walk


@pytest.fixture(scope="module")
def two_cells():
    robot = compiled("quadruped_2cells")
    return robot, learn(robot, record_history=False)


def test_every_load_cell_is_in_the_map_with_its_limb_and_place():
    m = compiled("quadruped_2cells").limb_map
    assert len(m.load_cells) == 8 and [c.limb for c in m.load_cells[:4]] == [l.label for l in m.limbs]
    assert m.cell_labels[:4] == ("R2", "R1", "L1", "L2") and m.cell_labels[4] == "L1 thigh_cell"
    for limb, cells in zip(m.limbs, m.own_cells()):
        foot, thigh = (m.load_cells[c] for c in cells)  # the limb's own cell, nearest the foot, first
        assert foot == limb.load_cell and thigh.limb == limb.label
        assert foot.to_foot == pytest.approx(0.032, abs=0.002) and thigh.to_foot > 0.09
    # the cells of the mirrored legs lie upside down: eq. (8) needs to know it
    assert sorted(c.up_sign for c in m.load_cells[4:]) == [-1, -1, 1, 1]
    one = compiled("quadruped").limb_map
    assert one.load_cells == tuple(l.load_cell for l in one.limbs)
    assert one.own_cells() == ((0,), (1,), (2,), (3,))


def test_k_has_a_column_for_every_cell_signed_by_the_limbs_own(two_cells):
    robot, learning = two_cells
    assert learning.k.shape == (4, 8) and learning.jacobian.shape[0] == 3 * 8 + 6
    assert np.min(np.max(np.abs(learning.k), axis=0)) > 0.3  # every cell is used
    for i, cells in enumerate(learning.own_cells):
        assert np.all(learning.k[i, list(cells)] < 0), (i, learning.k[i])  # a limb's lift unloads it
    # both cells of a leg read its load: their columns alike, the upside-down ones too
    for cells in learning.own_cells:
        assert np.allclose(learning.k[:, cells[0]], learning.k[:, cells[1]], atol=0.15)
    # sigma from every limb's own entries: twice the cells, half the gain of one cell a limb
    single = learning.sigma * 2
    assert 0.15 < single < 0.25


def test_losing_one_cell_of_every_limb_still_walks(two_cells):
    robot, learning = two_cells
    foot_cells = tuple(c.part for c in robot.limb_map.load_cells[:4])
    thigh_cells = tuple(c.part for c in robot.limb_map.load_cells[4:])
    for lost in ((), foot_cells, thigh_cells):
        events = (ev.SensorLoss(0.0, (), lost),) if lost else ()
        record = walk(robot, learning.k, learning.sigma, np.zeros(4), WalkSettings(duration=40.0),
                      events=events)
        summary = summarize(record)
        assert summary.gait == "(R1L2)(R2L1)" and summary.speed > 0.05, (lost, summary)
        assert record.cell_forces is not None and record.cell_forces.shape[1] == 8


def test_a_lost_cell_the_robot_does_not_have_is_one_message():
    robot = compiled("quadruped_2cells")
    with pytest.raises(ev.UnknownLimb, match="no load cell leg_fl.shin; the load cells are leg_rr.cell"):
        walk(robot, np.zeros((4, 8)), 0.0, np.zeros(4), WalkSettings(duration=1.0),
             events=(ev.SensorLoss(0.0, (), ("leg_fl.shin",)),))


def test_a_coefficient_file_needs_a_column_per_cell(tmp_path, capsys):
    bad = tmp_path / "k.json"
    bad.write_text(json.dumps({"k": np.eye(4).tolist()}))
    assert main(["walk", "quadruped_2cells", "--coefficients", str(bad), "--no-video", "-q",
                 "-o", str(tmp_path / "run")]) == 1
    err = capsys.readouterr().err
    assert "'k' must be a 4x8 (limbs x load cells: R2, R1, L1, L2, L1 thigh_cell" in err
    assert "Traceback" not in err
