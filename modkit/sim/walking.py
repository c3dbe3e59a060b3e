"""Walking a compiled robot with the Tegotae controller, and measuring what emerged.

The controller (``controller/``) sees only sensor frames; the runtime also
records ground truth the controller never sees: the body's position and
heading, for speed and straightness. Gait analysis (convergence time, gait
groups in the paper's notation, speed, radius of curvature) is done on the
recorded phases and path after the walk.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from modkit import controller
from modkit.controller import tegotae
from modkit.controller.body import BodyDrive
from modkit.controller.errors import checked_array
from modkit.controller.tegotae import FixedGait, LimbDrive, MotorMap, TegotaeConfig, TegotaeOscillators
from modkit.controller.walker import TegotaeWalker
from modkit.export.compiler import CompiledRobot
from modkit.io.options import WALK_SECONDS
from modkit.progress import Progress
from modkit.sim.events import EventSchedule
from modkit.sim.runtime import RuntimeSettings, Simulation, SimulationError, require_ready
from modkit.sim.watching import Watcher


@dataclass(frozen=True)
class WalkSettings:
    """One walk's settings: its duration (s), the descending drive omega (rad/s), the
    amplitudes (rad) of eq. (4)-(5) and in stance, the tolerances (rad) and hold (cycles)
    that judge convergence and gait groups, and the seed."""

    duration: float = WALK_SECONDS  # s
    omega: float = tegotae.OMEGA  # rad/s, descending drive
    swing_amplitude: float = tegotae.SWING_AMPLITUDE  # a, eq. (4)
    lift_amplitude: float = tegotae.LIFT_AMPLITUDE  # b, eq. (5)
    stance_lift_amplitude: float = tegotae.STANCE_LIFT_AMPLITUDE  # a', section IV
    convergence_tolerance: float = 0.3  # rad
    convergence_hold_cycles: int = 3
    gait_tolerance: float = 0.5  # rad: limbs all closer in phase than this to each other form a group
    seed: int = 0


@dataclass(frozen=True, eq=False)
class WalkRecord:
    """What a walk recorded each control tick: the limb phases and load-cell normal forces
    (N), and ground truth the controller never sees (body position, heading, tilt); why
    and when it stopped early if it did."""

    design: str
    mode: str  # "learned", "simple", "file", "fixed"
    limbs: tuple[str, ...]
    k: np.ndarray | None
    sigma: float
    initial_phases: np.ndarray
    times: np.ndarray  # (T,)
    phases: np.ndarray  # (T, n_limbs)
    normal_forces: np.ndarray  # (T, n_limbs): each limb's own load cell (the one nearest its foot)
    body: np.ndarray  # (T, 3) ground truth
    heading: np.ndarray  # (T,) yaw, rad
    forward: np.ndarray
    settings: WalkSettings
    failure: str | None = None  # why the simulation stopped early
    wall_time: float = 0.0
    qpos: np.ndarray | None = field(default=None, repr=False)  # for the video
    events: tuple = ()
    tilt: np.ndarray | None = None  # (T,) the body's tilt from upright, rad (ground truth)
    failure_time: float | None = None  # s, when the simulation stopped early
    cell_forces: np.ndarray | None = None  # (T, n_cells) every cell, where a robot has more than its limbs'
    body_coupling: np.ndarray | None = None  # the body servos' coupling, where they were driven
    ring: bool = False  # the limbs stand round the body as a ring (LimbMap.ring): ring gait names
    servo_work: np.ndarray | None = None  # (T,) J: the servos' work since the start, where measured
    weight: float = 0.0  # N, the robot's (for the cost of transport)

    @property
    def cycle(self) -> float:
        """One period of the descending drive, 2 pi / omega (s)."""
        return 2 * math.pi / self.settings.omega


@dataclass(frozen=True)
class WalkSummary:
    """What emerged from a walk or part of it: the gait in the paper's notation and its groups,
    convergence time (s, None if never), forward speed (m/s), radius of curvature (m, inf when
    straight), distance (m), duty factors, when the measuring began (s), relative phases (rad),
    and how the body moved against its own axes as it turned: sideways speed (m/s, positive to
    its left) and yaw rate (degrees/s, counter-clockwise positive); :attr:`crab_angle` follows.
    ``heading_change`` is how far the body turned over the whole walk or part (degrees,
    counter-clockwise positive), before convergence too: a walk that turns while its phases
    settle and walks straight once they lock has not walked straight."""

    gait: str
    groups: tuple[tuple[str, ...], ...]
    convergence_time: float | None
    speed: float  # m/s along the body's forward axis as it turns, after convergence (or the last half)
    radius_of_curvature: float  # m
    distance: float
    duty_factors: dict
    measured_from: float  # s
    relative_phases: dict  # limb -> final phase minus the first limb's, rad in [0, 2 pi)
    sideways_speed: float = 0.0  # m/s along the body's left axis as it turns, where speed is measured
    yaw_rate: float = 0.0  # degrees/s, where speed is measured
    heading_change: float = 0.0  # degrees turned from the part's first sample to its last
    ring: bool = False  # the walk's limbs stand round the body as a ring (WalkRecord.ring)
    cost_of_transport: float | None = None  # where the walk measured the servos' work (_cost_of_transport)

    @property
    def crab_angle(self) -> float:
        """The direction of travel in the body's frame, degrees from its forward axis
        (counter-clockwise: positive walks to the left of it; 0 when it does not move)."""
        return math.degrees(math.atan2(self.sideways_speed, self.speed))

    def to_dict(self) -> dict:
        """The summary as a JSON-ready dict, an infinite radius of curvature as None."""
        return {"gait": self.gait, "groups": [list(g) for g in self.groups],
                "convergence_time": self.convergence_time, "speed": self.speed,
                "radius_of_curvature": None if math.isinf(self.radius_of_curvature)
                else self.radius_of_curvature,
                "distance": self.distance, "duty_factors": self.duty_factors,
                "measured_from": self.measured_from, "relative_phases": self.relative_phases,
                "sideways_speed": self.sideways_speed, "crab_angle": self.crab_angle,
                "yaw_rate": self.yaw_rate, "heading_change": self.heading_change, "ring": self.ring,
                **({} if self.cost_of_transport is None else {"cost_of_transport": self.cost_of_transport})}


def motor_map(compiled: CompiledRobot) -> MotorMap:
    """Limb drives in limb (ccw) order. The limb frame's swing is positive towards the rear
    (``controller.tegotae``), the map's swing sign makes positive servo angles move the foot
    forward: hence the minus."""
    m = compiled.limb_map
    require_ready(compiled)
    names = [s.name for s in m.servos]
    drives = {}
    for limb in m.limbs:
        assert limb.lift is not None and limb.swing is not None  # require_ready() checked
        drives[limb.label] = LimbDrive(names.index(limb.lift), names.index(limb.swing),
                                       m.servo(limb.lift).sign, -m.servo(limb.swing).sign)
    return MotorMap.from_labels(drives, len(names))


def walk(compiled: CompiledRobot, k: np.ndarray | None, sigma: float, initial_phases,
         settings: WalkSettings = WalkSettings(), mode: str = "learned",
         fixed_offsets=None, progress: bool = False, keep_qpos: bool = False,
         runtime: RuntimeSettings | None = None, events=(),
         swing_drive: np.ndarray | None = None, navigator=None,
         body_coupling: np.ndarray | None = None, energy: bool = False,
         watchers: tuple[Watcher, ...] = ()) -> WalkRecord:
    """Walk for ``settings.duration``; with ``fixed_offsets`` the hard-coded baseline;
    ``events`` (:mod:`modkit.sim.events`) perturb the walk; ``swing_drive`` (one signed share
    per limb, :mod:`modkit.sim.steering`) sends it in a commanded direction; a ``navigator``
    (:class:`modkit.sim.steering.Navigator`) steers it through waypoints, and the walk ends
    when the last is reached; ``body_coupling`` (a row per body servo, in motor order:
    :mod:`controller.body`) drives the servos of no limb (a spine) from the phases, which are
    otherwise held at 0; with ``energy`` the servos' mechanical work is added up at every physics
    step and recorded every tick (:attr:`Simulation.work`), for the cost of transport; the
    ``watchers`` (:mod:`modkit.sim.watching`) hear of every tick."""
    start = time.perf_counter()
    sim = Simulation(compiled, runtime or RuntimeSettings(seed=settings.seed))
    n = len(compiled.limb_map.limbs)
    cells = len(compiled.limb_map.load_cells)
    config = TegotaeConfig(K=k if k is not None else np.zeros((n, cells)), sigma=sigma,
                           omega=settings.omega, swing_amplitude=settings.swing_amplitude,
                           lift_amplitude=settings.lift_amplitude,
                           stance_lift_amplitude=settings.stance_lift_amplitude,
                           dt=sim.settings.control_dt)
    source: FixedGait | TegotaeOscillators
    if fixed_offsets is not None:
        source = FixedGait(fixed_offsets, settings.omega, config.dt)
    else:
        source = config.make_instance(initial_phases)
    body = compiled.limb_map.body_motors
    drives = () if body_coupling is None else tuple(
        BodyDrive(i, row) for i, row in zip(body, checked_array("body_coupling", body_coupling,
                                                                (len(body), n))))
    walker = TegotaeWalker(config, motor_map(compiled), source, swing_drive, drives)
    schedule = EventSchedule(events, sim, [s.name for s in compiled.limb_map.servos],
                             compiled.limb_map)
    schedule.validate()
    ticks = round(settings.duration / config.dt)
    log = _WalkLog(sim, ticks, n, cells, keep_qpos, energy)
    sim.measure_work = energy
    # the controller reads the load cells' normal forces alone (eq. 3): no frame of every sensor
    forces = sim.reset().normal_forces
    bar = Progress(ticks, "walking", progress)
    failure = failure_time = None
    done = 0  # ticks recorded
    try:
        for tick in range(ticks):
            targets = schedule.act(walker.advance(schedule.sense_normal_forces(forces)), sim.time)
            forces = sim.step_normal_forces(targets)
            log.record(tick, sim.time, forces, walker.phases)
            for w in watchers:
                w.walking_tick(sim, walker.phases, forces)
            if energy:
                log.work[tick] = sim.work
            done = tick + 1
            if tick % 50 == 0:
                bar.update(tick)
            if navigator is not None:
                shares = navigator.update(sim.time, sim.orientation, sim.data.xpos[sim.root_body])
                if shares is not None:
                    walker.steer(shares)
                if navigator.done:
                    break
        bar.update(ticks)
    except SimulationError as exc:
        failure, failure_time = str(exc), exc.time
    return WalkRecord(
        compiled.name, mode, tuple(l.label for l in compiled.limb_map.limbs),
        None if k is None else np.asarray(k), sigma,
        np.asarray(initial_phases if fixed_offsets is None else fixed_offsets, dtype=float),
        times=log.times[:done], phases=log.phases[:done], normal_forces=log.forces[:done, :n],
        cell_forces=log.forces[:done] if log.forces.shape[1] > n else None,
        body=log.body[:done], heading=log.heading[:done], forward=np.array(compiled.limb_map.forward),
        settings=settings, failure=failure, wall_time=time.perf_counter() - start,
        qpos=log.qpos[:done] if keep_qpos else None, events=tuple(events), tilt=log.tilt[:done],
        failure_time=failure_time, body_coupling=None if body_coupling is None else np.asarray(body_coupling),
        ring=compiled.limb_map.ring, servo_work=log.work[:done] if energy else None,
        weight=compiled.limb_map.weight)


class _WalkLog:
    """What a walk of ``sim`` records each tick, in arrays allocated once for every tick of the
    walk, ground truth read through views of MuJoCo's arrays made once."""

    def __init__(self, sim: Simulation, ticks: int, n_limbs: int, n_cells: int, keep_qpos: bool = False,
                 energy: bool = False) -> None:
        self.times = np.empty(ticks)
        self.phases = np.empty((ticks, n_limbs))
        self.forces = np.empty((ticks, n_cells))  # each limb's own cell first (LimbMap.load_cells)
        self.body = np.empty((ticks, 3))
        self.heading = np.empty(ticks)
        self.tilt = np.empty(ticks)
        self.qpos = np.empty((ticks, sim.model.nq if keep_qpos else 0))
        self.work = np.empty(ticks if energy else 0)  # J since the start
        self._keep_qpos = keep_qpos
        root = sim.root_body
        self._position = sim.data.xpos[root]  # the body's origin in the world, a view
        self._rotation = sim.data.xmat[root]  # its rotation, row-major 3x3, a view
        self._state = sim.data.qpos

    def record(self, tick: int, time: float, normal_forces: np.ndarray, phases: np.ndarray) -> None:
        """Row ``tick``: the time (s) and the cells' normal forces (N) sensed, the phases, and
        ground truth."""
        self.times[tick] = time
        self.phases[tick] = phases
        self.forces[tick] = normal_forces
        self.body[tick] = self._position
        R = self._rotation
        self.heading[tick] = math.atan2(R[3], R[0])
        self.tilt[tick] = math.acos(max(-1.0, min(1.0, R[8])))
        if self._keep_qpos:
            self.qpos[tick] = self._state



