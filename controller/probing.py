"""Morphological probing: the twitching routine as a controller (paper, section III-B.1).

:class:`TwitchRoutine` is driven like any controller: each control tick it gets
a :class:`~controller.frame.SensorFrame` and returns the motor targets, and it
sets :attr:`TwitchRoutine.settings`, every servo's compliance for the period
(:mod:`controller.servo`). It runs :class:`~controller.twitch.TwitchProtocol`
as the paper's robots did (their firmware, ``hardware-data.md``): after a first
settling, each twitch holds the neutral pose with every servo at its default
settings (``HOLDING``); ramps one motor out with that motor at ``TWITCH_MOVING``
and every other at ``TWITCH_SOFT``; brings every servo back, from where it
stands, to the neutral pose, the settings unchanged; and re-centres every servo
at ``RECENTRING``. It records every ramp with the still samples before it, so
that the causal filter and the accelerometer's gravity offset start from rest;
eq. (6) then learns on the ramp samples only.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from .errors import ControllerError
from .frame import SensorFrame
from .hebbian import HebbianConfig, TwitchJacobian, TwitchRecord, eta_for_convergence, learn_twitch_jacobian
from .protocol import FILTER_WINDOW
from .servo import HOLDING, RECENTRING, TWITCH_MOVING, TWITCH_SOFT, ComplianceSetting
from .twitch import TwitchProtocol, twitch_rates

PRE_SAMPLES = FILTER_WINDOW  # still samples recorded before each ramp: the moving average's length
# The frame received at a ramp's first tick still shows the robot at rest (its target was
# only just sent), so a recording holds PRE_SAMPLES + 1 still frames, then the ramp.
STILL_FRAMES = PRE_SAMPLES + 1


@dataclass(frozen=True, eq=False)
class TwitchRecording:
    """The raw sensor samples of one twitch: STILL_FRAMES at rest, then the ramp."""

    motor: int
    direction: int
    time: np.ndarray  # (T,)
    servo_positions: np.ndarray  # (T, n_motors)
    load_forces: np.ndarray  # (T, n_load_cells, 3)
    accelerometer: np.ndarray  # (T, 3)
    gyro: np.ndarray  # (T, 3)


@dataclass(frozen=True, eq=False)
class TwitchLearning:
    """What the twitching learned: the Jacobian of eq. (6), the learning rate eta it was
    learned with, every twitch's record it learned from, the twitches it left out because the
    motor did not move the commanded way ((motor, direction, net motion in rad) each), and the
    (motor, direction) pairs none of whose twitches moved, learned from the other direction."""

    jacobian: TwitchJacobian
    eta: float
    records: tuple[TwitchRecord, ...]
    unmoved: tuple[tuple[int, int, float], ...] = ()
    one_way: tuple[tuple[int, int], ...] = ()


def within_range(load_forces: np.ndarray, limit: float) -> np.ndarray:
    """``load_forces`` (T, cells, 3) with every reading beyond +-``limit`` replaced by the one
    before it (or 0 for the first), as the firmware discards a load cell's out-of-range value
    as a communication error (``LIMIT_VAL_LC_LEARNING``)."""
    out = load_forces.copy()
    bad = np.abs(out) > limit
    if bad[0].any():
        out[0][bad[0]] = 0.0
    for t in range(1, len(out)):
        if bad[t].any():
            out[t][bad[t]] = out[t - 1][bad[t]]
    return out


SETTLE_DURATION = 1.0  # s: the still time before the first twitch, the robot standing on its servos


class TwitchRoutine:
    """The twitching protocol for ``n_motors`` servos, one control tick at a time.

    ``soft`` is the setting of the servos that do not twitch while one does (the robots':
    ``TWITCH_SOFT``); ``settle_duration`` the still time before the first twitch."""

    def __init__(self, protocol: TwitchProtocol, n_motors: int, soft: ComplianceSetting = TWITCH_SOFT,
                 settle_duration: float = SETTLE_DURATION):
        self.protocol = protocol
        self.n_motors = n_motors
        self.soft = soft
        self._schedule = protocol.schedule(n_motors)
        self._settle = max(STILL_FRAMES, round(settle_duration / protocol.dt))
        self._hold = protocol.hold_samples
        self._ramp_samples = protocol.ramp_samples
        self._return = protocol.return_samples
        self._period = protocol.twitch_samples
        self._total_ticks = self._settle + len(self._schedule) * self._period
        self._tick = 0
        self._previous: tuple[int, int] | None = None  # where the last tick was (_where)
        self._ramps = {d: protocol.ramp(d) for d in (-1, 1)}
        self._buffer: deque[SensorFrame] = deque(maxlen=STILL_FRAMES + protocol.ramp_samples)
        self._holding = (HOLDING,) * n_motors
        self._recentring = (RECENTRING,) * n_motors
        self._twitching = tuple(tuple(TWITCH_MOVING if j == motor else soft for j in range(n_motors))
                                for motor in range(n_motors))
        self.settings: tuple[ComplianceSetting, ...] = self._holding
        self.recordings: list[TwitchRecording] = []

    @property
    def total_ticks(self) -> int:
        """Control ticks of the whole routine: the first settling, then every twitch."""
        return self._total_ticks

    @property
    def ramp_start_ticks(self) -> tuple[int, ...]:
        """The ticks at which each twitch's ramp begins: the robot has been held still at the
        neutral pose just before each of them."""
        return tuple(self._settle + k * self._period + self._hold for k in range(len(self._schedule)))

    @property
    def done(self) -> bool:
        """Whether every twitch has been made and recorded."""
        return self._tick >= self._total_ticks

    @property
    def current_twitch(self) -> tuple[int, int] | None:
        """(motor, direction +-1) of the twitch whose period the last :meth:`step` was in (its
        hold, ramp, return or recentring), None while the robot settles and before the first step."""
        return None if self._previous is None else self._schedule[self._previous[0]]

    def _where(self, tick: int) -> tuple[int, int] | None:
        """(twitch index, sample within its period) for a tick of a twitch, else None."""
        if tick < self._settle or tick >= self._total_ticks:
            return None
        return divmod(tick - self._settle, self._period)

    def step(self, frame: SensorFrame) -> np.ndarray:
        """Record ``frame`` and return the targets for the next control period."""
        self._buffer.append(frame)
        tick = self._tick
        previous = self._previous  # _where(tick - 1), as the last step found it
        if previous is not None and previous[1] == self._hold + self._ramp_samples - 1:
            self._close(previous[0])
        targets = np.zeros(self.n_motors)
        self.settings = self._holding
        where = self._previous = self._where(tick)
        if where is not None:
            k, i = where
            motor, direction = self._schedule[k]
            ramp = i - self._hold
            if 0 <= ramp < self._ramp_samples:
                targets[motor] = self._ramps[direction][ramp]
                self.settings = self._twitching[motor]
            elif 0 <= ramp - self._ramp_samples < self._return:
                # every servo from where it stands back to the neutral pose (the firmware's
                # twitch_part2_allrecentering): goal = position x (remaining / return samples)
                n = ramp - self._ramp_samples + 1
                targets = frame.servo_positions * ((self._return - n) / self._return)
                self.settings = self._twitching[motor]
            elif ramp >= self._ramp_samples:
                self.settings = self._recentring
        self._tick += 1
        return targets

    def _close(self, k: int) -> None:
        """The frame just received ends twitch ``k``: keep it and the samples before it."""
        frames = self._buffer  # the last STILL_FRAMES + ramp_samples frames
        motor, direction = self._schedule[k]
        self.recordings.append(TwitchRecording(
            motor, direction,
            np.array([f.time for f in frames]),
            np.array([f.servo_positions for f in frames]),
            within_range(np.array([f.load_forces for f in frames]), self.protocol.load_cell_limit),
            np.array([f.accelerometer for f in frames]),
            np.array([f.gyro for f in frames])))

    def learn(self, eta: float | None = None, tolerance: float = 0.01,
              record_history: bool = False) -> TwitchLearning:
        """Eq. (6) over every recorded ramp; ``eta`` by default converges within the cycles.

        Rates come from :func:`~controller.twitch.twitch_rates` over each whole
        recording (filter, then differentiate or integrate); the learning uses
        the ramp samples only, the still ones before them are dropped.

        A twitch whose motor did not move the commanded way (read back, its net motion over the
        ramp is zero or the other way: a small ramp a loaded servo's compliance and gearbox
        absorb) measures no slope in that direction and is left out; a motor none of whose
        twitches moved one way is learned from the other (``TwitchLearning.one_way``).

        Raises:
            ControllerError: a motor that moved in neither direction.
        """
        dt = self.protocol.dt
        records, unmoved = [], []
        for r in self.recordings:
            mdot, sdot = twitch_rates(r.servo_positions, r.load_forces, r.accelerometer, r.gyro, dt,
                                      rest_samples=STILL_FRAMES)
            net = float(np.sum(mdot[STILL_FRAMES:, r.motor]) * dt)
            if np.sign(net) != r.direction:
                unmoved.append((r.motor, r.direction, net))
                continue
            records.append(TwitchRecord(r.motor, r.direction, mdot[STILL_FRAMES:],
                                        sdot[STILL_FRAMES:]))
        learned = {(rec.motor, rec.direction) for rec in records}
        one_way = tuple(sorted({(m, d) for m, d, _ in unmoved} - learned))
        stuck = sorted({m for m, d in one_way if (m, -d) in one_way})
        if stuck:
            raise ControllerError("twitching", "some servos did not move in either direction in any "
                                  "twitch, so nothing can be learned of them", value=stuck,
                                  expected="a larger twitch amplitude")
        if eta is None:
            mdot_sq = float(np.mean([np.mean(rec.mdot[:, rec.motor] ** 2) for rec in records]))
            eta = eta_for_convergence(mdot_sq, self.protocol.ramp_samples, self.protocol.cycles,
                                      tolerance)
        jacobian = learn_twitch_jacobian(records, HebbianConfig(eta), record_history=record_history,
                                         one_way=one_way)
        return TwitchLearning(jacobian, eta, tuple(records), tuple(unmoved), one_way)
