"""Twitch learning in simulation: the paper's morphological probing (section III-B).

``learn(compiled)`` runs :class:`controller.probing.TwitchRoutine` on the
simulated robot, on a high-friction floor (the paper's rubber mats) with the
contact chosen below (``LEARNING_IMPRATIO``) and the servo settings the
routine chooses (``controller.servo``), then learns the Jacobian with eq. (6),
assigns motors to limbs with eq. (7) and computes the Tegotae matrix with
eq. (8) and sigma (section IV).
"""

from __future__ import annotations

import dataclasses
import math
import platform
import time
from dataclasses import dataclass, field

import mujoco
import numpy as np

from modkit import controller
from modkit._version import __version__
from modkit.assembly.limbs import LimbMap
from modkit.controller import tegotae
from modkit.controller.probing import TwitchLearning, TwitchRoutine
from modkit.controller.servo import HOLDING, RECENTRING, TWITCH_MOVING, TWITCH_SOFT, ComplianceSetting
from modkit.controller.twitch import SensorLayout, TwitchProtocol
from modkit.design.graph import Role
from modkit.export.compiler import CompiledRobot
from modkit.io import documents
from modkit.progress import Progress
from modkit.sim.runtime import RuntimeSettings, Simulation
from modkit.sim.watching import Watcher

LEARNING_FLOOR_FRICTION = 2.0  # estimate: rubber feet on anti-slip rubber mats
# MuJoCo's friction impedance ratio while twitching. The paper needs the twitch to "progress
# through the body", not to be lost in foot slip (III-B.1), and finds the two twitch directions'
# weights "very similar" (III-B.2). With impratio 10 (the walking model's, against slip in gait)
# friction is much stiffer than the soft normal contact: the splay of the legs as the robot
# settles is locked in as a tangential preload (median 0.8 of the normal force) and twitches push
# feet to the edge of the friction cone; with MuJoCo's default 1 the preload relaxes as the robot
# settles (median 0.15). Measured on the quadruped, see docs/physics.md.
LEARNING_IMPRATIO = 1.0
OMEGA = tegotae.OMEGA  # rad/s, the paper's descending drive, for sigma (section IV)


