"""The AX-12A's compliance settings (controller/servo.py): three control-table bytes, each held to
the range the control table gives it, the robots' named settings as their firmware sets them,
applied by the twitch routine where the firmware applies them, and turned by the simulator into
the gains the module's docstring states."""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest
from conftest import compiled

from modkit.controller.errors import ControllerError
from modkit.controller.frame import SensorFrame
from modkit.controller.probing import TwitchRoutine
from modkit.controller.servo import (
    HOLDING,
    PAPER_SOFT,
    RECENTRING,
    TWITCH_MOVING,
    TWITCH_SOFT,
    WALKING,
    ComplianceSetting,
)
from modkit.controller.twitch import TwitchProtocol

POSITION_UNIT = math.radians(300 / 1024)  # rad: the AX-12A's 0.29 degrees
# (field, lowest valid, highest valid): the control table's ranges
RANGES = [("margin", 0, 254), ("slope", 1, 254), ("punch", 0, 1023)]


def setting(**changes) -> ComplianceSetting:
    return dataclasses.replace(HOLDING, **changes)


@pytest.mark.parametrize("field, low, high", RANGES)
def test_each_byte_takes_its_control_table_range_and_nothing_beyond(field, low, high):
    assert getattr(setting(**{field: low}), field) == low
    assert getattr(setting(**{field: high}), field) == high
    for bad in (low - 1, high + 1):
        with pytest.raises(ControllerError) as info:
            setting(**{field: bad})
        error = info.value
        assert (error.quantity, error.value) == (f"compliance {field}", bad)
        assert str(error) == (f"compliance {field}: must be a whole number from {low} to {high} "
                              f"(AX-12A control table) (got {bad})")


@pytest.mark.parametrize("value", [2.0, "2", None, 2.5])
def test_a_byte_that_is_not_a_whole_number_is_refused(value):
    with pytest.raises(ControllerError, match="compliance margin: must be a whole number"):
        setting(margin=value)


def test_a_boolean_is_no_byte():
    """Elsewhere modkit never takes true or false for a number (a turn, a range, a K entry); a
    boolean margin would be written to learning.json as ``true``."""
    for value in (True, False):
        with pytest.raises(ControllerError, match="compliance margin: must be a whole number"):
            setting(margin=value)


def test_the_robots_settings_are_their_firmwares():
    bytes_of = lambda s: (s.margin, s.slope, s.punch)
    assert bytes_of(HOLDING) == (1, 32, 32)  # the firmware's defaults
    assert bytes_of(TWITCH_SOFT) == (2, 128, 20)
    assert bytes_of(TWITCH_MOVING) == (1, 32, 50)
    assert bytes_of(RECENTRING) == (1, 32, 30)
    assert bytes_of(WALKING) == (1, 16, 100)
    assert PAPER_SOFT == dataclasses.replace(TWITCH_SOFT, margin=50)  # the soft one, wider
    assert math.degrees(PAPER_SOFT.margin * POSITION_UNIT) == pytest.approx(15, abs=0.5)  # "15 deg"
    # the resting servos are the softest, the walking ones the stiffest
    assert TWITCH_SOFT.slope > HOLDING.slope > WALKING.slope


def test_a_setting_is_a_value_frozen_and_pickled_whole():
    """The runtime keys its gains by tuples of settings, and sends them to worker processes."""
    assert ComplianceSetting(1, 32, 32) == HOLDING and hash(ComplianceSetting(1, 32, 32)) == hash(HOLDING)
    assert len({HOLDING, ComplianceSetting(1, 32, 32), RECENTRING}) == 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        HOLDING.margin = 5  # type: ignore[misc]
    assert pickle.loads(pickle.dumps(TWITCH_SOFT)) == TWITCH_SOFT
    with pytest.raises(ControllerError) as info:
        setting(punch=1024)
    again = pickle.loads(pickle.dumps(info.value))
    assert (type(again), str(again), again.value) == (ControllerError, str(info.value), 1024)


def still(t: float, n: int) -> SensorFrame:
    return SensorFrame(t, np.zeros(n), np.zeros((n, 3)), np.zeros(n), np.zeros(3),
                       np.array([0.0, 0.0, 9.81]), np.array([1.0, 0.0, 0.0, 0.0]))


def test_the_twitch_routine_rests_the_other_servos_at_the_soft_setting_it_is_given():
    protocol = TwitchProtocol(cycles=1)
    routine = TwitchRoutine(protocol, 3, soft=PAPER_SOFT)
    seen = []
    while not routine.done:
        routine.step(still(len(seen) * protocol.dt, 3))
        seen.append(routine.settings)
    assert set(seen) == {(HOLDING,) * 3, (RECENTRING,) * 3, (TWITCH_MOVING, PAPER_SOFT, PAPER_SOFT),
                         (PAPER_SOFT, TWITCH_MOVING, PAPER_SOFT), (PAPER_SOFT, PAPER_SOFT, TWITCH_MOVING)}
    for start in routine.ramp_start_ticks:  # each twitch: one servo moving, the others soft
        assert seen[start].count(TWITCH_MOVING) == 1 and seen[start].count(PAPER_SOFT) == 2
        assert seen[start - 1] == (HOLDING,) * 3  # held at the firmware's defaults before it
    assert TWITCH_SOFT not in {s for period in seen for s in period}


def test_the_simulator_turns_the_slope_into_the_gain_the_module_states():
    """kp = stall torque / (slope x position unit): 16 ~ 18 N m/rad, 32 ~ 9.2, 128 ~ 2.3; the
    dead band is the margin less what the punch adds (modkit/sim/runtime.py)."""
    from modkit.sim.runtime import Simulation

    sim = Simulation(compiled("quadruped"))
    n = sim.n_motors
    kp = lambda s: sim.servo_gains((s,) * n)[0]
    band = lambda s: sim.servo_gains((s,) * n)[1]
    assert kp(WALKING) == pytest.approx(np.full(n, 18.3), abs=0.1)
    assert kp(HOLDING) == pytest.approx(np.full(n, 9.2), abs=0.05)
    assert kp(TWITCH_SOFT) == pytest.approx(np.full(n, 2.3), abs=0.05)
    unit = 0.005113  # rad: the catalogue's AX-12A resolution
    assert unit == pytest.approx(POSITION_UNIT, rel=2e-3)
    soft = band(PAPER_SOFT)  # 50 units of margin, less punch / kp
    assert soft == pytest.approx(np.full(n, 50 * unit - (20 / 1023 * 1.5) / kp(PAPER_SOFT)[0]))
    assert np.all(band(TWITCH_SOFT) == 0.0)  # the punch outreaches its 2-unit margin: no band left
    mixed = sim.servo_gains((TWITCH_MOVING,) + (TWITCH_SOFT,) * (n - 1))[0]
    assert mixed[0] == pytest.approx(kp(TWITCH_MOVING)[0]) and np.all(mixed[1:] == kp(TWITCH_SOFT)[1:])
