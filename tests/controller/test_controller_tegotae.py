"""Eqs. (3)-(5), (7), (8) and the sigma rule of section IV."""

import math

import numpy as np
import pytest

from modkit.controller import (
    BIPOD,
    ControllerError,
    FixedGait,
    LimbDrive,
    MotorMap,
    SensorLayout,
    ShapeError,
    TegotaeConfig,
    bipod_offsets,
    classify_gait,
    limb_assignment,
    limb_targets,
    motor_targets,
    sigma_from_k,
    simple_tegotae,
    tegotae_coefficients,
    tripod_offsets,
    trot_offsets,
    wrap_difference,
    wrap_phase,
)
from modkit.controller.errors import finite
from modkit.runs.robot_learning import FIG3, FIG4A, LOAD

# The paper's tables as modkit keeps them (a check only, for the runs layer): Fig. 3's load-cell
# rows, columns M1-, M1+, ..., M8-, M8+, and Fig. 4a
FIG3_LOAD_ROWS = FIG3[LOAD]


def test_limb_assignment_on_the_paper_quadruped():
    """Eq. (7) on the averaged Fig. 3 reproduces Fig. 4a's assignment and its consistent entries.

    M2 and M4 are left out of the value check: their two directions disagree in sign in
    Fig. 3, and Fig. 4a does not follow from their average; Fig. 4a's LC2/M7 entry (12)
    contradicts Fig. 3 (which gives about 42).
    """
    jacobian = 0.5 * (FIG3_LOAD_ROWS[:, 0::2] + FIG3_LOAD_ROWS[:, 1::2])
    result = limb_assignment(jacobian, SensorLayout(4).load_cell_rows)
    assert result.impact[0, 0] == pytest.approx(math.sqrt(16**2 + 19.5**2 + 35**2))  # the paper's example: 43
    assert (result.load_cell_of_motor == tuple(int(c) for c in np.argmax(FIG4A, axis=0))
            == (2, 2, 1, 1, 0, 0, 3, 3))
    consistent = [0, 2, 4, 5, 7]
    np.testing.assert_allclose(result.impact[:, consistent], FIG4A[:, consistent], atol=1.5)


def test_limb_assignment_on_a_constructed_jacobian():
    rng = np.random.default_rng(5)
    jacobian = rng.uniform(-1, 1, size=(12, 6))
    owner = [2, 0, 3, 1, 0, 2]
    for motor, cell in enumerate(owner):
        jacobian[3 * cell:3 * cell + 3, motor] = [3.0, -4.0, 12.0]  # |w| = 13 on its own load cell
    result = limb_assignment(jacobian, SensorLayout(4).load_cell_rows)
    assert result.load_cell_of_motor == tuple(owner)
    assert result.impact[2, 0] == pytest.approx(13.0)
    with pytest.raises(ControllerError, match="outside"):
        limb_assignment(jacobian, [(10, 11, 12)])


def test_tegotae_coefficients_hand_computed():
    # effect[j][i] = w[LCz(j), m_lift(i)]; own effects -4 (limb 0), +3 (limb 1), -8 (limb 2)
    effect = np.array([[-4.0, 1.0, 0.5], [2.0, 3.0, -1.0], [0.0, -2.0, -8.0]])
    lc_z_rows, lift = (2, 5, 8), (0, 2, 4)
    jacobian = np.full((9, 6), 99.0)  # every other entry must be ignored
    jacobian[np.ix_(lc_z_rows, lift)] = effect
    # k_ij = -sign(effect[i][i]) * effect[j][i]:
    # row 0: factor +1 -> (-4, 2, 0); row 1: factor -1 -> (-1, -3, 2); row 2: factor +1 -> (0.5, -1, -8)
    expected = np.array([[-4.0, 2.0, 0.0], [-1.0, -3.0, 2.0], [0.5, -1.0, -8.0]])
    result = tegotae_coefficients(jacobian, lc_z_rows, lift)
    np.testing.assert_array_equal(result.raw, expected)
    np.testing.assert_array_equal(result.normalized, expected / 8.0)


def test_normalized_coefficients_lie_in_unit_range_with_negative_diagonal():
    rng = np.random.default_rng(8)
    for _ in range(50):
        n = int(rng.integers(2, 7))
        jacobian = rng.normal(size=(3 * n + 6, 2 * n)) * rng.uniform(0.1, 100)
        k = tegotae_coefficients(jacobian, SensorLayout(n).load_cell_z_rows, range(0, 2 * n, 2)).normalized
        assert np.abs(k).max() == pytest.approx(1.0)
        assert np.all(np.diag(k) < 0.0)
        # flipping the load cells' z sign convention leaves K unchanged
        flipped = jacobian.copy()
        flipped[SensorLayout(n).load_cell_z_rows, :] *= -1
        np.testing.assert_allclose(
            tegotae_coefficients(flipped, SensorLayout(n).load_cell_z_rows, range(0, 2 * n, 2)).normalized, k)


