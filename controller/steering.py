"""Walking in a commanded direction: how each limb's propelling servo must swing, from the twitches.

While a servo twitches, its own foot stays on the ground and its load cell feels the ground hold
the foot: the cell's tangential weights of the learned Jacobian (eq. (6)) say along which line,
and with which sign, that servo moves the foot, and so the body, in stance. Turned into the
body's frame (the cells' orientation at the neutral pose, as the "z" of eq. (8) is its up axis),
they are each limb's push: a planar force per radian, and its moment about the body's centre.

For a commanded heading theta (radians from the forward axis, counter-clockwise seen from above)
the propelling servo of limb i swings with the signed share

    e_i = (cos theta f_i,forward + sin theta f_i,left) / max_j |...|        (heading)
    e_i = +- (p_i x f_i)_z / max_j |...|                                      (turning left / right)

of eq. (4)'s amplitude: limbs whose push lies along the command swing fully, in the direction that
pushes the body that way in stance; limbs that cannot push that way hardly swing. The lift servos
and K (eq. (8), their loading of the limbs) are those of any direction. Beyond the paper: it names
steering as future work; its robots' firmware kept one matrix and amplitude set per direction,
chosen by the body-motion channel the propelling motor drives.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import ControllerError, checked_array


@dataclass(frozen=True, eq=False)
class LimbPushes:
    """Per limb, the push of its propelling servo in stance, learned: ``force`` (n_limbs, 2), in
    the body's (forward, left) axes, N per radian of the servo; ``moment`` (n_limbs,), its moment
    about the body's centre (N m per radian, counter-clockwise positive)."""

    force: np.ndarray
    moment: np.ndarray

    def along(self, heading: float) -> np.ndarray:
        """Each limb's push along ``heading`` (rad from the forward axis), N per radian."""
        return self.force @ np.array([math.cos(heading), math.sin(heading)])

    def heading_drive(self, heading: float) -> np.ndarray:
        """Each limb's signed share of the swing amplitude for walking at ``heading`` (rad)."""
        return _normalised(self.along(heading), "heading", float(np.max(np.abs(self.force))))

    def turning_drive(self, direction: int) -> np.ndarray:
        """Each limb's signed share for turning in place: ``direction`` +1 left, -1 right."""
        if direction not in (-1, 1):
            raise ControllerError("direction", "must be +1 (left) or -1 (right)", value=direction)
        return _normalised(direction * self.moment, "turning", float(np.max(np.abs(self.moment))))


def _normalised(effect: np.ndarray, what: str, scale: float) -> np.ndarray:
    """``effect`` over its largest magnitude; refused where that is nothing against ``scale``,
    the largest the pushes have (a direction no limb pushes, but for rounding)."""
    largest = float(np.max(np.abs(effect)))
    if not largest > 1e-9 * scale:
        raise ControllerError(what, "no limb's propelling servo pushes the body that way",
                              value=effect.tolist())
    return effect / largest


def limb_pushes(jacobian: np.ndarray, load_cell_rows: Sequence[Sequence[int]],
                propelling_motors: Sequence[int], cell_to_body: np.ndarray,
                feet: np.ndarray) -> LimbPushes:
    """The pushes of :class:`LimbPushes` from the learned ``jacobian``: for limb i, the weights of
    its propelling motor ``propelling_motors[i]`` on its own cell's rows ``load_cell_rows[i]``
    (x, y, z), turned into the body frame by ``cell_to_body[i]`` (3x3, the cell's axes in the
    body's (forward, left, up) axes at the neutral pose), and ``feet[i]`` (the foot's (forward,
    left) position from the body's centre, m) for the moment."""
    w = checked_array("jacobian", jacobian, (None, None))
    n = len(propelling_motors)
    rows = np.asarray(load_cell_rows, dtype=int)
    rotations = checked_array("cell_to_body", cell_to_body, (n, 3, 3))
    at = checked_array("feet", feet, (n, 2))
    if rows.shape != (n, 3):
        raise ControllerError("load_cell_rows", "needs one (x, y, z) row triple per limb", value=rows.shape)
    force = np.array([(rotations[i] @ w[rows[i], m])[:2] for i, m in enumerate(propelling_motors)])
    moment = at[:, 0] * force[:, 1] - at[:, 1] * force[:, 0]
    return LimbPushes(force.reshape(n, 2), moment)
