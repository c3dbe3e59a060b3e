"""Body servos (a spine): servos of no limb, driven from the limbs' phases by a coupling learned
from the twitches (issue 12; the paper names "an actuated spine" as future work).

While body servo m twitched, every limb's own load cell felt it: the learned weight
w_i = u_i w[LCz(i), m] (eq. (6), signed as the normal force, as in eq. (8)) says how much the
bend moves limb i's load, per radian. The servo's target each tick is

    theta_m = A * sum_i c_i sin(phi_i),    c_i = -w_i / sum_j |w_j|

so that it bends to unload the limbs in swing (sin phi_i > 0, lifted by eq. (5)) and to load
the limbs in stance, in proportion to how much it moves each one's load; |theta_m| <= A. It
is a limb-to-body rule in the spirit of the sensory-driven body-limb coordination of Suzuki,
Kano, Ijspeert and Ishiguro (Front. Neurorobot. 15:645731, 2021, doi 10.3389/fnbot.2021.645731),
where the trunk's bending follows the legs' state; here the body servo has no oscillator of
its own, and the legs' Tegotae feedback (eq. (3)) sees what the bend does to their loads.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import ControllerError, checked_array

BODY_AMPLITUDE = math.radians(20.0)  # A: estimate, the limbs' a and b of eqs. (4)-(5)


@dataclass(frozen=True, eq=False)
class BodyDrive:
    """Body servo ``motor`` (its index among the robot's motors), driven with ``coupling`` c_i
    (one per limb, limb order, sum |c_i| = 1) at ``amplitude`` A (rad)."""

    motor: int
    coupling: np.ndarray
    amplitude: float = BODY_AMPLITUDE

    def target(self, phases: np.ndarray) -> float:
        """theta_m = A sum_i c_i sin(phi_i) (the module's rule), rad."""
        return self.amplitude * float(self.coupling @ np.sin(phases))


def body_coupling(jacobian: np.ndarray, own_z_rows: Sequence[int], body_motor: int,
                  up_signs: Sequence[int] | None = None) -> np.ndarray:
    """c_i of the module's rule for body servo ``body_motor`` (a column of the learned
    ``jacobian``) from limb i's own cell's up-axis row ``own_z_rows[i]`` and its ``up_signs``."""
    w = checked_array("jacobian", jacobian, (None, None))
    rows = np.asarray(own_z_rows, dtype=int)
    signs = np.ones(len(rows)) if up_signs is None else np.asarray(up_signs, dtype=float)
    if not 0 <= body_motor < w.shape[1] or rows.ndim != 1 or signs.shape != rows.shape:
        raise ControllerError("body_motor, own_z_rows", "need a motor of the Jacobian and a row per limb",
                              value=(body_motor, rows.tolist()))
    effect = signs * w[rows, body_motor]
    total = float(np.sum(np.abs(effect)))
    if not total > 0.0:
        raise ControllerError("jacobian", "the body servo's twitch changed no limb's load: nothing to "
                              "couple it to", value=body_motor)
    return -effect / total
