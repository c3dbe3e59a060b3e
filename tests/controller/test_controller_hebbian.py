"""Eq. (6) on synthetic twitches: it recovers a known Jacobian, and its guards fire."""

import numpy as np
import pytest

from modkit.controller import (
    ControllerError,
    DivergentLearningRate,
    TwitchProtocol,
    derivative,
    moving_average,
)
from modkit.controller.hebbian import (
    HebbianConfig,
    HebbianLearner,
    TwitchRecord,
    eta_for_convergence,
    learn_twitch_jacobian,
)

N_SENSORS, N_MOTORS = 18, 8


def synthetic_twitches(jacobian, rng, noise=0.01, protocol=None):
    """Paper protocol: ramp one motor at a time, filter, differentiate; sdot = J mdot + noise."""
    if protocol is None:
        protocol = TwitchProtocol()
    records = []
    lead_in = 5  # still samples before the ramp, so the causal filter starts from rest
    for motor, direction in protocol.schedule(N_MOTORS):
        positions = np.zeros((lead_in + protocol.ramp_samples + 4, N_MOTORS))
        positions[lead_in:lead_in + protocol.ramp_samples, motor] = protocol.ramp(direction)
        positions[lead_in + protocol.ramp_samples:, motor] = direction * protocol.amplitude
        mdot = derivative(moving_average(positions, 5), protocol.dt)
        clean = mdot @ jacobian.T
        sdot = clean + noise * np.sqrt(np.mean(clean[lead_in:] ** 2)) * rng.normal(size=clean.shape)
        records.append(TwitchRecord(motor, direction, mdot, sdot))
    return records


def relative_error(estimate, truth):
    return np.linalg.norm(estimate - truth) / np.linalg.norm(truth)


def test_twitch_learning_recovers_known_jacobian_within_2_percent():
    rng = np.random.default_rng(2024)
    truth = rng.normal(size=(N_SENSORS, N_MOTORS))
    records = synthetic_twitches(truth, rng)
    moving = np.concatenate([r.mdot[:, r.motor] for r in records])
    moving = moving[moving != 0.0]
    per_twitch = len(moving) // len(records)
    eta = eta_for_convergence(float(np.mean(moving**2)), per_twitch, cycles=5, tolerance=0.005)
    result = learn_twitch_jacobian(records, HebbianConfig(eta))
    assert relative_error(result.jacobian, truth) < 0.02
    assert relative_error(result.w_negative, truth) < 0.02
    assert relative_error(result.w_positive, truth) < 0.02
    # one cycle at the same eta is far from converged: the 5 cycles matter
    one_cycle = learn_twitch_jacobian(records[: 2 * N_MOTORS], HebbianConfig(eta))
    assert relative_error(one_cycle.jacobian, truth) > 0.2


def test_interleaved_matrix_has_fig3_column_order():
    rng = np.random.default_rng(3)
    truth = rng.normal(size=(N_SENSORS, N_MOTORS))
    result = learn_twitch_jacobian(synthetic_twitches(truth, rng, protocol=TwitchProtocol(cycles=1)),
                                   HebbianConfig(0.3), record_history=True)
    full = result.interleaved
    assert full.shape == (N_SENSORS, 2 * N_MOTORS)
    np.testing.assert_array_equal(full[:, 0::2], result.w_negative)
    np.testing.assert_array_equal(full[:, 1::2], result.w_positive)
    assert not np.allclose(result.w_negative, result.w_positive)  # noise differs per direction
    np.testing.assert_array_equal(result.history_positive[-1], result.w_positive)


def test_passive_motion_of_other_servos_is_not_learnt():
    """A compliant servo pushed along by a twitch does not get credit for its sensor response."""
    ramp = np.zeros((10, 2))
    ramp[:, 0] = 0.3
    dragged = ramp[:, ::-1] + np.column_stack([np.full(10, 0.2), np.zeros(10)])  # motor 1 twitches, 0 follows
    records = [TwitchRecord(0, d, d * ramp, d * ramp @ np.array([[2.0, 0.0]]).T) for d in (-1, 1)]
    records += [TwitchRecord(1, d, d * dragged, d * dragged @ np.array([[0.0, -1.0]]).T) for d in (-1, 1)]
    jacobian = learn_twitch_jacobian(records, HebbianConfig(1.0)).jacobian
    assert jacobian[0, 0] == pytest.approx(2.0 * (1 - (1 - 0.09) ** 10))
    assert jacobian[0, 1] == pytest.approx(-1.0 * (1 - (1 - 0.09) ** 10))


