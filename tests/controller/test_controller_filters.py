"""Causal filters: equal to their naive definitions, and blind to the future."""

import numpy as np
import pytest

from modkit.controller import ControllerError, MovingAverage, cumulative_integral, derivative, moving_average

RNG = np.random.default_rng(7)


def test_moving_average_matches_naive_window_mean():
    x = RNG.normal(size=(40, 3))
    naive = np.array([x[max(0, t - 4):t + 1].mean(axis=0) for t in range(len(x))])
    np.testing.assert_allclose(moving_average(x, 5), naive, atol=1e-12)


def test_streaming_moving_average_equals_batch():
    x = RNG.normal(size=(30, 4))
    stream = MovingAverage(5)
    np.testing.assert_allclose(np.array([stream.update(row) for row in x]), moving_average(x, 5), atol=1e-12)
    stream.reset()
    np.testing.assert_allclose(stream.update(x[7]), x[7])


def test_filters_are_causal():
    x = RNG.normal(size=(50, 2))
    changed = x.copy()
    changed[30:] += 100.0
    for f in (lambda s: moving_average(s, 5), lambda s: derivative(s, 0.02),
              lambda s: cumulative_integral(s, 0.02)):
        np.testing.assert_array_equal(f(x)[:30], f(changed)[:30])
        assert not np.allclose(f(x)[30:], f(changed)[30:])


def test_derivative_and_integral_of_known_signals():
    dt = 0.01
    t = np.arange(0, 2, dt)
    np.testing.assert_allclose(derivative(3.0 * t - 1.0, dt)[1:], 3.0)
    assert derivative(3.0 * t, dt)[0] == 0.0
    integral = cumulative_integral(np.sin(t)[:, None], dt)[:, 0]
    np.testing.assert_allclose(integral, 1.0 - np.cos(t), atol=dt**2)


def test_bad_window_and_dt_raise():
    with pytest.raises(ControllerError, match="size"):
        moving_average(np.zeros((3, 1)), 0)
    with pytest.raises(ControllerError, match="dt"):
        derivative(np.zeros(3), 0.0)
    stream = MovingAverage(3)
    stream.update(np.zeros(2))
    with pytest.raises(ControllerError, match="channels"):
        stream.update(np.zeros(3))
