"""The many-legged designs (issue 12, item 6) and the benchmark that measures them."""

from __future__ import annotations

import math
import sys

import numpy as np
from conftest import REPO, compiled
from test_limbs import check_two_servo_limbs

sys.path.insert(0, str(REPO / "benchmarks"))
import many_legs  # noqa: E402


def test_the_decapod_has_five_pairs_of_two_servo_limbs():
    c = compiled("decapod")
    m = c.limb_map
    assert m.labelling == "sides" and c.warnings == ()
    assert sorted(l.label for l in m.limbs) == sorted(f"{s}{i}" for s in "RL" for i in range(1, 6))
    check_two_servo_limbs(m, 10)
    x = {l.label: l.foot_position[0] for l in m.limbs}
    assert [x[f"R{i}"] for i in range(1, 6)] == sorted((x[f"R{i}"] for i in range(1, 6)), reverse=True)


def test_the_three_servo_hexapod_holds_an_ankle_in_every_limb():
    c = compiled("hexapod_3dof")
    m = c.limb_map
    assert m.labelling == "sides" and c.warnings == () and len(m.servos) == 18
    assert sorted(l.label for l in m.limbs) == ["L1", "L2", "L3", "R1", "R2", "R3"]
    for limb in m.limbs:
        assert sorted(m.servo(s).role.value for s in limb.servos) == ["lift", "other", "swing"]


def test_the_benchmark_walks_reproduce_s_random_starts_and_summarises_them():
    rng = lambda i: tuple(np.random.default_rng(i).uniform(0, 2 * math.pi, 4))  # as reproduce draws
    assert many_legs.random_start(3, 4) == rng(3)
    rows, outcomes = many_legs.measure(["quadruped"], starts=1, duration=12.0, workers=1)
    (row,) = rows
    assert [tuple(o.record.initial_phases) for o in outcomes] == [(0.0,) * 4, rng(0)]
    assert row["limbs"] == 4 and row["servos"] == 8 and row["converged"] == 1
    assert row["gaits"] == [("(R1L2)(R2L1) trot", 1)] and row["agreement"] == 1.0
    assert 0.0 < row["feedback"] < 1.0
    lines = many_legs.table(rows)
    assert lines[0].startswith("| design | limbs |") and lines[2].startswith("| quadruped | 4 | 8 |")
