"""Differential Hebbian learning of the sensor-motor Jacobian during twitching (paper, section III-B.2).

Eq. (6), for sensor i and motor j:

    dw_ij = eta * (mdot_j * sdot_i - mdot_j**2 * w_ij)

With one motor j moving, the error e = w_ij - w*_ij shrinks by the factor (1 - eta * mdot_j**2)
each sample, towards the fixed point w*_ij = E[mdot_j sdot_i] / E[mdot_j**2]: the least-squares
slope d s_i / d m_j. The two twitch directions are learnt in separate matrices and averaged
into the "Jacobian" around the neutral pose (Fig. 3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .errors import ControllerError, DivergentLearningRate, checked_array


@dataclass(frozen=True)
class HebbianConfig:
    """The learning rate ``eta`` of eq. (6); see :func:`eta_for_convergence` to choose it."""

    eta: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.eta) and self.eta > 0.0):
            raise ControllerError("eta", "the learning rate must be a positive finite number", value=self.eta)


class HebbianLearner:
    """The weights W (n_sensors x n_motors) of eq. (6), updated one sample at a time.

    Args:
        config: the learning rate.
        n_sensors, n_motors: the shape of W, which starts at zero.
        record_history: keep a copy of W after every update (for a convergence plot, Fig. 2b).
    """

    def __init__(self, config: HebbianConfig, n_sensors: int, n_motors: int, *,
                 record_history: bool = False) -> None:
        if n_sensors < 1 or n_motors < 1:
            raise ControllerError("n_sensors, n_motors", "both must be at least 1",
                                  value=(n_sensors, n_motors))
        self.config = config
        self._w = np.zeros((n_sensors, n_motors))
        self._history: list[np.ndarray] | None = [] if record_history else None

    @property
    def weights(self) -> np.ndarray:
        """A copy of W, shape (n_sensors, n_motors)."""
        return self._w.copy()

    @property
    def history(self) -> np.ndarray | None:
        """W after each update, shape (n_updates, n_sensors, n_motors); ``None`` unless recording."""
        if self._history is None:
            return None
        return np.array(self._history).reshape(-1, *self._w.shape)

    def update(self, mdot: np.ndarray, sdot: np.ndarray) -> None:
        """Apply eq. (6) once, for all i and j: W += eta * (outer(sdot, mdot) - W * mdot**2).

        Raises:
            DivergentLearningRate: if eta * mdot_j**2 >= 1 for some motor (W is left unchanged).
        """
        n_sensors, n_motors = self._w.shape
        m = checked_array("mdot", mdot, (n_motors,))
        s = checked_array("sdot", sdot, (n_sensors,))
        m_sq = m * m
        eta = self.config.eta
        if eta * m_sq.max() >= 1.0:
            raise DivergentLearningRate(eta, float(m_sq.max()))
        self._w += eta * (np.outer(s, m) - self._w * m_sq)
        if self._history is not None:
            self._history.append(self._w.copy())

    def update_one_motor(self, motor: int, mdot: np.ndarray, sdot: np.ndarray) -> None:
        """Eq. (6) for a run of samples in which only ``motor`` moves: the same as :meth:`update`
        with mdot zero but for that motor, sample after sample (then only column ``motor`` of W
        changes, by eta * (mdot_j sdot_i - mdot_j**2 w_ij)).

        Args:
            motor: the column of W that moves; mdot: (T,) its rates; sdot: (T, n_sensors).
        Raises:
            DivergentLearningRate: if eta * mdot_j**2 >= 1 for some sample (W is left unchanged).
        """
        n_sensors, n_motors = self._w.shape
        if not 0 <= motor < n_motors:
            raise ControllerError("motor", "is not a column of W", value=motor,
                                  expected=f"0 .. {n_motors - 1}")
        m = checked_array("mdot", mdot, (None,))
        s = checked_array("sdot", sdot, (len(m), n_sensors))
        eta = self.config.eta
        m_sq = m * m
        if len(m) and eta * m_sq.max() >= 1.0:
            raise DivergentLearningRate(eta, float(m_sq.max()))
        w = self._w[:, motor]  # a view: updated in place
        for m_j, m_j_sq, s_i in zip(m.tolist(), m_sq.tolist(), s):
            w += eta * (s_i * m_j - w * m_j_sq)
            if self._history is not None:
                self._history.append(self._w.copy())


def eta_for_convergence(mdot_sq_per_sample: float, samples_per_twitch: int, cycles: int,
                        tolerance: float = 0.01) -> float:
    """The learning rate that brings a weight within ``tolerance`` (relative) of its fixed point.

    Each sample of eq. (6) multiplies the error of w_ij by (1 - eta * mdot_j**2), so after
    N = samples_per_twitch * cycles samples of motor j in one direction the residual is
    (1 - eta * mdot**2)**N. Setting it equal to the tolerance gives

        eta = (1 - tolerance**(1 / N)) / mdot**2,

    the smallest eta that converges in ``cycles`` (the paper tunes eta for 5 cycles); a larger
    eta converges sooner but averages over fewer samples, so noise moves W more. Since
    0 < tolerance < 1, eta * mdot**2 < 1 holds by construction. Pass the mean of mdot_j**2 over
    the learnt samples: ln(1 - x) is concave, so by Jensen's inequality the true product over
    a varying mdot is at most the residual computed from its mean.

    Example: a 10 deg ramp over 0.5 s (mdot = 0.349 rad/s), 25 samples, 5 cycles, 1 %
    gives eta = 0.30 s**2/rad**2.
    """
    if not (math.isfinite(mdot_sq_per_sample) and mdot_sq_per_sample > 0.0):
        raise ControllerError("mdot_sq_per_sample",
                              "must be positive: a motor that does not move learns nothing",
                              value=mdot_sq_per_sample)
    if samples_per_twitch < 1 or cycles < 1:
        raise ControllerError("samples_per_twitch, cycles", "both must be at least 1",
                              value=(samples_per_twitch, cycles))
    if not 0.0 < tolerance < 1.0:
        raise ControllerError("tolerance", "the residual fraction must lie strictly between 0 and 1",
                              value=tolerance)
    n_samples = samples_per_twitch * cycles
    return (1.0 - tolerance ** (1.0 / n_samples)) / mdot_sq_per_sample


@dataclass(frozen=True, eq=False)
class TwitchRecord:
    """The learnt samples of one twitch: motor ``motor`` ramping in ``direction``.

    Attributes:
        motor: index of the twitching motor (0-based column of the Jacobian).
        direction: +1 for a positive ramp, -1 for a negative one.
        mdot: (T, n_motors) filtered motor velocities, rad/s (all servos, as read back).
        sdot: (T, n_sensors) filtered sensor rates, in the row order of the Jacobian.

    The T samples cover the outgoing ramp only (the blue area of Fig. 2a); the return to the
    neutral pose moves the other way and must not be included. The net motion of ``motor``
    must have the sign of ``direction``. Arrays are copied and made read-only.
    """

    motor: int
    direction: int
    mdot: np.ndarray
    sdot: np.ndarray

    def __post_init__(self) -> None:
        mdot = checked_array("TwitchRecord.mdot", self.mdot, (None, None)).copy()
        sdot = checked_array("TwitchRecord.sdot", self.sdot, (len(mdot), None)).copy()
        if self.direction not in (-1, 1):
            raise ControllerError("TwitchRecord.direction", "must be +1 or -1", value=self.direction)
        if not 0 <= self.motor < mdot.shape[1]:
            raise ControllerError("TwitchRecord.motor", "is not a column of mdot", value=self.motor,
                                  expected=f"0 .. {mdot.shape[1] - 1}")
        if np.sign(mdot[:, self.motor].sum()) != self.direction:
            raise ControllerError("TwitchRecord.direction",
                                  f"motor {self.motor} moves against the labelled direction",
                                  value=self.direction, expected="the sign of the motor's net motion")
        mdot.flags.writeable = False
        sdot.flags.writeable = False
        object.__setattr__(self, "mdot", mdot)
        object.__setattr__(self, "sdot", sdot)


@dataclass(frozen=True, eq=False)
class TwitchJacobian:
    """The result of :func:`learn_twitch_jacobian`, each matrix (n_sensors x n_motors).

    ``history_negative`` / ``history_positive`` hold W after every update of that direction
    (n_updates x n_sensors x n_motors) when asked for, else ``None``.
    """

    w_negative: np.ndarray
    w_positive: np.ndarray
    history_negative: np.ndarray | None = field(default=None, repr=False)
    history_positive: np.ndarray | None = field(default=None, repr=False)

    @property
    def jacobian(self) -> np.ndarray:
        """The average of both directions: d s_i / d m_j around the neutral pose."""
        return 0.5 * (self.w_negative + self.w_positive)

    @property
    def interleaved(self) -> np.ndarray:
        """(n_sensors, 2 n_motors) with columns M1-, M1+, M2-, M2+, ... as in the paper's Fig. 3."""
        n_sensors, n_motors = self.w_negative.shape
        return np.stack([self.w_negative, self.w_positive], axis=2).reshape(n_sensors, 2 * n_motors)


