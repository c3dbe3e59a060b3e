"""The twitch protocol, the sensor row layout, and the raw-signal processing of section III-B."""

import math

import numpy as np
import pytest

from modkit.controller import ControllerError, SensorLayout, TwitchProtocol, twitch_rates
from modkit.controller.twitch import PAPER_TEXT_PROTOCOL


def test_sensor_layout_matches_fig3_rows():
    layout = SensorLayout(4)
    assert layout.n_sensors == 18
    assert layout.load_cell_rows[2] == (6, 7, 8)
    assert layout.load_cell_z_rows == (2, 5, 8, 11)
    assert layout.speed_rows == (12, 13, 14) and layout.gyro_rows == (15, 16, 17)


def test_robots_protocol():
    protocol = TwitchProtocol()
    assert protocol.ramp_samples == 20 and protocol.hold_samples == 20
    assert protocol.return_samples == 20 and protocol.recentre_samples == 60
    assert protocol.twitch_samples * protocol.dt == pytest.approx(3.0)
    ramp = protocol.ramp(-1)
    assert len(ramp) == 20 and ramp[-1] == pytest.approx(-math.radians(8.203), abs=1e-4)
    assert PAPER_TEXT_PROTOCOL.ramp_samples == 25
    assert PAPER_TEXT_PROTOCOL.ramp(1)[-1] == pytest.approx(math.radians(10))
    assert np.all(np.diff(ramp) < 0)
    schedule = protocol.schedule(8)
    assert len(schedule) == 80 and schedule[:3] == ((0, -1), (0, 1), (1, -1))
    assert all(schedule.count((j, d)) == 5 for j in range(8) for d in (-1, 1))
    with pytest.raises(ControllerError, match="direction"):
        protocol.ramp(0)


def test_twitch_rates_follow_the_paper_processing():
    rng = np.random.default_rng(4)
    dt, n_samples, n_motors, n_cells = 0.02, 40, 3, 2
    positions = np.zeros((n_samples, n_motors))
    positions[5:30, 1] = PAPER_TEXT_PROTOCOL.ramp(1)
    positions[30:, 1] = math.radians(10)
    stiffness = rng.normal(size=(n_cells * 3, n_motors))  # forces linear in the motor angles
    forces = (positions @ stiffness.T + 5.0).reshape(n_samples, n_cells, 3)
    accelerometer = np.tile([0.0, 0.0, 9.81], (n_samples, 1))
    accelerometer[10:, 0] += 0.5
    gyroscope = np.tile([0.1, -0.2, 0.3], (n_samples, 1))
    mdot, sdot = twitch_rates(positions, forces, accelerometer, gyroscope, dt)
    assert sdot.shape == (n_samples, SensorLayout(n_cells).n_sensors)
    np.testing.assert_allclose(mdot[12:30, 1], math.radians(10) / 0.5)  # the ramp speed, past the filter
    # filtering commutes with a linear map
    np.testing.assert_allclose(sdot[:, :6], mdot @ stiffness.T, atol=1e-9)
    speed_x = sdot[:, SensorLayout(n_cells).speed_rows[0]]
    np.testing.assert_allclose(np.diff(speed_x[20:]) / dt, 0.5)  # gravity removed, acceleration integrated
    assert np.all(speed_x[:10] == 0.0)
    # gravity removed
    np.testing.assert_allclose(sdot[:, SensorLayout(n_cells).speed_rows[2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(sdot[:, 9:], np.tile([0.1, -0.2, 0.3], (n_samples, 1)))
    with pytest.raises(ControllerError, match="shape"):
        twitch_rates(positions, forces[:, :, :2], accelerometer, gyroscope, dt)