@dataclass(frozen=True, eq=False)
class LearningResult:
    """Everything the twitching learned, and what it was learned with.

    Matrix rows follow :class:`controller.twitch.SensorLayout` (load cells in
    limb order, each x, y, z; then body speed x, y, z; then gyro roll, pitch,
    yaw); columns are the motors in actuator order. Limbs are in the paper's
    counter-clockwise order (``ccw_index`` 1..n), so K's rows read like
    Fig. 5 and 6.
    """

    design: str
    motors: tuple[str, ...]
    limbs: tuple[str, ...]
    sensors: tuple[str, ...]
    # the load cells, columns of K: each limb's own (its label) in limb order, then any other
    # (its part name); the limb each is on (None in a body), and each limb's cells (own first)
    cells: tuple[str, ...]
    cell_limbs: tuple[str | None, ...]
    own_cells: tuple[tuple[int, ...], ...]
    w_negative: np.ndarray
    w_positive: np.ndarray
    jacobian: np.ndarray
    impact: np.ndarray  # eq. (7), (n_cells, n_motors)
    direction_agreement: float  # correlation of the load-cell weights of the two twitch directions
    # (over the motors learned in both)
    direction_agreement_by_role: dict  # the same over the swing, the lift (and other) servos
    foot_drift: np.ndarray  # m per limb: the furthest each foot moved from where it stood when the
    # twitching began, seen at the neutral pose between twitches (slip)
    assigned_limb: tuple[str | None, ...]  # per motor, the limb of its highest-impact cell (None: a body's)
    structural_limb: tuple[str | None, ...]  # per motor, its limb in the compiled map
    motor_roles: tuple[str, ...]  # per motor, its role in the compiled map: lift, swing or other
    lift_motors: tuple[str, ...]  # per limb
    normal_rows: tuple[int, ...]  # per cell: the Jacobian row of its up axis
    k_raw: np.ndarray  # (n_limbs, n_cells), eq. (8)
    k: np.ndarray  # normalised to [-1, 1]
    body_motors: tuple[str, ...]  # the servos of no limb (a spine's)
    body_coupling: np.ndarray  # (n_body, n_limbs): controller.body's c_i of each
    sigma: float
    omega: float
    eta: float
    weight: float
    parameters: dict
    seed: int
    versions: dict
    simulated_time: float
    wall_time: float
    learning: TwitchLearning = field(repr=False)
    routine: TwitchRoutine = field(repr=False)
    unmoved_twitches: int = 0  # twitches left out: the servo did not move the commanded way
    one_way: tuple[str, ...] = ()  # "servo -" or "servo +": no twitch moved it so, learned from the other

    @property
    def agreement(self) -> tuple[bool | None, ...]:
        """Per motor, whether eq. (7) assigned it to its own limb in the compiled map; None for
        a servo of no limb (a spine's), which has no own limb to be found on."""
        return tuple(None if s is None else a == s for a, s in zip(self.assigned_limb, self.structural_limb))

    @property
    def found(self) -> int:
        """How many of the limbs' motors eq. (7) assigned to their own limb."""
        return sum(a is True for a in self.agreement)

    @property
    def limb_motors(self) -> int:
        """How many motors belong to a limb (eq. (7) can find them)."""
        return sum(s is not None for s in self.structural_limb)

    @property
    def own_cell_margin(self) -> tuple[float, ...]:
        """Per motor, eq. (7)'s impact on its own limb's cell over the strongest other cell's:
        above 1 it is assigned to its own limb (by that margin), below 1 how near it came; NaN
        for a motor outside every limb, a robot of one limb, or no response elsewhere."""
        margins = []
        for j, own_limb in enumerate(self.structural_limb):
            mine = [self.impact[c, j] for c, l in enumerate(self.cell_limbs) if l == own_limb]
            others = [self.impact[c, j] for c, l in enumerate(self.cell_limbs) if l != own_limb]
            own = max(mine) if own_limb is not None and mine else math.nan
            best = max(others, default=0.0)
            margins.append(own / best if best > 0.0 else math.nan)
        return tuple(margins)

    @property
    def own_largest(self) -> int:
        """In how many rows of K a limb's entry on its own cell(s) (the diagonal, with one cell a
        limb) is the largest of the row."""
        K = np.abs(np.asarray(self.k))
        own = np.zeros(K.shape, dtype=bool)
        for i, cells in enumerate(self.own_cells):
            own[i, list(cells)] = True
        return int(np.sum(np.max(np.where(own, K, 0.0), axis=1)
                          >= np.max(np.where(own, 0.0, K), axis=1, initial=0.0)))

    def to_dict(self) -> dict:
        """``learning.json`` (``modkit-learning/1``): the matrices, the per-motor results, K
        and sigma, parameters and versions, without the recordings."""
        return {
            "format": documents.LEARNING,
            "design": self.design, "motors": list(self.motors), "limbs": list(self.limbs),
            "sensors": list(self.sensors), "cells": list(self.cells), "cell_limbs": list(self.cell_limbs),
            "own_cells": [list(c) for c in self.own_cells],
            "jacobian": self.jacobian.tolist(), "w_negative": self.w_negative.tolist(),
            "w_positive": self.w_positive.tolist(), "impact": self.impact.tolist(),
            "direction_agreement": self.direction_agreement,
            "direction_agreement_by_role": self.direction_agreement_by_role,
            "foot_drift": self.foot_drift.tolist(),
            "unmoved_twitches": self.unmoved_twitches, "one_way": list(self.one_way),
            "assigned_limb": list(self.assigned_limb), "structural_limb": list(self.structural_limb),
            "motor_roles": list(self.motor_roles),
            "agreement": list(self.agreement), "lift_motors": list(self.lift_motors),
            "k_raw": self.k_raw.tolist(), "k": self.k.tolist(), "sigma": self.sigma,
            "body_motors": list(self.body_motors), "body_coupling": self.body_coupling.tolist(),
            "omega": self.omega, "eta": self.eta, "weight": self.weight,
            "parameters": self.parameters, "seed": self.seed, "versions": self.versions,
            "simulated_time": self.simulated_time, "wall_time": self.wall_time,
        }


def sensor_names(cells: list[str]) -> tuple[str, ...]:
    """The Jacobian's row names: each load cell's x, y, z (a limb's own cell by the limb's
    label), then body speed x, y, z, then gyro roll, pitch, yaw."""
    names = [f"LC {c} {a}" for c in cells for a in "xyz"]
    return tuple(names + ["speed x", "speed y", "speed z", "gyro roll", "gyro pitch", "gyro yaw"])


def direction_agreement(w_negative: np.ndarray, w_positive: np.ndarray, layout: SensorLayout,
                        motors=None) -> float:
    """Pearson correlation of the load-cell weights learned from the two twitch directions
    (over ``motors``' columns, by default all): 1 when the response is linear, as the paper
    finds (III-B.2); about 0 when the twitches mostly shift friction preloads or free play.
    A lift twitch that raises a foot the other limbs can carry also lowers it: the foot leaves
    the ground after a few degrees, and the load stops changing."""
    rows = [r for cell in layout.load_cell_rows for r in cell]
    cols = list(range(w_negative.shape[1])) if motors is None else list(motors)
    a, b = w_negative[np.ix_(rows, cols)].ravel(), w_positive[np.ix_(rows, cols)].ravel()
    if len(cols) == 0 or np.std(a) == 0 or np.std(b) == 0:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


