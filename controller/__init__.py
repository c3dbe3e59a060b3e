"""Learn-to-walk controller: twitching + Hebbian learning of a Jacobian, and generalised Tegotae.

Pure numpy, no simulator: it takes sensor arrays and returns motor targets, so the same code
can drive a simulated robot or real servos. Equation numbers refer to the source paper
("Emergent adaptive gait generation through Hebbian sensor-motor maps by morphological probing").
Units: radians, seconds, newtons.
"""

from .body import BODY_AMPLITUDE, BodyDrive, body_coupling
from .errors import ControllerError, DivergentLearningRate, ShapeError
from .filters import MovingAverage, cumulative_integral, derivative, moving_average
from .gait import (
    GAIT_NAMES,
    Circle,
    Gait,
    GaitMatch,
    classify_gait,
    closest_named_gait,
    convergence_time,
    duty_factors,
    fit_circle,
    gait_name,
    label_order,
    limb_location,
    limb_pairs,
    named_gaits,
    path_curvature_radius,
    phase_differences,
    side_labels,
    speed_along,
    stance_mask,
)
from .hebbian import (
    HebbianConfig,
    HebbianLearner,
    TwitchJacobian,
    TwitchRecord,
    eta_for_convergence,
    learn_twitch_jacobian,
)
from .phase import circular_mean, wrap_difference, wrap_phase
from .tegotae import (
    BIPOD,
    TRIPOD,
    TROT,
    FixedGait,
    LimbAssignment,
    LimbDrive,
    MotorMap,
    TegotaeCoefficients,
    TegotaeConfig,
    TegotaeOscillators,
    bipod_offsets,
    gait_offsets,
    limb_assignment,
    limb_targets,
    motor_targets,
    sigma_from_k,
    simple_tegotae,
    tegotae_coefficients,
    tripod_offsets,
    trot_offsets,
)
from .twitch import SensorLayout, TwitchProtocol, twitch_rates

__all__ = [
    "BODY_AMPLITUDE",
    "BodyDrive",
    "body_coupling",
    "BIPOD", "GAIT_NAMES", "TRIPOD", "TROT",
    "Circle", "ControllerError", "DivergentLearningRate", "FixedGait", "Gait", "GaitMatch", "HebbianConfig",
    "HebbianLearner", "LimbAssignment", "LimbDrive", "MotorMap", "MovingAverage", "SensorLayout",
    "ShapeError", "TegotaeCoefficients", "TegotaeConfig", "TegotaeOscillators", "TwitchJacobian",
    "TwitchProtocol", "TwitchRecord",
    "bipod_offsets", "circular_mean", "classify_gait", "closest_named_gait", "convergence_time",
    "cumulative_integral", "derivative", "duty_factors", "eta_for_convergence", "fit_circle",
    "gait_name", "gait_offsets", "label_order", "learn_twitch_jacobian", "limb_assignment",
    "limb_location", "limb_pairs", "limb_targets", "motor_targets", "moving_average", "named_gaits",
    "path_curvature_radius", "phase_differences", "side_labels", "sigma_from_k", "simple_tegotae",
    "speed_along", "stance_mask", "tegotae_coefficients", "tripod_offsets", "trot_offsets",
    "twitch_rates", "wrap_difference", "wrap_phase",
]
