"""The real robots' matrices as a check: the agreement figures, and that nothing learns from them."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

from modkit.runs.hardware import HEXAPOD, QUADRUPED, agreement, diagonal_largest


def test_a_matrix_agrees_with_itself_in_any_limb_order():
    a = agreement(QUADRUPED.k, QUADRUPED, QUADRUPED.limbs)
    assert a.entries == pytest.approx(1.0) and a.magnitudes == pytest.approx(1.0)
    assert a.signs == 16 and a.diagonal_largest == a.robot_diagonal_largest == 4
    order = [3, 1, 0, 2]
    limbs = tuple(QUADRUPED.limbs[i] for i in order)
    shuffled = QUADRUPED.k[np.ix_(order, order)]
    assert agreement(shuffled, QUADRUPED, limbs) == a


def test_the_figures_see_what_differs():
    flipped = agreement(-HEXAPOD.k, HEXAPOD, HEXAPOD.limbs)
    assert flipped.entries == pytest.approx(-1.0) and flipped.magnitudes == pytest.approx(1.0)
    assert flipped.signs == 0
    uniform = np.where(np.eye(4, dtype=bool), 0.8, 1.0) * np.sign(QUADRUPED.k)  # diagonal smallest
    u = agreement(uniform, QUADRUPED, QUADRUPED.limbs)
    assert u.signs == 16 and u.diagonal_largest == 0 and u.magnitudes < 0
    assert diagonal_largest(HEXAPOD.k) == 6  # the robot's Fig. 6: diagonal-dominant rows


def test_the_learner_and_the_controller_never_read_the_robots_matrices():
    """hardware.py is a check only: nothing below the runs layer imports it."""
    for folder in ("controller", "modkit/sim", "modkit/export", "modkit/assembly", "modkit/catalogue"):
        for path in Path(REPO, folder).rglob("*.py"):
            tree = ast.parse(path.read_text())
            names = {a.name for node in ast.walk(tree) if isinstance(node, ast.Import) for a in node.names}
            names |= {node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
            assert not any("hardware" in n for n in names), path