def test_zero_own_effect_raises():
    jacobian = np.ones((6, 2))
    jacobian[5, 1] = 0.0
    with pytest.raises(ControllerError, match="own limb"):
        tegotae_coefficients(jacobian, (2, 5), (0, 1))


def test_sigma_formula():
    k = np.array([[-1.0, 0.3], [0.2, -0.5]])
    sigma = sigma_from_k(k, math.pi, robot_weight=12.0)
    assert sigma * abs(np.trace(k)) / 2 * 12.0 == pytest.approx(math.pi / 2)
    assert sigma_from_k(simple_tegotae(4), math.pi, 12.0) == pytest.approx(math.pi / 24.0)
    with pytest.raises(ControllerError, match="zero trace"):
        sigma_from_k([[0.0, 1.0], [1.0, 0.0]], math.pi, 12.0)


def test_uncoupled_oscillators_advance_at_exactly_omega():
    rng = np.random.default_rng(1)
    start = rng.uniform(0, 2 * math.pi, 4)
    oscillators = TegotaeConfig(K=np.zeros((4, 4)), sigma=1.0).make_instance(start)
    steps = 20_000
    for _ in range(steps):
        phases = oscillators.step(rng.uniform(0, 20, 4))
    expected = wrap_phase(start + math.pi * steps * 0.02)
    assert np.max(np.abs(wrap_difference(phases - expected))) < 1e-9
    assert oscillators.time == pytest.approx(steps * 0.02)


def test_one_euler_step_of_eq3():
    k = [[-1.0, 0.5], [0.25, -1.0]]
    oscillators = TegotaeConfig(K=k, sigma=0.1, dt=0.02).make_instance([0.3, 2.0])
    forces = np.array([4.0, 8.0])
    feedback = np.array([-4.0 + 4.0, 1.0 - 8.0])  # K @ N
    expected = np.array([0.3, 2.0]) + 0.02 * (math.pi + 0.1 * feedback * np.cos([0.3, 2.0]))
    np.testing.assert_allclose(oscillators.step(forces), expected)


def test_simple_tegotae_slows_a_loaded_limb_at_lift_off():
    oscillators = TegotaeConfig(K=simple_tegotae(2), sigma=0.1).make_instance()
    phases = oscillators.step([10.0, 0.0])
    assert phases[0] == pytest.approx(0.02 * (math.pi - 1.0))
    assert phases[1] == pytest.approx(0.02 * math.pi)


def test_phases_stay_wrapped_under_large_forces():
    rng = np.random.default_rng(42)
    for _ in range(20):
        n = int(rng.integers(1, 7))
        config = TegotaeConfig(K=rng.uniform(-1, 1, (n, n)), sigma=float(rng.uniform(0, 5)))
        oscillators = config.make_instance(rng.uniform(-10, 10, n))
        for _ in range(200):
            phases = oscillators.step(rng.uniform(-1e4, 1e4, n))
            assert np.all((phases >= 0.0) & (phases < 2 * math.pi))
    assert wrap_phase(-1e-20) == 0.0  # np.mod alone returns 2 pi here


def test_shape_validation():
    with pytest.raises(ControllerError, match="non-empty matrix"):
        TegotaeConfig(K=np.zeros((2, 0)), sigma=1.0)
    wide = TegotaeConfig(K=np.zeros((2, 3)), sigma=1.0)  # limbs x load cells: a third cell
    assert (wide.n_limbs, wide.n_cells) == (2, 3)
    with pytest.raises(ShapeError):
        wide.make_instance().step([1.0, 2.0])  # one force per cell, not per limb
    oscillators = TegotaeConfig(K=np.eye(3), sigma=1.0).make_instance()
    with pytest.raises(ShapeError) as info:
        oscillators.step([1.0, 2.0])
    assert info.value.expected_shape == (3,)
    with pytest.raises(ShapeError):
        TegotaeConfig(K=np.eye(3), sigma=1.0).make_instance([0.0])


def test_limb_targets_switch_to_stance_amplitude():
    config = TegotaeConfig(K=np.eye(4), sigma=0.0)
    swing, lift = limb_targets([0.0, math.pi / 2, math.pi, 3 * math.pi / 2], config)
    np.testing.assert_allclose(swing, [math.radians(20), 0.0, -math.radians(20), 0.0], atol=1e-12)
    np.testing.assert_allclose(lift, [0.0, math.radians(20), 0.0, -math.radians(4)], atol=1e-12)


def test_motor_targets_apply_signs_and_hold_idle_servos():
    config = TegotaeConfig(K=np.eye(2), sigma=0.0)
    motor_map = MotorMap.from_labels({"R1": LimbDrive(0, 1),
                                      "L1": LimbDrive(3, 2, lift_sign=-1, swing_sign=-1)},
                                     n_motors=5)
    targets = motor_targets([math.pi / 2, math.pi / 2], config, motor_map)
    np.testing.assert_allclose(targets, [math.radians(20), 0.0, 0.0, -math.radians(20), 0.0], atol=1e-12)
    assert motor_map.lift_motors == (0, 3) and motor_map.labels == ("R1", "L1")
    with pytest.raises(ControllerError, match="one role"):
        MotorMap((LimbDrive(0, 1), LimbDrive(1, 2)), n_motors=3)


