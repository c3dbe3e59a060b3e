"""Morphological probing: the twitching routine as a controller (paper, section III-B.1).

:class:`TwitchRoutine` is driven like any controller: each control tick it gets
a :class:`~controller.frame.SensorFrame` and returns the motor targets. It holds
the neutral pose, then twitches each motor in turn: a ramp of +-amplitude over
``ramp_duration``, then back to 0 and a rest of ``rest_duration`` to settle,
``cycles`` times in both directions. It records every twitch with a few
samples of the still robot before it, so that the causal filter and the
accelerometer's gravity offset start from rest; eq. (6) then learns on the ramp
samples only.

Compliance (section III-B.1): the servos hold the structure but must not
block the movement a twitch induces, so every servo but the twitching one
works with the compliance margin (a dead band around its goal); the twitching
servo itself (margin 0) follows its ramp, which could lie inside the margin. A
servo turns stiff at the start of the rest before its ramp, so that it has
settled at its neutral angle when the ramp starts, and stays stiff through the
rest after it, while it is re-centred. :attr:`TwitchRoutine.compliance` gives
the margins for the current period.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from .frame import SensorFrame
from .hebbian import HebbianConfig, TwitchJacobian, TwitchRecord, eta_for_convergence, learn_twitch_jacobian
from .protocol import FILTER_WINDOW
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
    learned with, and every twitch's record."""

    jacobian: TwitchJacobian
    eta: float
    records: tuple[TwitchRecord, ...]


class TwitchRoutine:
    """The twitching protocol for ``n_motors`` servos, one control tick at a time."""

    def __init__(self, protocol: TwitchProtocol, n_motors: int, compliance_margin: float = 0.0,
                 settle_duration: float = 1.0):
        self.protocol = protocol
        self.n_motors = n_motors
        self.compliance_margin = compliance_margin
        self._margins = np.full(n_motors, compliance_margin)
        self.compliance = self._margins.copy()
        self._schedule = protocol.schedule(n_motors)
        self._settle = max(PRE_SAMPLES, round(settle_duration / protocol.dt))
        self._ramp_samples = protocol.ramp_samples
        self._period = self._ramp_samples + protocol.rest_samples
        self._total_ticks = self._settle + len(self._schedule) * self._period
        self._tick = 0
        self._ramps = {d: protocol.ramp(d) for d in (-1, 1)}
        self._buffer: deque[SensorFrame] = deque(maxlen=STILL_FRAMES + protocol.ramp_samples)
        self.recordings: list[TwitchRecording] = []

    @property
    def total_ticks(self) -> int:
        """Control ticks of the whole routine: the first settling, then every twitch and rest."""
        return self._total_ticks

    @property
    def ramp_start_ticks(self) -> tuple[int, ...]:
        """The ticks at which each twitch's ramp begins: the robot has rested at the neutral
        pose just before each of them."""
        return tuple(self._settle + k * self._period for k in range(len(self._schedule)))

    @property
    def done(self) -> bool:
        """Whether every twitch has been made and recorded."""
        return self._tick >= self._total_ticks

    def _where(self, tick: int) -> tuple[int, int] | None:
        """(twitch index, sample within its ramp) for a tick inside a ramp, else None."""
        if tick < self._settle:
            return None
        k, i = divmod(tick - self._settle, self._period)
        if k >= len(self._schedule) or i >= self._ramp_samples:
            return None
        return k, i

    def step(self, frame: SensorFrame) -> np.ndarray:
        """Record ``frame`` and return the targets for the next control period."""
        self._buffer.append(frame)
        tick = self._tick
        previous = self._where(tick - 1)
        if previous is not None and previous[1] == self._ramp_samples - 1:
            self._close(previous[0])
        targets = np.zeros(self.n_motors)
        self.compliance = self._margins.copy()
        if tick < self._settle:
            self.compliance[self._schedule[0][0]] = 0.0
        elif tick < self._total_ticks:
            k, i = divmod(tick - self._settle, self._period)
            motor, direction = self._schedule[k]
            self.compliance[motor] = 0.0  # stiff through its ramp and the re-centring
            if i < self._ramp_samples:
                targets[motor] = self._ramps[direction][i]
            elif k + 1 < len(self._schedule):
                self.compliance[self._schedule[k + 1][0]] = 0.0  # settles before its ramp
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
            np.array([f.load_forces for f in frames]),
            np.array([f.accelerometer for f in frames]),
            np.array([f.gyro for f in frames])))

    def learn(self, eta: float | None = None, tolerance: float = 0.01,
              record_history: bool = False) -> TwitchLearning:
        """Eq. (6) over every recorded ramp; ``eta`` by default converges within the cycles.

        Rates come from :func:`~controller.twitch.twitch_rates` over each whole
        recording (filter, then differentiate or integrate); the learning uses
        the ramp samples only, the still ones before them are dropped.
        """
        dt = self.protocol.dt
        records = []
        for r in self.recordings:
            mdot, sdot = twitch_rates(r.servo_positions, r.load_forces, r.accelerometer, r.gyro, dt,
                                      rest_samples=STILL_FRAMES)
            records.append(TwitchRecord(r.motor, r.direction, mdot[STILL_FRAMES:],
                                        sdot[STILL_FRAMES:]))
        if eta is None:
            mdot_sq = float(np.mean([np.mean(rec.mdot[:, rec.motor] ** 2) for rec in records]))
            eta = eta_for_convergence(mdot_sq, self.protocol.ramp_samples, self.protocol.cycles,
                                      tolerance)
        jacobian = learn_twitch_jacobian(records, HebbianConfig(eta), record_history=record_history)
        return TwitchLearning(jacobian, eta, tuple(records))