def test_vectorized_update_equals_naive_double_loop():
    rng = np.random.default_rng(11)
    eta = 0.05
    learner = HebbianLearner(HebbianConfig(eta), 5, 3, record_history=True)
    w = np.zeros((5, 3))
    for _ in range(20):
        mdot, sdot = rng.normal(size=3), rng.normal(size=5)
        learner.update(mdot, sdot)
        for i in range(5):
            for j in range(3):
                w[i, j] += eta * (mdot[j] * sdot[i] - mdot[j] ** 2 * w[i, j])
    np.testing.assert_allclose(learner.weights, w, atol=1e-12)
    assert learner.history.shape == (20, 5, 3)


def test_one_motor_run_equals_updates_with_the_others_still():
    rng = np.random.default_rng(12)
    column, by_sample = (HebbianLearner(HebbianConfig(0.05), 5, 3, record_history=True) for _ in range(2))
    for motor in (2, 0, 2):
        mdot, sdot = rng.normal(size=7), rng.normal(size=(7, 5))
        column.update_one_motor(motor, mdot, sdot)
        for m_j, s in zip(mdot, sdot):
            one_hot = np.zeros(3)
            one_hot[motor] = m_j
            by_sample.update(one_hot, s)
    np.testing.assert_allclose(column.weights, by_sample.weights, atol=1e-12)
    np.testing.assert_allclose(column.history, by_sample.history, atol=1e-12)
    assert np.all(column.weights[:, 1] == 0.0)  # never twitched: never learnt
    with pytest.raises(DivergentLearningRate):
        column.update_one_motor(1, np.array([0.1, 10.0]), np.ones((2, 5)))
    assert np.all(column.weights[:, 1] == 0.0)  # the whole run refused


def test_eta_for_convergence_leaves_exactly_the_tolerance():
    mdot, slope, samples, cycles, tol = 0.35, 2.5, 25, 5, 0.01
    learner = HebbianLearner(HebbianConfig(eta_for_convergence(mdot**2, samples, cycles, tol)), 1, 1)
    for _ in range(samples * cycles):
        learner.update([mdot], [slope * mdot])
    residual = abs(learner.weights[0, 0] - slope) / slope
    assert residual == pytest.approx(tol, rel=1e-9)


def test_eta_guard_raises_and_leaves_weights_unchanged():
    learner = HebbianLearner(HebbianConfig(2.0), 2, 2)
    learner.update([0.1, 0.0], [1.0, 1.0])
    before = learner.weights
    with pytest.raises(DivergentLearningRate, match="overshoots") as info:
        learner.update([0.0, 1.0], [1.0, 1.0])
    assert info.value.eta_limit == pytest.approx(1.0)
    assert isinstance(info.value, ControllerError)
    np.testing.assert_array_equal(learner.weights, before)


def test_bad_inputs_raise():
    with pytest.raises(ControllerError, match="eta"):
        HebbianConfig(0.0)
    with pytest.raises(ControllerError, match="tolerance"):
        eta_for_convergence(0.1, 25, 5, tolerance=1.0)
    ramp = np.zeros((4, 2))
    ramp[:, 1] = 0.3
    with pytest.raises(ControllerError, match="against"):
        TwitchRecord(1, -1, ramp, np.zeros((4, 3)))
    with pytest.raises(ControllerError, match="both directions") as info:
        learn_twitch_jacobian([TwitchRecord(1, 1, ramp, np.zeros((4, 3)))], HebbianConfig(0.1))
    assert (0, -1) in info.value.value
    with pytest.raises(ControllerError, match="shape"):
        TwitchRecord(1, 1, ramp, np.zeros((5, 3)))


def test_a_direction_no_twitch_moved_is_learned_from_the_other():
    ramp = np.zeros((4, 2))
    ramp[:, 1] = 0.3
    sdot = np.outer(ramp[:, 1], [1.0, -2.0, 0.5])
    records = [TwitchRecord(0, d, d * ramp[:, ::-1], d * sdot) for d in (-1, 1)]
    records.append(TwitchRecord(1, 1, ramp, sdot))  # motor 1 never moved in -
    jac = learn_twitch_jacobian(records, HebbianConfig(0.5), one_way=[(1, -1)])
    np.testing.assert_array_equal(jac.w_negative[:, 1], jac.w_positive[:, 1])
    assert np.all(jac.w_positive[:, 1] * [1.0, -2.0, 0.5] > 0)  # it learned the slope's signs
    np.testing.assert_array_equal(jac.jacobian[:, 1], jac.w_positive[:, 1])
    with pytest.raises(ControllerError, match="either direction") as info:
        learn_twitch_jacobian(records[:2], HebbianConfig(0.5), one_way=[(1, -1), (1, 1)])
    assert info.value.value == [1]
