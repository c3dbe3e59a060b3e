"""Walking in a commanded direction: how each limb's propelling servo must swing, from the twitches.

While a servo twitches, its own foot stays on the ground and its load cell feels the ground hold
the foot: the cell's tangential weights of the learned Jacobian (eq. (6)) say along which line,
and with which sign, that servo moves the foot, and so the body, in stance. Turned into the
body's frame (the cells' orientation at the neutral pose, as the "z" of eq. (8) is its up axis),
they are each limb's push: a planar force per radian, and its moment about the body's centre.

Each limb's push has a direction u_i = f_i / |f_i| and, from its foot's place p_i (from the
body's centre), a lever (p_i x u_i)_z about the centre: swung with the signed share e_i of eq.
(4)'s amplitude, it moves the body by e_i times (u_i, (p_i x u_i)_z), a planar motion and a
turn. For a commanded body motion b, (cos theta, sin theta, 0) for a heading theta (radians from
the forward axis, counter-clockwise seen from above: along it, nothing across, no turn) or
(0, 0, +-1) for turning left or right in place, the shares are the smallest that add up to it,

    e = A+ b / max_i |(A+ b)_i|,   A = [u_1 ... u_n; (p_1 x u_1)_z ... (p_n x u_n)_z]  (3 x n)

(A+ the pseudo-inverse: the least-squares motion where b cannot be made exactly), scaled so that
the limb that swings most swings fully. Limbs whose push lies along the command swing most, in
the direction that pushes the body that way in stance; limbs whose pushes would turn the body or
push it across the command are balanced against each other. The push's size |f_i| is left out:
it is how much the cell's load changes per radian, which grows with the load the foot carries
(the hexapod's middle legs: 19 N/rad, the others 26-27), not with how far the servo moves the
body, and every servo swings the same amplitude. The lift servos and K (eq. (8), their loading
of the limbs) are those of any direction. Beyond the paper: it names steering as future work;
its robots' firmware kept one matrix and amplitude set per direction, chosen by the body-motion
channel the propelling motor drives.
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
    about the body's centre (N m per radian, counter-clockwise positive); ``feet`` (n_limbs, 2),
    where the feet are from the body's centre (m)."""

    force: np.ndarray
    moment: np.ndarray
    feet: np.ndarray

    @property
    def direction(self) -> np.ndarray:
        """Each limb's push's direction u_i (n_limbs, 2): a unit vector, or 0 for no push."""
        size = np.linalg.norm(self.force, axis=1, keepdims=True)
        return np.divide(self.force, size, out=np.zeros_like(self.force), where=size > 0)

    def along(self, heading: float) -> np.ndarray:
        """Each limb's push along ``heading`` (rad from the forward axis), N per radian."""
        return self.force @ np.array([math.cos(heading), math.sin(heading)])

    def strength(self, heading: float) -> float:
        """How strongly the limbs together push the body along ``heading`` (rad): the sum of
        their pushes' magnitudes along it, N per radian."""
        return float(np.sum(np.abs(self.along(heading))))

    def best_heading(self, steps: int = 72) -> float:
        """The heading (rad, one of ``steps`` round the circle) the limbs push along most strongly."""
        headings = np.linspace(0.0, 2 * math.pi, steps, endpoint=False)
        return float(headings[int(np.argmax([self.strength(h) for h in headings]))])

    @property
    def lever(self) -> np.ndarray:
        """Each limb's push's lever about the body's centre, (p_i x u_i)_z (n_limbs,), m."""
        u, p = self.direction, self.feet
        return p[:, 0] * u[:, 1] - p[:, 1] * u[:, 0]

    def twist_drive(self, motion: np.ndarray, what: str = "motion") -> np.ndarray:
        """The smallest signed shares whose pushes move the body by ``motion`` (forward, left,
        turn), scaled so that the largest is 1 (the module's formula)."""
        a = np.vstack([self.direction.T, self.lever])
        return _normalised(np.linalg.pinv(a) @ np.asarray(motion, dtype=float), what)

    def heading_drive(self, heading: float) -> np.ndarray:
        """Each limb's signed share of the swing amplitude for walking at ``heading`` (rad)."""
        return self.twist_drive(np.array([math.cos(heading), math.sin(heading), 0.0]), "heading")

    def turning_drive(self, direction: int) -> np.ndarray:
        """Each limb's signed share for turning in place: ``direction`` +1 left, -1 right."""
        if direction not in (-1, 1):
            raise ControllerError("direction", "must be +1 (left) or -1 (right)", value=direction)
        return self.twist_drive(np.array([0.0, 0.0, float(direction)]), "turning")


def _normalised(effect: np.ndarray, what: str) -> np.ndarray:
    """``effect`` over its largest magnitude; refused where that is nothing (a motion no limb's
    push makes, but for rounding: the pseudo-inverse gives 0 where nothing helps)."""
    largest = float(np.max(np.abs(effect)))
    if not largest > 1e-9:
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
    return LimbPushes(force.reshape(n, 2), moment, at)