def test_fixed_gaits():
    quadruped = ["R2", "R1", "L1", "L2"]
    gait = FixedGait(trot_offsets(quadruped), omega=math.pi, dt=0.02)
    for _ in range(37):
        phases = gait.step([0.0] * 4)
    np.testing.assert_allclose(wrap_difference(phases - trot_offsets(quadruped) - math.pi * 37 * 0.02), 0.0,
                               atol=1e-12)
    assert classify_gait(phases, quadruped).notation == "(R1L2)(R2L1)"
    hexapod = ["R3", "R2", "R1", "L1", "L2", "L3"]
    assert classify_gait(tripod_offsets(hexapod), hexapod).notation == "(R1R3L2)(R2L1L3)"
    bipod = classify_gait(bipod_offsets(hexapod), hexapod)
    assert bipod.groups == BIPOD
    np.testing.assert_allclose(bipod.lags, [2 * math.pi / 3] * 2)
    with pytest.raises(ControllerError, match="exactly once"):
        trot_offsets(["R1", "R2", "L1"])


def test_the_per_tick_finite_check_finds_nan_and_infinity_and_accepts_huge_finite_forces():
    config = TegotaeConfig(K=-np.eye(2), sigma=0.1)
    oscillators = config.make_instance()
    oscillators.step([1e300, 1e300])
    with np.errstate(over="ignore"):  # their sum overflows; the entries are finite
        assert finite(np.array([1.5e308, 1.5e308])) and not finite(np.array([1.5e308, np.inf]))
    for bad in ([np.nan, 0.0], [0.0, np.inf], [-np.inf, 1.0]):
        with pytest.raises(ControllerError, match="NaN or infinite"):
            oscillators.step(bad)


def test_motor_targets_set_every_limb_at_once_as_one_at_a_time():
    config = TegotaeConfig(K=-np.eye(3), sigma=0.1)
    motor_map = MotorMap((LimbDrive(0, 5, 1, -1), LimbDrive(3, 1, -1, 1), LimbDrive(2, 4, -1, -1)), 7)
    phases = np.array([0.3, 2.0, 4.5])
    swing, lift = limb_targets(phases, config)
    expected = np.zeros(7)
    for limb, s, l in zip(motor_map.limbs, swing, lift):
        expected[limb.lift_motor], expected[limb.swing_motor] = limb.lift_sign * l, limb.swing_sign * s
    assert np.array_equal(motor_targets(phases, config, motor_map), expected)


def test_eq8_with_two_cells_a_limb_and_one_in_the_body():
    # cells: limb 0's foot cell, limb 1's foot cell, limb 0's thigh cell (upside down), a body cell
    z_rows = [2, 5, 8, 11]
    w = np.zeros((12, 2))
    w[2, 0], w[8, 0] = -3.0, 2.0  # lift 0 unloads its foot cell; the upside-down thigh cell reads -2
    w[5, 0], w[11, 0] = 1.5, 0.5
    w[5, 1], w[2, 1], w[8, 1] = -4.0, 1.0, -1.0
    c = tegotae_coefficients(w, z_rows, [0, 1], own_cells=[(0, 2), (1,)], up_signs=[1, 1, -1, 1])
    # the thigh cell's normal force falls with the foot's (u_c w = -2): both own entries negative
    np.testing.assert_allclose(c.raw, [[-3.0, 1.5, -2.0, 0.5], [1.0, -4.0, 1.0, 0.0]])
    assert np.abs(c.normalized).max() == 1.0
    # without the up sign the thigh cell would seem to load as the foot unloads
    wrong = tegotae_coefficients(w, z_rows, [0, 1], own_cells=[(0, 2), (1,)])
    assert wrong.raw[0, 2] > 0
    # sigma: the trace is every limb's own cells: -3 - 2 for limb 0, -4 for limb 1
    assert sigma_from_k(c.raw, 2.0, 10.0, [(0, 2), (1,)]) == pytest.approx(2.0 * 2 / (2 * 9.0 * 10.0))
    with pytest.raises(ControllerError, match="a load cell of its own"):
        tegotae_coefficients(w, z_rows, [0, 1], own_cells=[(0, 2), ()])


def test_controller_errors_survive_pickling_as_a_worker_process_sends_them():
    import pickle

    from modkit.controller.errors import DivergentLearningRate

    for error in (ControllerError("K", "is wrong", value=(2, 3), expected="square"),
                  ShapeError("forces", (2,), (3, None)), DivergentLearningRate(2.0, 1.5)):
        again = pickle.loads(pickle.dumps(error))
        assert type(again) is type(error) and str(again) == str(error)
        assert again.quantity == error.quantity and again.value == error.value