def versions() -> dict:
    """The versions of modkit, MuJoCo, NumPy and Python, recorded with every result."""
    return {"modkit": __version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "python": platform.python_version()}


def learning_settings(protocol: TwitchProtocol = TwitchProtocol(), seed: int = 0) -> RuntimeSettings:
    """The runtime twitching uses: the protocol's control period, the rubber mats' friction and
    the contact chosen above, noise seeded by ``seed``."""
    return RuntimeSettings(control_dt=protocol.dt, floor_friction=LEARNING_FLOOR_FRICTION,
                           impratio=LEARNING_IMPRATIO, seed=seed)


def _twitch_all(sim: Simulation, routine: TwitchRoutine, progress: bool,
                watchers: tuple[Watcher, ...] = ()) -> np.ndarray:
    """Run the twitching ``routine`` on ``sim`` to its end, the ``watchers`` told of every tick;
    return the slip: how far each foot moved (m, in the floor's plane) from where it stood when
    the first twitch began, seen at the neutral pose before each twitch and after the last."""
    bar = Progress(routine.total_ticks, "twitching", progress)
    frame = sim.reset()
    at_rest = set(routine.ramp_start_ticks)
    feet_at_rest = []  # the feet at the neutral pose, before each twitch and after the last
    tick = 0
    while not routine.done:
        if tick in at_rest:
            feet_at_rest.append(sim.foot_positions)
        targets = routine.step(frame)
        frame = sim.step(targets, routine.settings)
        for w in watchers:
            w.learning_tick(sim, routine.current_twitch)
        tick += 1
        if tick % 25 == 0:
            bar.update(tick)
    bar.update(routine.total_ticks)
    feet_at_rest.append(sim.foot_positions)
    return np.max(np.linalg.norm((np.array(feet_at_rest) - feet_at_rest[0])[:, :, :2], axis=2),
                  axis=0)


def _learned(routine: TwitchRoutine, record_history: bool, m: LimbMap,
             protocol: TwitchProtocol) -> TwitchLearning:
    """What ``routine`` learned (eq. (6)); a ControllerError naming the servos of ``m`` that no
    twitch moved, and how to move them, if there are such."""
    try:
        return routine.learn(record_history=record_history)
    except controller.ControllerError as exc:
        if exc.quantity != "twitching" or not isinstance(exc.value, list):
            raise
        names = [m.servos[j].name for j in exc.value]  # the controller knows servos by index
        raise controller.ControllerError(
            "twitching", f"{m.robot}'s servos {', '.join(names)} did not move in either direction "
            f"in any twitch of {math.degrees(protocol.amplitude):.3g} deg, so nothing can be learned "
            "of them", expected="a larger twitch amplitude (learn --amplitude DEG; default 8.2)") from None


def _lift_motors(m: LimbMap, motors: list[str]) -> list[int]:
    """Each limb's lift servo, as a motor index."""
    lift: list[int] = []
    for l in m.limbs:
        assert l.lift is not None and l.load_cell is not None  # Simulation() refuses a limb without
        lift.append(motors.index(l.lift))
    return lift


def _agreement_by_role(w_neg: np.ndarray, w_pos: np.ndarray, layout: SensorLayout,
                       both_ways: list[int], m: LimbMap) -> dict:
    """:func:`direction_agreement` over the servos of each role the robot has (learned in both
    directions), by role."""
    return {role.value: direction_agreement(w_neg, w_pos, layout,
                                            [i for i in both_ways if m.servos[i].role == role])
            for role in Role if any(s.role == role for s in m.servos)}


def _learning_parameters(protocol: TwitchProtocol, settings: RuntimeSettings,
                         soft: ComplianceSetting, sim: Simulation) -> dict:
    """What the learning ran with: the protocol, the runtime, the servos' compliance settings,
    and the model's impratio and physics timestep."""
    return {"protocol": dataclasses.asdict(protocol),
            "runtime": dataclasses.asdict(settings),
            "compliance": {"holding": dataclasses.asdict(HOLDING),
                           "twitching": dataclasses.asdict(TWITCH_MOVING),
                           "soft": dataclasses.asdict(soft),
                           "recentring": dataclasses.asdict(RECENTRING)},
            "impratio": float(sim.model.opt.impratio),
            "physics_timestep": float(sim.model.opt.timestep)}