def learn_twitch_jacobian(records: Sequence[TwitchRecord], config: HebbianConfig, *,
                          record_history: bool = False,
                          one_way: Sequence[tuple[int, int]] = ()) -> TwitchJacobian:
    """Learn both twitch directions with eq. (6), in the order of ``records``.

    Positive and negative ramps each train their own :class:`HebbianLearner`. Of a record's
    mdot only the twitching motor's column is used (the others are set to 0, so eq. (6) leaves
    their weights unchanged): a compliant servo pushed by the twitch is a response, not a cause,
    and letting it in would credit it with the twitching motor's effect.

    ``one_way`` lists (motor, direction) pairs that may have no record (the motor never moved
    that way): their weights are the other direction's, so that the average (the Jacobian) is
    the one slope that was measured.

    Raises:
        ControllerError: if there are no records, their sizes differ, or some motor was not
            twitched in both directions, other than ``one_way``'s, or in neither (all records
            are checked before learning starts).
    """
    if not records:
        raise ControllerError("records", "no twitch records to learn from")
    n_motors, n_sensors = records[0].mdot.shape[1], records[0].sdot.shape[1]
    for k, record in enumerate(records):
        if record.mdot.shape[1] != n_motors or record.sdot.shape[1] != n_sensors:
            raise ControllerError(f"records[{k}]",
                                  "has a different number of motors or sensors than records[0]",
                                  value=(record.mdot.shape[1], record.sdot.shape[1]),
                                  expected=f"(n_motors, n_sensors) = {(n_motors, n_sensors)}")
    missing = sorted({(j, d) for j in range(n_motors) for d in (-1, 1)}
                     - {(r.motor, r.direction) for r in records} - set(one_way))
    unlearned = sorted({j for j, _ in one_way} - {r.motor for r in records})
    if unlearned:
        raise ControllerError("records", "some motors have no record in either direction",
                              value=unlearned, expected="at least one direction per motor")
    if missing:
        raise ControllerError("records", "some motors were not twitched in both directions",
                              value=missing, expected="at least one record per (motor, direction)")
    learners = {d: HebbianLearner(config, n_sensors, n_motors, record_history=record_history)
                for d in (-1, 1)}
    for record in records:
        learners[record.direction].update_one_motor(record.motor, record.mdot[:, record.motor], record.sdot)
    weights = {d: learners[d].weights for d in (-1, 1)}
    for j, d in one_way:
        weights[d][:, j] = weights[-d][:, j]
    return TwitchJacobian(weights[-1], weights[1], learners[-1].history, learners[1].history)