def summarize(record: WalkRecord, start: float | None = None, end: float | None = None,
              limbs: tuple[str, ...] | None = None) -> WalkSummary:
    """Gait, convergence time, speed and straightness of a walk, or of its part from
    ``start`` to ``end`` (e.g. before and after an event).

    Convergence time: the earliest time after which every pairwise phase
    difference, averaged over each cycle, stays within ``convergence_tolerance``
    of its average over the last cycle of the part until its end, which must be
    at least ``convergence_hold_cycles`` cycles later
    (:func:`controller.convergence_time`); it is given in the walk's time, so
    re-convergence after an event is ``convergence_time - event time``. Speed and
    the radius of curvature (a least-squares circle through the body's path) are
    measured from convergence on, or over the second half of the part if it never
    converged. ``limbs`` restricts the gait to those limbs (e.g. the ones left after an
    amputation). The heading change is over the whole part, convergence or not.
    """
    s = record.settings
    cols = [record.limbs.index(l) for l in (limbs or record.limbs)]
    names = tuple(record.limbs[c] for c in cols)
    keep = np.ones(len(record.times), dtype=bool)
    if start is not None:
        keep &= record.times >= start
    if end is not None:
        keep &= record.times <= end
    t, phi = record.times[keep], record.phases[keep][:, cols]
    forces, body = record.normal_forces[keep][:, cols], record.body[keep]
    if len(t) < 2:
        raise ValueError("the walk is too short to summarize")
    conv = None
    if t[-1] - t[0] > record.cycle * (s.convergence_hold_cycles + 1):
        conv = controller.convergence_time(t, phi, omega=s.omega, tolerance=s.convergence_tolerance,
                                           hold_cycles=s.convergence_hold_cycles)
    # the gait is in the phase differences: their circular means over the last cycle (a
    # limb's own phase runs once round the circle in a cycle, so its mean says nothing)
    last_cycle = t >= t[-1] - record.cycle
    final = controller.circular_mean(phi[last_cycle] - phi[last_cycle][:, :1], axis=0)
    gait = controller.classify_gait(final, names, s.gait_tolerance)
    since = conv if conv is not None else t[len(t) // 2]
    window = t >= since
    xy = body[window]
    # yaw from the start of the walk, when the body faced the design's forward axis
    whole = np.unwrap(record.heading)[keep] - record.heading[0]
    yaw = whole[window]
    speed = sideways = turning = 0.0
    if window.sum() > 1:
        left = np.cross([0.0, 0.0, 1.0], record.forward)
        speed = controller.speed_along(xy, t[window], record.forward, yaw)
        sideways = controller.speed_along(xy, t[window], left, yaw)
        turning = math.degrees(float(yaw[-1] - yaw[0]) / float(t[window][-1] - t[window][0]))
    radius = (controller.path_curvature_radius(xy, _stride_samples(t[window], phi[window]))
              if window.sum() > 10 else math.inf)
    threshold = stance_threshold(record.normal_forces)
    duty = controller.duty_factors(forces[window], threshold)
    return WalkSummary(gait.notation, tuple(tuple(g) for g in gait.groups), conv, speed, radius,
                       float(np.linalg.norm(body[-1, :2] - body[0, :2])),
                       dict(zip(names, map(float, duty))), float(since),
                       dict(zip(names, map(float, final))), sideways, turning,
                       math.degrees(float(whole[-1] - whole[0])), record.ring,
                       _cost_of_transport(record, keep, window))


def _cost_of_transport(record: WalkRecord, keep: np.ndarray, window: np.ndarray) -> float | None:
    """The cost of transport over the window where speed is measured: the servos' mechanical work
    there (the sum over the physics steps of |torque x joint speed| x the step,
    :meth:`Simulation.work`) over the robot's weight times how far its body moved there, start to
    end in the floor's plane: E / (m g d), dimensionless. None where the work was not measured;
    infinite where the body did not move."""
    if record.servo_work is None or record.weight <= 0.0 or window.sum() < 2:
        return None
    work = record.servo_work[keep][window]
    xy = record.body[keep][window, :2]
    distance = float(np.linalg.norm(xy[-1] - xy[0]))
    spent = float(work[-1] - work[0])  # J, over the same ticks as the distance
    return spent / (record.weight * distance) if distance > 0.0 else math.inf


UPRIGHT_TILT = math.radians(30)  # estimate: a body leaning further, on average, is not upright
LIFTED_DUTY = 0.99  # a foot in stance for more of the time than this never lifted


def walk_failure(record: WalkRecord, summary: WalkSummary) -> str | None:
    """Why a walk that ran to its end did not walk: no foot left the ground after the first
    cycle (judged on walks of two cycles or more), or the body leaned over where the speed is
    measured (from convergence on); else None."""
    settled = record.times > record.cycle
    if record.times[-1] >= 2 * record.cycle and float(np.min(controller.duty_factors(
            record.normal_forces[settled], stance_threshold(record.normal_forces)))) >= LIFTED_DUTY:
        return (f"no foot lifted off the ground after {record.times[settled][0]:.1f} s (every limb "
                f"in stance at least {100 * LIFTED_DUTY:.0f} % of the time)")
    if record.tilt is not None and len(record.tilt) == len(record.times):
        lean = float(np.mean(record.tilt[record.times >= summary.measured_from]))
        if lean > UPRIGHT_TILT:
            return (f"the body leaned {math.degrees(lean):.0f} degrees on average after "
                    f"{summary.measured_from:.1f} s: it is not upright (at most "
                    f"{math.degrees(UPRIGHT_TILT):.0f} degrees)")
    return None


def judged(record: WalkRecord) -> tuple[WalkSummary | None, str | None]:
    """A whole walk's summary (None if the simulation stopped early) and why it did not walk
    (the simulation's failure, or :func:`walk_failure`; None if it walked)."""
    if record.failure is None and len(record.times) < 2:
        return None, f"the walk ended after {len(record.times)} control ticks, too short to judge"
    summary = summarize(record) if record.failure is None else None
    return summary, record.failure if summary is None else walk_failure(record, summary)


def _stride_samples(t: np.ndarray, phi: np.ndarray) -> int:
    """Samples in one stride: the mean period of the limbs' phases over ``t`` (Tegotae's
    feedback makes it longer than 2 pi / omega)."""
    unwrapped = np.unwrap(phi, axis=0)
    turns = (unwrapped[-1] - unwrapped[0]).mean() / (2 * math.pi)
    if turns <= 0 or len(t) < 2:
        return 1
    dt = (t[-1] - t[0]) / (len(t) - 1)
    return max(1, min(len(t) // 2, round((t[-1] - t[0]) / turns / dt)))


def stance_threshold(normal_forces: np.ndarray) -> float:
    """A foot is in stance when it carries more than 5 % of an equal share of the weight
    (the mean total load over the first tenth of the walk); ``normal_forces`` is (T, limbs)."""
    early = normal_forces[: max(1, len(normal_forces) // 10)]
    return 0.05 * float(np.mean(early.sum(axis=1))) / normal_forces.shape[1]