def learn(compiled: CompiledRobot, seed: int = 0, protocol: TwitchProtocol = TwitchProtocol(),
          settings: RuntimeSettings | None = None, progress: bool = False,
          record_history: bool = True, soft: ComplianceSetting = TWITCH_SOFT,
          watchers: tuple[Watcher, ...] = ()) -> LearningResult:
    """Twitch every servo of ``compiled`` in simulation and learn from it; the ``watchers``
    (:mod:`modkit.sim.watching`) hear of every tick.

    ``settings`` replaces the learning runtime as a whole: without it, the floor friction and
    impratio above and the control period of ``protocol``. ``soft`` is the compliance of the
    servos that do not twitch while one does (the robots': ``controller.servo.TWITCH_SOFT``)."""
    settings = settings or learning_settings(protocol, seed)
    start = time.perf_counter()
    sim = Simulation(compiled, settings)  # refuses a limb without lift, swing or load cell
    m = compiled.limb_map
    routine = TwitchRoutine(protocol, sim.n_motors, soft)
    foot_drift = _twitch_all(sim, routine, progress, watchers)
    return learned_from(routine, m, protocol, foot_drift, seed=seed,
                        parameters=_learning_parameters(protocol, settings, soft, sim),
                        simulated_time=sim.time, started=start, record_history=record_history)


def learned_from(routine: TwitchRoutine, m: LimbMap, protocol: TwitchProtocol, foot_drift: np.ndarray, *,
                 seed: int, parameters: dict, simulated_time: float, started: float,
                 record_history: bool = True) -> LearningResult:
    """What a twitching ``routine`` that has run to its end learned, on the robot of limb map
    ``m``: eq. (6), the assignment of eq. (7), K of eq. (8), sigma and the body coupling, with
    the feet's slip ``foot_drift`` (m per limb; None entries where it was not measured), the
    parameters it ran with, the simulated seconds and the wall clock's ``time.perf_counter()``
    when it began. The
    simulation's twitching (:func:`learn`) and a real robot's (:mod:`modkit.runs.robot_session`)
    both end here."""
    learning = _learned(routine, record_history, m, protocol)
    W = learning.jacobian.jacobian
    w_neg, w_pos = learning.jacobian.w_negative, learning.jacobian.w_positive
    one_way = {j for j, _ in learning.one_way}
    both_ways = [j for j in range(len(m.servos)) if j not in one_way]
    cells = m.load_cells  # each limb's own cell first, in limb order (Simulation reads them so)
    layout = SensorLayout(len(cells))
    limbs = [l.label for l in m.limbs]
    motors = [s.name for s in m.servos]
    assignment = controller.limb_assignment(W, layout.load_cell_rows)  # eq. (7), over every cell
    lift = _lift_motors(m, motors)
    # the "z" of eq. (8): each cell's axis that points up at the neutral pose
    normal_rows = tuple(3 * i + c.up_axis for i, c in enumerate(cells))
    own = m.own_cells()
    coefficients = controller.tegotae_coefficients(W, normal_rows, lift, own,  # eq. (8)
                                                   [c.up_sign for c in cells])
    sigma = controller.sigma_from_k(coefficients.normalized, OMEGA, m.weight, own)
    cell_labels = m.cell_labels
    body = m.body_motors
    own_rows = [normal_rows[cs[0]] for cs in own]
    coupling = np.array([controller.body_coupling(W, own_rows, i, [cells[cs[0]].up_sign for cs in own])
                         for i in body]).reshape(len(body), len(limbs))
    return LearningResult(
        design=m.robot, motors=tuple(motors), limbs=tuple(limbs), sensors=sensor_names(list(cell_labels)),
        cells=cell_labels, cell_limbs=tuple(c.limb for c in cells), own_cells=own,
        w_negative=learning.jacobian.w_negative, w_positive=learning.jacobian.w_positive,
        jacobian=W, impact=assignment.impact,
        direction_agreement=direction_agreement(w_neg, w_pos, layout, both_ways),
        direction_agreement_by_role=_agreement_by_role(w_neg, w_pos, layout, both_ways, m),
        foot_drift=foot_drift,
        assigned_limb=tuple(cells[i].limb for i in assignment.load_cell_of_motor),
        structural_limb=tuple(s.limb for s in m.servos),
        motor_roles=tuple(s.role.value for s in m.servos),
        lift_motors=tuple(motors[i] for i in lift), normal_rows=normal_rows,
        k_raw=coefficients.raw, k=coefficients.normalized,
        body_motors=tuple(motors[i] for i in body), body_coupling=coupling,
        sigma=sigma, omega=OMEGA, eta=learning.eta, weight=m.weight,
        parameters=parameters,
        seed=seed, versions=versions(), simulated_time=simulated_time,
        wall_time=time.perf_counter() - started, learning=learning, routine=routine,
        unmoved_twitches=len(learning.unmoved),
        one_way=tuple(f"{motors[j]} {'+' if d > 0 else '-'}" for j, d in learning.one_way))
