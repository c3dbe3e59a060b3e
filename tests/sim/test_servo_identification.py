"""Identifying the AX-12A model: the bench is the runtime's servo, a synthetic recording is fitted
back to the parameters that made it, and bad recordings are refused with what is wrong."""

from __future__ import annotations

import numpy as np
import pytest

from modkit.catalogue.parts import load_catalogue
from modkit.controller.servo import ComplianceSetting
from modkit.errors import ModkitError
from modkit.sim.servo_identification import (
    RecordingError,
    ServoParameters,
    ServoRecording,
    agreement,
    compliance_gains,
    fit,
    simulate,
    step_goal,
)

SERVO = load_catalogue()["ax12a"].servo
RES = SERVO.resolution.value
STIFF = ComplianceSetting(1, 32, 32)
TRUE = ServoParameters(armature=0.006, damping=0.2, frictionloss=0.05)
# the catalogue's estimates before the identification (the identified ones are near TRUE): a
# model far from the one that made the recordings
ESTIMATED = ServoParameters(armature=0.002, damping=0.24, frictionloss=0.1)


def synthetic(parameters: ServoParameters, compliance: ComplianceSetting, step: float = -1.0,
              name: str = "synthetic") -> ServoRecording:
    """A step recording made by the bench: goal 0 -> ``step`` rad at 0.3 s, 0.9 s at 1 kHz, the
    position read in whole position units as the servo reports it, and the goal then put at the
    recorded onset, as for the real recordings."""
    time = np.arange(0.0, 0.9, 0.001)
    goal = np.where(time >= 0.3, step, 0.0)
    made = simulate(ServoRecording(name, time, goal, np.zeros_like(time), np.zeros_like(time), compliance),
                    parameters, SERVO, lead=False)
    position = np.rint(made.position / RES) * RES
    onset_goal = step_goal(time, position, [0.0, step], RES, name)
    return ServoRecording(name, time, onset_goal, position, made.load, compliance)


def test_the_bench_uses_the_runtimes_gains_for_the_control_table():
    kp, band = compliance_gains(SERVO, STIFF)
    assert kp == pytest.approx(1.5 / (32 * RES))  # 9.2 N m/rad (bioloid-facts.md)
    assert band == 0.0  # margin 1 less punch / kp (5.1 mrad) leaves no band
    _, wide = compliance_gains(SERVO, ComplianceSetting(25, 32, 32))
    assert wide == pytest.approx(25 * RES - 32 / 1023 * 1.5 / kp)  # the punch folded into the ramp
    soft_kp, soft_band = compliance_gains(SERVO, ComplianceSetting(2, 128, 20))
    assert soft_kp == pytest.approx(2.29, abs=0.01) and soft_band == 0.0  # no dead band left


def test_a_saturated_step_runs_at_the_back_emf_speed_and_settles_on_the_goal():
    time = np.arange(0.0, 1.0, 0.001)
    goal = np.where(time >= 0.05, -1.5, 0.0)
    rec = ServoRecording("step", time, goal, np.zeros_like(time), np.zeros_like(time), STIFF)
    response = simulate(rec, TRUE, SERVO, lead=False)
    speed = np.abs(np.gradient(response.position, time)).max()
    assert speed == pytest.approx((1.5 - TRUE.frictionloss) / TRUE.damping, rel=0.03)
    assert abs(response.position[-1] + 1.5) < RES  # within the one-unit margin
    middle = np.abs(np.gradient(response.position, time)) > 0.98 * speed
    # the net torque at full speed is what the dry friction takes: stall - damping x speed
    assert np.median(np.abs(response.load[middle])) == pytest.approx(TRUE.frictionloss, abs=0.02)


def test_the_onset_is_where_the_recording_puts_it_and_the_model_explains_it():
    rec = synthetic(TRUE, STIFF)
    onset = rec.time[rec.goal_changes()[0]]
    assert 0.3 < onset < 0.33  # a step's latency: ~10 ms of acceleration to 2.5 units
    found = agreement(rec, simulate(rec, TRUE, SERVO))
    assert found.position_rms < 0.5  # deg: what the position quantum (0.29 deg) leaves
    estimated = agreement(rec, simulate(rec, ESTIMATED, SERVO))
    assert estimated.position_rms > 3 * found.position_rms


def test_a_synthetic_recording_is_fitted_back_to_the_parameters_that_made_it():
    recordings = [synthetic(TRUE, STIFF, -1.0, "a"), synthetic(TRUE, ComplianceSetting(1, 8, 8), 0.8, "b"),
                  synthetic(TRUE, ComplianceSetting(20, 32, 32), -0.9, "c")]
    start = ESTIMATED  # not the catalogue's: its identified values are already near TRUE
    result = fit(recordings, SERVO, start, load_weight=0.0, stride=2)
    assert result.converged
    assert result.parameters.armature == pytest.approx(TRUE.armature, rel=0.1)
    assert result.parameters.damping == pytest.approx(TRUE.damping, rel=0.05)
    assert result.parameters.frictionloss == pytest.approx(TRUE.frictionloss, rel=0.3)


def test_bad_recordings_are_refused_with_what_is_wrong():
    t = np.array([0.0, 0.1, 0.1, 0.3])
    with pytest.raises(RecordingError) as e:
        ServoRecording("bench.mat", t, np.zeros(4), np.array([0, np.nan, 0, 0]), np.zeros(3), STIFF)
    text = str(e.value)
    assert "bench.mat" in text and "load has 3 samples where time has 4" in text
    assert "position has 1 values that are not finite" in text and "sample 2 is at 0.1 s" in text
    with pytest.raises(RecordingError, match="never moved towards"):
        step_goal(np.arange(0, 2, 0.001), np.zeros(2000), [0.0, -1.0], RES, "still.mat")
    with pytest.raises(ModkitError, match="armature"):
        ServoParameters(armature=0.0, damping=0.2, frictionloss=0.05)
    with pytest.raises(ModkitError, match="cannot fit"):
        fit([synthetic(TRUE, STIFF)], SERVO, TRUE, free=("stiffness",))
