"""Causal signal processing for the twitch recordings (paper, section III-B.1).

All functions take time along axis 0 (samples x channels) and use only the present and past
samples, as the robot's microcontroller does: a causal moving average of size 5, a backward
difference to differentiate motor positions and load-cell forces, and a trapezoid sum to
integrate the accelerometer into a speed.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from .errors import ControllerError, checked_array
from .protocol import FILTER_WINDOW


def _check_size(size: int) -> None:
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise ControllerError("size", "the moving-average window must be a positive integer", value=size)


def _check_dt(dt: float) -> None:
    if not dt > 0.0:
        raise ControllerError("dt", "the sample time must be positive", value=dt, expected="dt > 0 seconds")


def _time_series(samples: np.ndarray) -> np.ndarray:
    x = np.asarray(samples, dtype=float)
    if x.ndim == 0 or len(x) == 0:
        raise ControllerError("samples", "needs at least one sample along axis 0 (time)", value=x.shape)
    return x


def moving_average(samples: np.ndarray, size: int = FILTER_WINDOW) -> np.ndarray:
    """Causal moving average: y[t] = mean(x[t-size+1 .. t]) over a (samples x channels) array.

    The first ``size - 1`` outputs average the samples seen so far (a shorter window) rather
    than padding with zeros, so a constant signal passes unchanged from the first sample.
    """
    _check_size(size)
    x = checked_array("samples", samples, (None, None))
    sums = np.cumsum(x, axis=0)
    sums[size:] = sums[size:] - sums[:-size]
    counts = np.minimum(np.arange(1, len(x) + 1), size)
    return sums / counts[:, None]


class MovingAverage:
    """The streaming form of :func:`moving_average`: one sample in, one filtered sample out.

    Feeding the rows of an array through :meth:`update` gives the rows of
    ``moving_average(array, size)``.
    """

    def __init__(self, size: int = FILTER_WINDOW) -> None:
        _check_size(size)
        self.size = size
        self._window: deque[np.ndarray] = deque(maxlen=size)

    def update(self, x: np.ndarray) -> np.ndarray:
        """Add one sample (a vector of channels) and return the mean of the current window."""
        sample = checked_array("x", x, (None,))
        if self._window and sample.shape != self._window[0].shape:
            raise ControllerError("x", "the number of channels changed between samples", value=sample.shape,
                                  expected=f"shape {self._window[0].shape}")
        self._window.append(sample)
        return np.mean(np.stack(self._window), axis=0)

    def reset(self) -> None:
        """Forget the past samples (e.g. between two twitches)."""
        self._window.clear()


def derivative(samples: np.ndarray, dt: float) -> np.ndarray:
    """Causal backward difference: xdot[t] = (x[t] - x[t-1]) / dt, with xdot[0] = 0.

    Works on any array with time along axis 0.
    """
    _check_dt(dt)
    x = _time_series(samples)
    rate = np.zeros_like(x)
    rate[1:] = np.diff(x, axis=0) / dt
    return rate


def cumulative_integral(samples: np.ndarray, dt: float) -> np.ndarray:
    """Causal cumulative trapezoid: X[t] = X[t-1] + dt * (x[t] + x[t-1]) / 2, with X[0] = 0.

    Works on any array with time along axis 0.
    """
    _check_dt(dt)
    x = _time_series(samples)
    total = np.zeros_like(x)
    total[1:] = np.cumsum(0.5 * dt * (x[1:] + x[:-1]), axis=0)
    return total
