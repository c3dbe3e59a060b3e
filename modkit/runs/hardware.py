"""The paper's robots as measured: their learned Tegotae matrices, a check for modkit's.

The matrices are the real quadruped's and hexapod's (the paper's Fig. 5b and 6b), published
with the robots' firmware (``hardware-data.md``): rows are the limb whose phase is updated,
columns the load cell, both in the paper's counter-clockwise order, normalised by the largest
absolute entry. They are **a check only**: nothing below this layer (the learner, the
controller, the simulation) reads them; :func:`agreement` compares a learned K with them and
``modkit reproduce`` walks them as the walking model's own test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class RobotMatrix:
    """One robot's learned K as the real robot learned it, with its limb order, sigma and the
    gait the paper reports for it."""

    design: str  # the shipped design that models the robot
    limbs: tuple[str, ...]  # rows and columns, ccw order
    k: np.ndarray
    sigma: float
    source: str
    gait: tuple[tuple[str, ...], ...]  # limbs in phase, the paper's section V-A

    def k_in(self, limbs: tuple[str, ...]) -> np.ndarray:
        """K with rows and columns in ``limbs``' order."""
        order = [self.limbs.index(l) for l in limbs]
        return self.k[np.ix_(order, order)]

    def walks_its_gait(self, groups) -> bool:
        """Whether ``groups`` (limbs in phase, in any order) are the paper's gait for this robot."""
        return sorted(tuple(sorted(g)) for g in groups) == sorted(tuple(sorted(g)) for g in self.gait)


QUADRUPED = RobotMatrix(
    "quadruped", ("R2", "R1", "L1", "L2"),
    np.array([[-0.959, 0.732, -0.652, 0.753],
              [0.711, -1.000, 0.793, -0.680],
              [-0.858, 0.808, -0.892, 0.809],
              [0.565, -0.732, 0.658, -0.816]]),
    0.1224, "paper Fig. 5b; firmware robotis/hardcoded_parameters.h (hardware-data.md)",
    (("R1", "L2"), ("R2", "L1")))

HEXAPOD = RobotMatrix(
    "hexapod", ("R3", "R2", "R1", "L1", "L2", "L3"),
    np.array([[-0.490, 0.100, 0.227, -0.308, 0.074, 0.287],
              [0.428, -1.000, 0.550, -0.051, -0.002, 0.088],
              [0.134, 0.391, -0.697, 0.280, 0.264, -0.437],
              [-0.449, 0.061, 0.343, -0.719, 0.579, 0.089],
              [0.036, 0.007, -0.097, 0.456, -0.786, 0.329],
              [0.214, 0.039, -0.294, 0.156, 0.209, -0.377]]),
    0.15, "paper Fig. 6b; firmware robotis/hardcoded_parameters.h (hardware-data.md); sigma 0.15 in "
    "the firmware, 0.1206 in the analysis script", (("R1", "L3"), ("R2", "L2"), ("R3", "L1")))

# the shipped designs that model each robot: as it was built, and modkit's earlier model of it
ROBOTS = {"quadruped": QUADRUPED, "quadruped_yaw_hip": QUADRUPED, "hexapod": HEXAPOD,
          "hexapod_yaw_hip": HEXAPOD}


@dataclass(frozen=True)
class MatrixAgreement:
    """How a learned K compares with a robot's: Pearson correlation over the entries and over
    their magnitudes, how many entries have the robot's sign, and in how many rows the diagonal
    is the largest entry (in magnitude), learned and robot's."""

    entries: float
    magnitudes: float
    signs: int
    n_entries: int
    diagonal_largest: int
    robot_diagonal_largest: int
    rows: int

    def to_dict(self) -> dict:
        """The figures as a JSON object."""
        return {"entries_r": self.entries, "magnitudes_r": self.magnitudes, "signs": self.signs,
                "n_entries": self.n_entries, "diagonal_largest": self.diagonal_largest,
                "robot_diagonal_largest": self.robot_diagonal_largest, "rows": self.rows}


def _pearson(a: np.ndarray, b: np.ndarray) -> float:
    if np.std(a) == 0.0 or np.std(b) == 0.0:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def diagonal_largest(k: np.ndarray) -> int:
    """Rows of ``k`` whose diagonal entry is the largest of the row in magnitude."""
    a = np.abs(np.asarray(k))
    return int(sum(a[i, i] >= a[i].max() for i in range(len(a))))


def agreement(k: np.ndarray, robot: RobotMatrix, limbs: tuple[str, ...]) -> MatrixAgreement:
    """Compare a learned ``k`` (rows and columns in ``limbs`` order) with ``robot``'s."""
    if tuple(limbs) != robot.limbs:  # the learned K in the robot's order (k_in's inverse)
        order = [limbs.index(l) for l in robot.limbs]
        k = np.asarray(k)[np.ix_(order, order)]
    k = np.asarray(k, dtype=float)
    r = robot.k
    return MatrixAgreement(
        entries=_pearson(k.ravel(), r.ravel()),
        magnitudes=_pearson(np.abs(k).ravel(), np.abs(r).ravel()),
        signs=int(np.sum(np.sign(k) == np.sign(r))), n_entries=r.size,
        diagonal_largest=diagonal_largest(k), robot_diagonal_largest=diagonal_largest(r),
        rows=len(r))
