"""The twitching protocol and the sensor rows of the Jacobian (paper, section III-B.1-2).

Row order of sdot and of the learnt Jacobian (Fig. 3): load cell 1 x, y, z, ..., load cell n
x, y, z, then body speed x, y, z, then gyroscope roll, pitch, yaw: 3 n_load_cells + 6 rows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ControllerError, checked_array
from .filters import cumulative_integral, derivative, moving_average
from .protocol import CONTROL_PERIOD, FILTER_WINDOW


@dataclass(frozen=True)
class SensorLayout:
    """Where each sensor channel sits among the rows of sdot and of the Jacobian."""

    n_load_cells: int

    def __post_init__(self) -> None:
        if self.n_load_cells < 1:
            raise ControllerError("n_load_cells", "must be at least 1", value=self.n_load_cells)

    @property
    def n_sensors(self) -> int:
        """Rows of the Jacobian: three per load cell, then body speed and gyro (three each)."""
        return 3 * self.n_load_cells + 6

    @property
    def load_cell_rows(self) -> tuple[tuple[int, int, int], ...]:
        """Rows (x, y, z) of each load cell, the ``load_cell_rows`` of eq. (7)."""
        return tuple((3 * c, 3 * c + 1, 3 * c + 2) for c in range(self.n_load_cells))

    @property
    def load_cell_z_rows(self) -> tuple[int, ...]:
        """The z row of each load cell, the LCz rows of eq. (8)."""
        return tuple(3 * c + 2 for c in range(self.n_load_cells))

    @property
    def speed_rows(self) -> tuple[int, int, int]:
        """Rows of the body speed (x, y, z), integrated from the accelerometer."""
        first = 3 * self.n_load_cells
        return first, first + 1, first + 2

    @property
    def gyro_rows(self) -> tuple[int, int, int]:
        """Rows of the gyro (roll, pitch, yaw rates)."""
        first = 3 * self.n_load_cells + 3
        return first, first + 1, first + 2


POSITION_UNIT = math.radians(300.0 / 1024.0)  # rad: one AX-12A position step (e-manual)


@dataclass(frozen=True)
class TwitchProtocol:
    """How every motor twitches, as the paper's robots ran it (``hardware-data.md``).

    Each twitch has four phases: ``hold_duration`` still at the neutral pose, a ramp of
    ``amplitude`` over ``ramp_duration`` (the only samples eq. (6) learns from), a return of
    every servo from where it stands to the neutral pose over ``return_duration``, and
    ``recentre_duration`` at the neutral pose; each motor twitches -1 then +1, ``cycles`` times.

    Defaults are the robots' firmware, where it differs from the paper's text (section
    III-B.1: 10 deg over 500 ms sampled every 20 ms, 1 s between twitches): sampling every
    25 ms, a ramp of 1.4 position units a sample (20 samples: 28 units, 8.2 deg), three phases
    of 500 ms and 1500 ms of re-centring after each twitch (the firmware's
    ``RECENTERING_BETWEEN_ACTION`` runs inside its loop over directions). A load-cell reading
    above ``load_cell_limit`` (the cells' 50 N range) is taken as a communication error and
    replaced by the previous one, as the firmware does.
    """

    amplitude: float = 20 * 1.4 * POSITION_UNIT
    ramp_duration: float = 0.5
    hold_duration: float = 0.5
    return_duration: float = 0.5
    recentre_duration: float = 1.5
    dt: float = 0.025
    cycles: int = 5
    load_cell_limit: float = 50.0  # N

    def __post_init__(self) -> None:
        if not (self.amplitude > 0.0 and self.dt > 0.0 and self.ramp_duration >= self.dt):
            raise ControllerError("TwitchProtocol", "needs amplitude > 0 and ramp_duration >= dt > 0",
                                  value=(self.amplitude, self.ramp_duration, self.dt))
        if (self.hold_duration < FILTER_WINDOW * self.dt or self.return_duration < 0.0
                or self.recentre_duration < 0.0 or self.cycles < 1):
            raise ControllerError("TwitchProtocol", f"needs hold_duration >= {FILTER_WINDOW} samples "
                                  "(the filter starts from rest), return and recentre durations >= 0 "
                                  "and cycles >= 1", value=(self.hold_duration, self.return_duration,
                                                            self.recentre_duration, self.cycles))
        if not self.load_cell_limit > 0.0:
            raise ControllerError("load_cell_limit", "must be positive", value=self.load_cell_limit)

    def _samples(self, duration: float) -> int:
        return round(duration / self.dt)

    @property
    def ramp_samples(self) -> int:
        """Control ticks of one ramp (20 at the robots' 500 ms and 25 ms)."""
        return self._samples(self.ramp_duration)

    @property
    def hold_samples(self) -> int:
        """Control ticks held still at the neutral pose before each ramp."""
        return self._samples(self.hold_duration)

    @property
    def return_samples(self) -> int:
        """Control ticks of the return to the neutral pose after a ramp."""
        return self._samples(self.return_duration)

    @property
    def recentre_samples(self) -> int:
        """Control ticks of re-centring after each twitch."""
        return self._samples(self.recentre_duration)

    @property
    def twitch_samples(self) -> int:
        """Control ticks of one twitch, its four phases together."""
        return self.hold_samples + self.ramp_samples + self.return_samples + self.recentre_samples

    def schedule(self, n_motors: int) -> tuple[tuple[int, int], ...]:
        """The (motor, direction) of every twitch in order: each cycle twitches every motor -1 then +1."""
        return tuple((j, d) for _ in range(self.cycles) for j in range(n_motors) for d in (-1, 1))

    def ramp(self, direction: int) -> np.ndarray:
        """Goal angles (rad) of the twitching motor, one per control period, ending at +-amplitude."""
        if direction not in (-1, 1):
            raise ControllerError("direction", "must be +1 or -1", value=direction)
        steps = np.arange(1, self.ramp_samples + 1)
        return direction * self.amplitude * steps / self.ramp_samples


# The paper's text, for comparison: 10 deg over 500 ms at 20 ms, 1 s between twitches.
PAPER_TEXT_PROTOCOL = TwitchProtocol(amplitude=math.radians(10.0), dt=CONTROL_PERIOD, hold_duration=0.5,
                                     return_duration=0.0, recentre_duration=0.5)


def twitch_rates(motor_positions: np.ndarray, load_forces: np.ndarray, accelerometer: np.ndarray,
                 gyroscope: np.ndarray, dt: float, window: int = FILTER_WINDOW,
                 rest_samples: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Turn one twitch recording into (mdot, sdot) for eq. (6), rows as in :class:`SensorLayout`.

    Args:
        motor_positions: (T, n_motors) servo angles read back, rad.
        load_forces: (T, n_load_cells, 3) load-cell forces x, y, z, N.
        accelerometer: (T, 3) body acceleration, m/s**2, gravity included.
        gyroscope: (T, 3) roll, pitch, yaw rates, rad/s.
        dt: sample time, s; window: size of the causal moving average (paper: 5).

    Every signal is first smoothed by the causal moving average. Motor positions and load
    forces are then differentiated; the gyroscope is a rate already; the accelerometer minus
    the mean of its first ``rest_samples`` raw samples, taken at rest so it holds gravity and
    bias, is integrated into a speed. The recording must therefore start with the robot still.
    """
    m = checked_array("motor_positions", motor_positions, (None, None))
    n_samples = len(m)
    forces = checked_array("load_forces", load_forces, (n_samples, None, 3))
    acc = checked_array("accelerometer", accelerometer, (n_samples, 3))
    gyro = checked_array("gyroscope", gyroscope, (n_samples, 3))
    mdot = derivative(moving_average(m, window), dt)
    force_rate = derivative(moving_average(forces.reshape(n_samples, -1), window), dt)
    acc_smooth = moving_average(acc, window)
    at_rest = np.mean(acc[:max(1, rest_samples)], axis=0)  # gravity and bias, robot still
    speed = cumulative_integral(acc_smooth - at_rest, dt)
    return mdot, np.hstack([force_rate, speed, moving_average(gyro, window)])
