"""Identifying the AX-12A's model from recordings of one real servo (issue 26, item 2).

A :class:`ServoRecording` is one servo driven to a goal with a compliance setting: the goal,
the position it reported and its present load, sample by sample. :func:`simulate` replays the
goal on a bench of one joint that is modkit's own servo model, and :func:`fit` adjusts the
gearbox's parameters (:class:`ServoParameters`) with ``scipy.optimize.least_squares`` until
the bench follows the recordings; :func:`agreement` says how well it predicts others.

**The bench is the runtime's servo** (``modkit/sim/runtime.py``): one hinge joint with the
catalogue's damping, armature and dry friction (``frictionloss``), driven by two one-sided
position actuators made by the same :func:`modkit.export.mjcf.servo_actuator` as the runtime's,
the compiled one limited to pulling back (force in [-stall, 0]) aimed at goal + m, its twin
to pushing ([0, stall]) aimed at goal - m, with the gain kp and the narrowed dead band m taken
from :func:`modkit.sim.runtime.compliance_gains` itself (kp = stall torque / (slope x
position unit), m = margin - punch / kp). A load-dependent friction, frictionloss +
load_friction x |motor torque| (arXiv 2410.08650 model M3), is updated every control period
from the period before, as ``Simulation.actuate`` does. MuJoCo steps as the runtime does:
``implicitfast``, 2 ms. The bench has no gravity and no link: whatever the horn drove is
lumped into the armature, the joint's effective inertia.

**The present load** the servo reports is not a torque sensor's: the Robotis e-manual
(AX-12A, Present Load) says it is inferred from the servo's internal torque value, in 0.1 %
of the maximum, bit 10 its direction. The recordings show it is the motor's net torque, not its
command: at full speed with a saturated command it reads a quarter of the maximum, as the
back-EMF leaves it. The bench's load is therefore the actuators' torque less the joint's
viscous term, damping x velocity (all of modkit's damping is the back-EMF).

**Alignment.** The recordings do not say when the goal changed, only when the servo began to
move. :func:`step_goal` puts each step of a reconstructed goal at the recorded onset (the first
sample more than ``ONSET_UNITS`` from where the servo rested), and :func:`simulate` moves each
step earlier by the model's own latency from a step to that onset, so that the bench and the
servo start moving together whatever the parameters; the rest of the response is predicted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace

import mujoco
import numpy as np

from modkit.catalogue.part_type import ServoSpec
from modkit.controller.protocol import CONTROL_PERIOD
from modkit.controller.servo import ComplianceSetting
from modkit.errors import ModkitError
from modkit.export.mjcf import servo_actuator
from modkit.sim import runtime
from modkit.sim.runtime import push_actuator

ONSET_UNITS = 2.5  # position units: a move beyond the recorded 1-unit jitter (rounded: 3 units)
TIMESTEP = 0.002  # s, the runtime's physics step
HORN_INERTIA = 1.2e-7  # kg m^2: the catalogue's 2 g horn, a 22 mm disc (negligible beside armature)
BEFORE, AFTER = 0.1, 1.0  # s: the informative window around each goal change
POSITION_SCALE = 1.0  # residual unit of the position: one position unit (0.29 deg)
LOAD_SCALE = 0.01  # residual unit of the load: 1 % of the stall torque (10 AX-12A load units)


@dataclass
class RecordingError(ModkitError):
    """A servo recording that cannot be simulated or fitted: ``recording`` names it, ``problems``
    says each thing wrong with it, with the values at fault."""

    recording: str
    problems: tuple[str, ...]

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        return f"servo recording {self.recording!r}: " + "; ".join(self.problems)


def _frozen_array(values, name: str, problems: list[str]) -> np.ndarray:
    """``values`` as a read-only 1-D float array; what is wrong with it added to ``problems``."""
    try:
        array = np.array(values, dtype=float).reshape(-1) if np.ndim(values) <= 1 else None
    except (TypeError, ValueError):
        array = None
    if array is None:
        problems.append(f"{name} must be a 1-D sequence of numbers (got shape {np.shape(values)})")
        return np.zeros(0)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class ServoRecording:
    """One servo following a goal: ``time`` (s, increasing), ``goal`` and ``position`` (rad about
    the centre, position 512), ``load`` (the servo's present load in N m, signed as the position
    turns; NaN where no valid reading), and the ``compliance`` it ran with."""

    name: str
    time: np.ndarray
    goal: np.ndarray
    position: np.ndarray
    load: np.ndarray
    compliance: ComplianceSetting

    def __post_init__(self) -> None:
        problems: list[str] = []
        arrays = {f: _frozen_array(getattr(self, f), f, problems)
                  for f in ("time", "goal", "position", "load")}
        for f, array in arrays.items():
            object.__setattr__(self, f, array)
        n = len(arrays["time"])
        if n < 2:
            problems.append(f"needs at least 2 samples, has {n}")
        for f in ("goal", "position", "load"):
            if len(arrays[f]) != n:
                problems.append(f"{f} has {len(arrays[f])} samples where time has {n}")
        for f in ("time", "goal", "position"):
            bad = int(np.count_nonzero(~np.isfinite(arrays[f])))
            if bad:
                problems.append(f"{f} has {bad} values that are not finite")
        steps = np.diff(arrays["time"])
        if n >= 2 and not np.all(steps > 0):
            first = int(np.argmax(~(steps > 0))) + 1
            problems.append(f"time must increase: sample {first} is at {float(arrays['time'][first])!r} s, "
                            f"after {float(arrays['time'][first - 1])!r} s")
        if not isinstance(self.compliance, ComplianceSetting):
            problems.append(f"compliance must be a ComplianceSetting (got {self.compliance!r})")
        if problems:
            raise RecordingError(self.name, tuple(problems))

    def goal_changes(self) -> np.ndarray:
        """The indices of the samples where the goal takes a new value."""
        return np.flatnonzero(np.diff(self.goal) != 0) + 1

    def window(self, before: float = BEFORE, after: float = AFTER) -> np.ndarray:
        """Which samples lie from ``before`` s before a goal change to ``after`` s after it: the
        informative part of a step recording (elsewhere the servo rests)."""
        inside = np.zeros(len(self.time), dtype=bool)
        for i in self.goal_changes():
            t = self.time[i]
            inside |= (self.time >= t - before) & (self.time <= t + after)
        return inside

    def load_readings(self) -> np.ndarray:
        """The indices at which a new load reading arrived (the servo's load is read far less
        often than its position and held between reads): where the held value changes, and the
        first sample; invalid (NaN) readings left out."""
        load = self.load
        same = (load[1:] == load[:-1]) | (np.isnan(load[1:]) & np.isnan(load[:-1]))
        starts = np.flatnonzero(np.r_[True, ~same])
        return starts[np.isfinite(load[starts])]


@dataclass(frozen=True)
class ServoParameters:
    """The gearbox's parameters of modkit's servo model: ``armature`` (effective inertia at the
    joint, kg m^2), ``damping`` (viscous, the back-EMF, N m s/rad), ``frictionloss`` (dry
    friction, N m), ``load_friction`` (dry friction per N m of motor torque, arXiv 2410.08650
    M3) and ``bias_torque`` (a constant torque on the horn, N m, + as the position increases: not
    in modkit's model, to see whether the recordings need one)."""

    armature: float
    damping: float
    frictionloss: float
    load_friction: float = 0.0
    bias_torque: float = 0.0

    def __post_init__(self) -> None:
        bad = [f"{f.name} = {getattr(self, f.name)!r}" for f in fields(self)
               if not math.isfinite(getattr(self, f.name))
               or (f.name != "bias_torque" and getattr(self, f.name) < 0)]
        if bad or self.armature <= 0:
            raise ModkitError("servo parameters must be finite, the armature positive and the "
                              f"others not negative: {', '.join(bad) or f'armature = {self.armature!r}'}")

    @classmethod
    def from_catalogue(cls, servo: ServoSpec) -> ServoParameters:
        """The catalogue's values of ``servo`` (``parts/ax12a.yaml`` for the AX-12A)."""
        return cls(armature=servo.armature.value, damping=servo.damping.value,
                   frictionloss=servo.frictionloss.value, load_friction=servo.load_friction.value)


@dataclass(frozen=True)
class ServoResponse:
    """What the bench did at a recording's sample times: ``position`` (rad), ``command`` (the
    actuators' torque, N m) and ``load`` (the present load: command less the back-EMF, N m)."""

    time: np.ndarray
    position: np.ndarray
    command: np.ndarray
    load: np.ndarray


def compliance_gains(servo: ServoSpec, compliance: ComplianceSetting) -> tuple[float, float]:
    """The gain kp (N m/rad) and dead-band half-width m (rad) of the runtime's two actuators for
    ``compliance``: the runtime's own :func:`modkit.sim.runtime.compliance_gains`."""
    kp, band = runtime.compliance_gains([servo.stall_torque.value], [servo.resolution.value], (compliance,))
    return float(kp[0]), float(band[0])


def bench_model(servo: ServoSpec, parameters: ServoParameters, timestep: float = TIMESTEP) -> mujoco.MjModel:
    """One AX-12A on a bench: a hinge with the gearbox's ``parameters`` and the runtime's two
    one-sided actuators (``pull`` limited to [-stall, 0], ``push`` to [0, stall]); no gravity."""
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, 0.0]
    horn = spec.worldbody.add_body(name="horn", mass=0.002, inertia=[HORN_INERTIA] * 3)
    horn.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0)
    joint = horn.add_joint(name="servo", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    joint.armature = parameters.armature
    joint.damping = [parameters.damping, 0.0, 0.0]  # MuJoCo 4: the linear term first (as mjcf.py)
    joint.frictionloss = parameters.frictionloss
    stall = servo.stall_torque.value
    for name, forcerange in (("servo", [-stall, 0.0]), (push_actuator("servo"), [0.0, stall])):
        servo_actuator(spec, "servo", servo, name, forcerange).ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    return spec.compile()


def _goal_events(recording: ServoRecording, lead: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(times, goals) at which the bench's goal changes: the recording's first goal at its start
    and each change, moved ``lead`` s earlier."""
    changes = recording.goal_changes()
    times = np.r_[recording.time[0], recording.time[changes] - lead]
    return times, np.r_[recording.goal[0], recording.goal[changes]]


def _run(model: mujoco.MjModel, servo: ServoSpec, parameters: ServoParameters, compliance: ComplianceSetting,
         start: float, events: tuple[np.ndarray, np.ndarray], duration: float) -> tuple[np.ndarray, ...]:
    """Step the bench from rest at ``start`` (rad) for ``duration`` s, the goal following
    ``events`` (times from the run's start, goals); (time, position, velocity, command) at
    every physics step, the initial state first."""
    data = mujoco.MjData(model)
    data.qpos[0] = start
    kp, band = compliance_gains(servo, compliance)
    model.actuator_gainprm[:, 0] = kp
    model.actuator_biasprm[:, 1] = -kp
    n = int(math.ceil(duration / model.opt.timestep))
    out = np.empty((n + 1, 4))
    out[0] = 0.0, start, 0.0, 0.0
    times, goals = events
    per_period = max(1, round(CONTROL_PERIOD / model.opt.timestep))
    event, friction = 0, parameters.frictionloss
    for k in range(n):
        while event < len(times) and times[event] <= data.time + 1e-12:
            data.ctrl[0], data.ctrl[1] = goals[event] + band, goals[event] - band
            event += 1
        if parameters.load_friction and k % per_period == 0:  # Simulation.actuate, eq. M3
            friction = parameters.frictionloss + parameters.load_friction * abs(data.actuator_force.sum())
            model.dof_frictionloss[0] = friction
        data.qfrc_applied[0] = parameters.bias_torque
        mujoco.mj_step(model, data)
        out[k + 1] = data.time, data.qpos[0], data.qvel[0], data.actuator_force.sum()
    return tuple(out.T)


def onset_latency(servo: ServoSpec, parameters: ServoParameters, compliance: ComplianceSetting,
                  start: float, goal: float, timestep: float = TIMESTEP, limit: float = 0.5) -> float:
    """Seconds from a goal step (``start`` to ``goal``, rad, from rest) until the bench has moved
    ``ONSET_UNITS`` towards the goal (interpolated between physics steps); ``limit`` if it never
    does within ``limit`` s (a step the compliance absorbs)."""
    model = bench_model(servo, parameters, timestep)
    t, q, _, _ = _run(model, servo, parameters, compliance, start, (np.zeros(1), np.array([goal])), limit)
    moved = (q - start) * math.copysign(1.0, goal - start) - ONSET_UNITS * servo.resolution.value
    past = np.flatnonzero(moved > 0)
    if len(past) == 0 or past[0] == 0:
        return limit if len(past) == 0 else 0.0
    i = past[0]
    return float(t[i - 1] + (t[i] - t[i - 1]) * -moved[i - 1] / (moved[i] - moved[i - 1]))


def simulate(recording: ServoRecording, parameters: ServoParameters, servo: ServoSpec,
             timestep: float = TIMESTEP, lead: bool = True) -> ServoResponse:
    """The bench driven by the recording's goal from rest at its first position, with its
    compliance; each goal step moved earlier by the model's onset latency when ``lead`` (the
    recording's steps sit at its onsets, :func:`step_goal`). Sampled at the recording's times."""
    changes = recording.goal_changes()
    before = recording.position[np.maximum(changes - 1, 0)]
    latency = np.array([onset_latency(servo, parameters, recording.compliance, s, g, timestep)
                        for s, g in zip(before, recording.goal[changes])]) if lead else np.zeros(len(changes))
    times, goals = _goal_events(recording, latency)
    first = times.min()  # a lead may move a step before the first sample
    model = bench_model(servo, parameters, timestep)
    t, q, v, command = _run(model, servo, parameters, recording.compliance, recording.position[0],
                            (times - first, goals), recording.time[-1] - first)
    t = t + first
    sample = np.interp(recording.time, t, q), np.interp(recording.time, t, command)
    velocity = np.interp(recording.time, t, v)
    return ServoResponse(recording.time, sample[0], sample[1], sample[1] - parameters.damping * velocity)


def step_goal(time: np.ndarray, position: np.ndarray, levels: Sequence[float], resolution: float,
              name: str = "recording", rest: float = 0.2, hold: int = 20) -> np.ndarray:
    """A goal of steps through ``levels`` (rad) reconstructed from a recorded ``position`` (rad):
    the first level from the start, each next one from the onset of the move towards it, the
    first sample after the previous onset (+ 1 s) more than ``ONSET_UNITS`` x ``resolution`` from
    where the servo rested (the median over ``rest`` s, during which it must rest: the first of
    them from the start, each next one from 1 s after the previous onset) and staying so for
    ``hold`` samples.
    Raise RecordingError if the servo never moved towards a level."""
    time, position = np.asarray(time, dtype=float), np.asarray(position, dtype=float)
    goal = np.full(len(time), float(levels[0]))
    search = 0
    for level in levels[1:]:
        resting = position[search:][time[search:] <= time[search] + rest]
        moved = (position - float(np.median(resting))) * math.copysign(1.0, level - float(np.median(resting)))
        beyond = moved > ONSET_UNITS * resolution
        runs = np.convolve(beyond.astype(int), np.ones(hold, dtype=int), mode="full")[hold - 1:]
        candidates = np.flatnonzero((runs == hold) & (np.arange(len(time)) >= search))
        if len(candidates) == 0:
            raise RecordingError(name, (f"the servo never moved towards {level:.4f} rad after t = "
                                        f"{time[search]:.3f} s (from rest at {np.median(resting):.4f} rad)",))
        onset = int(candidates[0])
        goal[onset:] = level
        search = int(np.searchsorted(time, time[onset] + 1.0))
    return goal


@dataclass(frozen=True)
class Agreement:
    """How well the bench predicts a recording, over its informative window
    (:meth:`ServoRecording.window`): position RMS error (deg), the correlation of the recorded
    and simulated load at the recording's load readings, and the RMS of their difference (N m)."""

    recording: str
    compliance: ComplianceSetting
    position_rms: float
    load_correlation: float
    load_rms: float
    readings: int


def agreement(recording: ServoRecording, response: ServoResponse) -> Agreement:
    """Compare a recording and the bench's ``response`` to it (:class:`Agreement`)."""
    window = recording.window()
    error = np.degrees(response.position[window] - recording.position[window])
    readings = recording.load_readings()
    readings = readings[window[readings]]
    recorded, simulated = recording.load[readings], response.load[readings]
    spread = len(readings) > 2 and np.std(recorded) > 0 and np.std(simulated) > 0
    correlation = float(np.corrcoef(recorded, simulated)[0, 1]) if spread else float("nan")
    return Agreement(recording.name, recording.compliance, float(np.sqrt(np.mean(error ** 2))), correlation,
                     float(np.sqrt(np.mean((simulated - recorded) ** 2))) if len(readings) else float("nan"),
                     len(readings))


# How each fitted parameter is searched: (transform, lower, upper) in the fit's variable; log for
# the positive ones, so that the search is relative; the bounds are wide (estimates).
_SEARCH = {"armature": ("log", 1e-4, 0.2), "damping": ("log", 0.01, 2.0), "frictionloss": ("log", 1e-3, 1.0),
           "load_friction": ("linear", 0.0, 1.0), "bias_torque": ("linear", -0.5, 0.5)}
FREE = ("armature", "damping", "frictionloss")


@dataclass(frozen=True)
class ServoFit:
    """The parameters fitted to ``recordings`` (their names), which of them were ``free``, the
    final cost (half the sum of the squared, scaled residuals), the number of evaluations and
    whether the optimiser converged, with its message."""

    parameters: ServoParameters
    free: tuple[str, ...]
    recordings: tuple[str, ...]
    cost: float
    evaluations: int
    converged: bool
    message: str


def residuals(recordings: Sequence[ServoRecording], parameters: ServoParameters, servo: ServoSpec,
              timestep: float = TIMESTEP, load_weight: float = 1.0, stride: int = 4) -> np.ndarray:
    """The fit's residuals: per recording, the position error in its window (every ``stride``-th
    sample, in position units) and the load error at its readings there (in 1 % of the stall
    torque, x ``load_weight``), each divided by the root of its count, so that every recording
    and both channels weigh alike."""
    parts = []
    for recording in recordings:
        response = simulate(recording, parameters, servo, timestep)
        window = recording.window()
        samples = np.flatnonzero(window)[::stride]
        position = ((response.position[samples] - recording.position[samples])
                    / (POSITION_SCALE * servo.resolution.value))
        parts.append(position / math.sqrt(max(len(samples), 1)))
        readings = recording.load_readings()
        readings = readings[window[readings]]
        if load_weight and len(readings):
            load = ((response.load[readings] - recording.load[readings])
                    / (LOAD_SCALE * servo.stall_torque.value))
            parts.append(load_weight * load / math.sqrt(len(readings)))
    return np.concatenate(parts)


def _to_search(name: str, value: float) -> float:
    transform, _, _ = _SEARCH[name]
    return math.log(value) if transform == "log" else value


def _from_search(name: str, x: float) -> float:
    transform, _, _ = _SEARCH[name]
    return math.exp(x) if transform == "log" else x


def fit(recordings: Sequence[ServoRecording], servo: ServoSpec, initial: ServoParameters,
        free: Sequence[str] = FREE, timestep: float = TIMESTEP, load_weight: float = 1.0,
        stride: int = 4) -> ServoFit:
    """The ``free`` parameters (names of :class:`ServoParameters` fields) that make the bench
    follow ``recordings`` best (:func:`residuals`, ``scipy.optimize.least_squares``, trust region
    within the bounds of ``_SEARCH``), the others kept at ``initial``'s."""
    unknown = [f for f in free if f not in _SEARCH]
    if unknown or not free:
        raise ModkitError(f"cannot fit {unknown or 'nothing'}: the free parameters are some of "
                          f"{sorted(_SEARCH)}")
    if not recordings:
        raise ModkitError("a fit needs at least one servo recording")
    low = [_to_search(f, _SEARCH[f][1]) for f in free]
    high = [_to_search(f, _SEARCH[f][2]) for f in free]
    start = np.clip([_to_search(f, getattr(initial, f)) for f in free], low, high)

    def at(x: np.ndarray) -> ServoParameters:
        return replace(initial, **{f: _from_search(f, float(v)) for f, v in zip(free, x)})

    from scipy.optimize import least_squares  # scipy comes with trimesh's extras, not a dependency

    result = least_squares(lambda x: residuals(recordings, at(x), servo, timestep, load_weight, stride),
                           start, bounds=(low, high), diff_step=1e-3, x_scale="jac", max_nfev=200)
    return ServoFit(at(result.x), tuple(free), tuple(r.name for r in recordings), float(result.cost),
                    int(result.nfev), bool(result.success), str(result.message))
