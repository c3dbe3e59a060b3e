"""The loops that run a design on its servo bus and load-cell chain: ``check``, ``learn``,
``walk`` and ``stop`` (``modkit robot ...``), on a real robot or on the emulated one
(:mod:`modkit.runs.emulated_robot`), through the same code.

A :class:`RobotLink` is the host's side of one robot: the bus (:class:`~modkit.robot.bus.ServoBus`),
the chain (a port with pyserial's ``write``/``read``/``in_waiting``), the manifest
(:mod:`modkit.robot.manifest`) and a :class:`Ticks` clock. Each control tick it reads a
:class:`~modkit.controller.frame.SensorFrame` from the robot: every servo's state in one
READ_DATA each (position in rad from the neutral, temperature, voltage), one frame round the
chain (each cell's force, tared: ``tare - reading``; the IMU's acceleration and angular
velocity; the chain gives no orientation, so the frame's is NaN), and it sends the controller's
targets: goals clamped to the angle limits in one SYNC_WRITE, and the compliance of the
period, in two SYNC_WRITEs, when it changes.

* ``learn`` runs the very :class:`~modkit.controller.probing.TwitchRoutine` that ``modkit learn``
  runs, at its 25 ms period, and learns from what it recorded as ``modkit learn`` does
  (eq. 6-8), into a :class:`~modkit.sim.learning.LearningResult` written as its
  ``learning.json`` (:func:`modkit.report.figures.write_learning`).
* ``walk`` runs the very :class:`~modkit.controller.walker.TegotaeWalker` (eq. 3-5) at the
  control period, in a fixed-rate loop on the link's clock, and names the gait from the
  phases as ``modkit walk`` does (:func:`phase_gait`); it counts late ticks.
* **The clock.** On a real robot, :class:`RealTimeTicks` waits for each tick's deadline and
  counts a tick late when its work ends after the deadline. The emulated robot runs on simulated
  time: :class:`SimulatedTicks` advances the plant one period a tick, and measures late ticks
  against the wall clock only when asked to pace the loop to real time.
* **Safety.** Every goal is clamped to the angle limits and the torque limit written first;
  each tick checks every servo's temperature and the supply's voltage against the manifest's
  watchdogs (:class:`WatchdogTripped`); a servo that does not answer is a ``BusError``; and
  whatever ends a session early (those, any other error, Ctrl-C or SIGTERM) first recentres
  every servo and releases its torque (:meth:`RobotLink.recentre_and_release`), then the error
  goes on, to be one message and a non-zero exit.
"""

from __future__ import annotations

import contextlib
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from modkit import controller
from modkit.controller.body import BodyDrive
from modkit.controller.frame import SensorFrame
from modkit.controller.probing import TwitchRoutine
from modkit.controller.servo import ComplianceSetting
from modkit.controller.tegotae import TegotaeConfig
from modkit.controller.twitch import TwitchProtocol
from modkit.controller.walker import TegotaeWalker
from modkit.robot import ax12a as table
from modkit.robot.bus import ServoBus, ServoState
from modkit.robot.emulator import EmulatedRobot
from modkit.robot.errors import ChainError, RobotError
from modkit.robot.loadcells import ChainDecoder, FrameType, decode_frame, request_frame
from modkit.robot.manifest import RobotManifest

RECENTRE_SECONDS = 1.0  # s held at the neutral pose, at the recentring setting, before release
CHAIN_TIMEOUT = 0.01  # s: a chain frame (130 bytes at 500 kbaud: 2.6 ms) not back by then is lost
RETURN_DELAY = 0  # address 5: the servos answer at once (factory 250: 0.5 ms a packet)


class WatchdogTripped(RobotError):
    """A servo too hot, or the supply outside its range: ``servo_id`` (None for the supply),
    what was read (``quantity``, ``value``) and the limit it crossed."""

    def __init__(self, servo_id: int | None, quantity: str, value: float, limit: str) -> None:
        self.servo_id, self.quantity, self.value, self.limit = servo_id, quantity, value, limit
        who = "the supply" if servo_id is None else f"servo {servo_id}"
        super().__init__(f"watchdog: {who}'s {quantity} is {value:g}, beyond {limit}")


class SessionStopped(RobotError):
    """A session ended early and the robot was made safe: why, and whether the servos were
    recentred and released (``safe``) or what stopped that."""

    def __init__(self, action: str, reason: str, safe: str) -> None:
        self.action, self.reason, self.safe = action, reason, safe
        super().__init__(f"robot {action} stopped: {reason}; {safe}")


class Ticks(Protocol):
    """A fixed-rate loop's clock: :meth:`wait` ends each tick. ``late`` counts the ticks whose
    work ended after their deadline; ``work`` holds each tick's seconds of work (wall clock)."""

    late: int
    ticks: int
    work: list

    @property
    def period(self) -> float:
        """The control period, s."""
        ...

    def start(self) -> None:
        """The loop begins now."""
        ...

    def wait(self) -> None:
        """End this tick: wait for the next (or advance the emulated plant to it)."""
        ...

    def pause(self, seconds: float) -> None:
        """Let ``seconds`` pass with nothing sent (the servos move to their goals)."""
        ...


@dataclass
class RealTimeTicks:
    """The wall clock (``clock`` s, ``sleep``): each tick has its deadline ``start + k period``;
    a tick that ends after it is late, and the next deadline is then re-based on now (the loop
    does not race to catch up)."""

    period: float
    clock: Callable[[], float] = time.perf_counter
    sleep: Callable[[float], None] = time.sleep
    late: int = 0
    ticks: int = 0
    work: list = field(default_factory=list)
    _deadline: float = 0.0
    _began: float = 0.0

    def start(self) -> None:
        """The loop begins now: the first deadline is one period away."""
        self._began = self.clock()
        self._deadline = self._began + self.period

    def wait(self) -> None:
        """End this tick: sleep to its deadline, or count it late."""
        now = self.clock()
        self.work.append(now - self._began)
        self.ticks += 1
        if now > self._deadline:
            self.late += 1
            self._deadline = now
        else:
            self.sleep(self._deadline - now)
        self._began = self._deadline
        self._deadline += self.period

    def pause(self, seconds: float) -> None:
        """Sleep ``seconds``."""
        self.sleep(seconds)


@dataclass
class SimulatedTicks:
    """The emulated robot's time: each tick advances its plant one period (``robot``, an
    :class:`~modkit.robot.emulator.EmulatedRobot`). With ``pace``, the loop also keeps to the
    wall clock as :class:`RealTimeTicks` does, and late ticks are counted against it; without,
    no tick is late: the plant waits for the host."""

    robot: EmulatedRobot
    pace: bool = False
    clock: Callable[[], float] = time.perf_counter
    sleep: Callable[[float], None] = time.sleep
    late: int = 0
    ticks: int = 0
    work: list = field(default_factory=list)
    _wall: RealTimeTicks | None = None
    _began: float = 0.0

    @property
    def period(self) -> float:  # type: ignore[override]
        """The emulated robot's control period, s."""
        return self.robot.period

    def start(self) -> None:
        """The loop begins now (and its wall clock, with ``pace``)."""
        self._began = self.clock()
        if self.pace:
            self._wall = RealTimeTicks(self.period, self.clock, self.sleep)
            self._wall.start()

    def wait(self) -> None:
        """End this tick: the plant advances one period (and, with ``pace``, the wall clock's)."""
        self.work.append(self.clock() - self._began)
        self.ticks += 1
        self.robot.advance()
        if self._wall is not None:
            self._wall.wait()
            self.late = self._wall.late
        self._began = self.clock()

    def pause(self, seconds: float) -> None:
        """Advance the plant by ``seconds`` (whole periods, at least one)."""
        for _ in range(max(1, round(seconds / self.period))):
            self.robot.advance()


@dataclass(frozen=True)
class ServoCheck:
    """One servo's state as ``check`` reads it: ID, name, position (units and rad from the
    neutral), temperature (deg C), voltage (V) and load (fraction of the maximum torque)."""

    id: int
    name: str
    position: int
    angle: float
    temperature: int
    volts: float
    load: float


@dataclass(frozen=True)
class CheckReport:
    """What ``check`` found: every servo's model number and state, the chain's nodes (cells and
    IMU) and each cell's tared force (N)."""

    models: dict
    servos: tuple[ServoCheck, ...]
    chain_nodes: int
    forces: np.ndarray


class RobotLink:
    """The host's side of one robot (module docstring): ``bus`` and ``chain`` ports, the
    ``manifest``, the ``ticks`` clock; ``calibrations`` per cell (identity by default)."""

    def __init__(self, manifest: RobotManifest, bus: ServoBus, chain, ticks: Ticks, calibrations=()) -> None:
        self.manifest = manifest
        self.bus = bus
        self.chain = chain
        self.ticks = ticks
        self.decoder = ChainDecoder(len(manifest.cells), manifest.imu, tuple(calibrations))
        self._tare = np.array([c.tare for c in manifest.cells])
        self._normal = (np.arange(len(manifest.cells)), np.array([c.up_axis for c in manifest.cells]))
        self._up_sign = np.array([c.up_sign for c in manifest.cells], dtype=float)
        self._compliance: dict[int, ComplianceSetting] = {}
        self._imu = (np.zeros(3), np.zeros(3))
        self.time = 0.0

    # -- reading ------------------------------------------------------------------------------
    def states(self) -> tuple[ServoState, ...]:
        """Every servo's state, checked against the watchdogs."""
        states = self.bus.read_states(self.manifest.ids)
        low, high = self.manifest.voltage_range
        for s in states:
            if s.temperature > self.manifest.temperature_limit:
                raise WatchdogTripped(s.id, "temperature (deg C)", s.temperature,
                                      f"the limit of {self.manifest.temperature_limit} deg C")
            if not low <= s.volts <= high:
                raise WatchdogTripped(None, "voltage (V)", round(s.volts, 1), f"{low:g} to {high:g} V")
        return states

    def chain_round(self, frame_type: FrameType = FrameType.RECORDING) -> bytes:
        """Send one frame round the chain and return what came back (``b""`` if nothing)."""
        total = self.decoder.length + 7
        self.chain.write(request_frame(len(self.manifest.cells), frame_type))
        deadline = time.perf_counter() + CHAIN_TIMEOUT
        data = bytearray()
        while len(data) < total:
            waiting = self.chain.in_waiting
            if waiting:
                data += self.chain.read(waiting)
            elif time.perf_counter() > deadline:
                break
        return bytes(data)

    def loads(self) -> np.ndarray:
        """Each cell's tared force (cells, 3), N: ``tare - reading``, from one frame round the
        chain; a :class:`ChainError` if no good frame came back."""
        readings = self.decoder.feed(self.chain_round())
        if not readings or readings[-1].forces is None:
            raise ChainError("frame back from the chain", self.decoder.stats,
                             f"a good frame from {len(self.manifest.cells)} cells and the IMU, in "
                             f"{1000 * CHAIN_TIMEOUT:g} ms (check the chain's wiring and order)")
        last = readings[-1]
        if last.imu is not None:
            self._imu = (np.array(last.imu.acceleration), np.array(last.imu.angular_velocity))
        return self._tare - last.forces

    def frame(self) -> SensorFrame:
        """This tick's sensor frame, as the controller reads it."""
        states = self.states()
        positions = np.array([e.angle(s.position) for e, s in zip(self.manifest.servos, states)])
        load = self.loads()
        normal = load[self._normal] * self._up_sign
        acc, gyro = self._imu
        return SensorFrame(self.time, positions, load, normal, gyro.copy(), acc.copy(), np.full(4, np.nan))

    # -- commanding ---------------------------------------------------------------------------
    def prepare(self, compliance: ComplianceSetting) -> None:
        """Before the first tick: every servo answering, the return delay 0 (written only where
        it differs: an EEPROM register), the torque limit, ``compliance``, the goal where each
        servo stands (no jump when the torque comes on), then the torque on."""
        self.bus.ping_all(self.manifest.ids)
        for servo_id in self.manifest.ids:
            if self.bus.read_register(servo_id, table.RETURN_DELAY_TIME) != RETURN_DELAY:
                self.bus.write_register(servo_id, table.RETURN_DELAY_TIME, RETURN_DELAY)
            self.bus.write_register(servo_id, table.TORQUE_LIMIT, self.manifest.torque_limit)
        self.set_compliance((compliance,) * len(self.manifest.servos))
        states = self.states()
        self.bus.write_goals({e.id: e.clamp(s.position) for e, s in zip(self.manifest.servos, states)})
        self.bus.set_torque(self.manifest.ids, True)

    def set_compliance(self, settings) -> None:
        """Every servo's compliance (one per servo, in order), sent only where it changed."""
        wanted = dict(zip(self.manifest.ids, settings))
        changed = {i: s for i, s in wanted.items() if self._compliance.get(i) != s}
        if changed:
            self.bus.set_compliances(changed)
            self._compliance.update(changed)

    def command(self, angles, settings=None) -> None:
        """Send the targets (rad, servo order; clamped to the angle limits) and, if given, the
        period's compliance."""
        if settings is not None:
            self.set_compliance(settings)
        self.bus.write_goals(self.manifest.goals(angles))

    def tick(self) -> None:
        """End the control tick (:meth:`Ticks.wait`)."""
        self.ticks.wait()
        self.time += self.ticks.period

    def recentre_and_release(self) -> None:
        """Every servo to its neutral position at the recentring setting, held
        :data:`RECENTRE_SECONDS`, then the torque off on every servo at once (a broadcast: a
        lost servo cannot stop the others being released). Broadcast and SYNC_WRITEs only, so
        that no servo's silence stops it; a second Ctrl-C or SIGTERM meanwhile is ignored."""
        with _signals_ignored():
            self.bus.abandon_transfer()  # the one an interrupt may have cut short
            try:
                setting = self.manifest.setting("recentring")
                self.bus.set_compliances({i: setting for i in self.manifest.ids})
                self.bus.write_goals(self.manifest.neutrals)
                self.ticks.pause(RECENTRE_SECONDS)
            finally:
                self.bus.release_all()


@contextlib.contextmanager
def _signals_ignored() -> Iterator[None]:
    """SIGINT and SIGTERM ignored while the block runs (in the main thread), then as they were."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    for s in previous:
        signal.signal(s, signal.SIG_IGN)
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)


@contextlib.contextmanager
def made_safe(link: RobotLink, action: str) -> Iterator[None]:
    """Run a session; whatever ends it early (an error, Ctrl-C, SIGTERM) recentres and releases
    the servos first. A :class:`~modkit.errors.ModkitError` becomes one :class:`SessionStopped`
    that says why and that the robot was made safe; an interrupt goes on as it is."""
    try:
        yield
    except BaseException as exc:
        try:
            link.recentre_and_release()
            safe = "every servo recentred and released"
        except (RobotError, OSError) as failure:
            safe = f"the servos could NOT all be recentred and released ({failure}): switch the power off"
        if isinstance(exc, KeyboardInterrupt):
            setattr(exc, "robot_safe", safe)  # noqa: B010 - for the command's message
            raise
        reason = str(exc) if isinstance(exc, (RobotError, controller.ControllerError)) or \
            hasattr(exc, "problems") else f"{type(exc).__name__}: {exc}"
        raise SessionStopped(action, reason, safe) from exc


def check(link: RobotLink) -> CheckReport:
    """Ping every servo (one error naming every one that did not answer), read each one's
    state, and send one frame round the chain (one error if a node is missing)."""
    models = link.bus.ping_all(link.manifest.ids)
    states = link.states()
    servos = tuple(ServoCheck(s.id, e.name, s.position, e.angle(s.position), s.temperature, s.volts, s.load)
                   for e, s in zip(link.manifest.servos, states))
    answer = link.chain_round()
    expected = len(link.manifest.cells) + int(link.manifest.imu)
    try:
        nodes = decode_frame(answer).hops
    except RobotError as bad:
        raise ChainError("frame back from the chain", bad.args[0] if bad.args else "",
                         f"a good frame through {expected} nodes") from None
    if nodes != expected:
        cells = ", ".join(f"{c.node}: {c.label}" for c in link.manifest.cells)
        raise ChainError("number of nodes in the chain", nodes,
                         f"{expected}: the cells {cells}" + (", then the IMU" if link.manifest.imu else ""))
    forces = link._tare - link.decoder.feed(answer)[-1].forces
    return CheckReport(models, servos, nodes, forces)


def twitch(link: RobotLink, protocol: TwitchProtocol, soft: ComplianceSetting,
           on_tick: Callable[[int, int], None] | None = None) -> TwitchRoutine:
    """Run the twitching routine (paper III-B.1) on the robot to its end, as ``modkit learn``
    runs it on the simulated one: each tick the frame read, the routine's targets and settings
    sent; returns the routine with its recordings."""
    if abs(protocol.dt - link.ticks.period) > 1e-9:
        raise RobotError(f"the twitch protocol's period {protocol.dt} s is not the loop's "
                         f"{link.ticks.period} s")
    routine = TwitchRoutine(protocol, len(link.manifest.servos), soft)
    link.prepare(link.manifest.setting("holding"))
    link.ticks.start()
    tick = 0
    while not routine.done:
        targets = routine.step(link.frame())
        link.command(targets, routine.settings)
        link.tick()
        tick += 1
        if on_tick is not None:
            on_tick(tick, routine.total_ticks)
    return routine


@dataclass(frozen=True, eq=False)
class RobotWalk:
    """What ``walk`` recorded: the tick times (s), the phases (ticks, limbs) and normal forces
    (ticks, cells), the gait named from the phases, the late ticks and each tick's work (s)."""

    limbs: tuple[str, ...]
    times: np.ndarray
    phases: np.ndarray
    normal_forces: np.ndarray
    gait: controller.Gait | None
    convergence_time: float | None
    late: int
    work: np.ndarray

    def to_dict(self) -> dict:
        """The walk's ``robot-walk.json`` (format ``modkit-robot-walk/1``)."""
        from modkit.io import documents

        final = None if self.gait is None else self.gait.notation
        return {"format": documents.ROBOT_WALK, "limbs": list(self.limbs), "gait": final,
                "groups": None if self.gait is None else [list(g) for g in self.gait.groups],
                "convergence_time": self.convergence_time, "ticks": len(self.times), "late_ticks": self.late,
                "tick_work_ms": {"mean": 1000 * float(np.mean(self.work)) if len(self.work) else None,
                                 "max": 1000 * float(np.max(self.work)) if len(self.work) else None},
                "duration": float(self.times[-1]) if len(self.times) else 0.0}


def walk(link: RobotLink, k: np.ndarray, sigma: float, duration: float, initial_phases=None,
         body_coupling: np.ndarray | None = None, settings=None,
         on_tick: Callable[[int, int], None] | None = None) -> RobotWalk:
    """Walk with the Tegotae controller (eq. 3-5) for ``duration`` s at the loop's period, from
    ``initial_phases`` (0 by default), each limb driven as the manifest says; the body servos
    driven by ``body_coupling`` (or held at 0). ``settings`` is a
    :class:`modkit.sim.walking.WalkSettings` (amplitudes, omega, the gait's tolerances)."""
    from modkit.sim.walking import WalkSettings

    s = settings or WalkSettings(duration=duration)
    n = len(link.manifest.limbs)
    config = TegotaeConfig(K=k, sigma=sigma, omega=s.omega, swing_amplitude=s.swing_amplitude,
                           lift_amplitude=s.lift_amplitude, stance_lift_amplitude=s.stance_lift_amplitude,
                           dt=link.ticks.period)
    source = config.make_instance(np.zeros(n) if initial_phases is None else initial_phases)
    body = [i for i, e in enumerate(link.manifest.servos) if e.limb is None]
    drives = () if body_coupling is None else tuple(BodyDrive(i, row) for i, row in zip(body, body_coupling))
    walker = TegotaeWalker(config, link.manifest.motor_map(), source, None, drives)
    ticks = round(duration / config.dt)
    times, phases, forces = np.empty(ticks), np.empty((ticks, n)), np.empty((ticks, len(link.manifest.cells)))
    link.prepare(link.manifest.setting("walking"))
    link.ticks.start()
    normal = link.frame().normal_forces
    for tick in range(ticks):
        link.command(walker.advance(normal))
        link.tick()
        normal = link.frame().normal_forces
        times[tick], phases[tick], forces[tick] = link.time, walker.phases, normal
        if on_tick is not None:
            on_tick(tick + 1, ticks)
    gait, conv = phase_gait(times, phases, tuple(l.label for l in link.manifest.limbs), s)
    return RobotWalk(tuple(l.label for l in link.manifest.limbs), times, phases, forces, gait, conv,
                     link.ticks.late, np.array(link.ticks.work))


def phase_gait(times: np.ndarray, phases: np.ndarray, labels: tuple[str, ...], settings):
    """The gait of a walk from its phases alone, as :func:`modkit.sim.walking.summarize` names
    it (no ground truth on a real robot): the relative phases' circular means over the last
    cycle, classified; and the convergence time (None if never, or too short to tell)."""
    cycle = 2 * math.pi / settings.omega
    if len(times) < 2:
        return None, None
    conv = None
    if times[-1] - times[0] > cycle * (settings.convergence_hold_cycles + 1):
        conv = controller.convergence_time(times, phases, omega=settings.omega,
                                           tolerance=settings.convergence_tolerance,
                                           hold_cycles=settings.convergence_hold_cycles)
    last = times >= times[-1] - cycle
    final = controller.circular_mean(phases[last] - phases[last][:, :1], axis=0)
    return controller.classify_gait(final, labels, settings.gait_tolerance), conv


def learning_result(compiled, routine: TwitchRoutine, protocol: TwitchProtocol, seed: int,
                    simulated_time: float, wall_time: float, parameters: dict):
    """What ``routine`` learned on the robot, as :func:`modkit.sim.learning.learn` makes it of its
    own routine (:func:`modkit.sim.learning.learned_from`: eq. (6), the assignment of eq. (7), K of
    eq. (8), sigma and the body coupling). The feet's slip is not measured on a robot (``None``
    each: null in ``learning.json``); ``wall_time`` is the seconds the session took."""
    import time

    from modkit.sim.learning import learned_from

    m = compiled.limb_map
    return learned_from(routine, m, protocol, np.full(len(m.limbs), None, dtype=object), seed=seed,
                        parameters=parameters, simulated_time=simulated_time,
                        started=time.perf_counter() - wall_time)


def set_latency_timer(port_name: str, milliseconds: int = 1) -> str:
    """Set a USB serial adapter's FTDI latency timer (Linux sysfs; the SDK assumes 16 ms, which
    makes each servo's answer wait up to 16 ms and a lost servo cost 34 ms) to ``milliseconds``,
    and the SDK's timeouts with it; what was done, in words (nothing is changed where the
    device has no timer or it cannot be written)."""
    from pathlib import Path

    from modkit.robot.bus import sdk

    timer = Path("/sys/bus/usb-serial/devices") / Path(port_name).resolve().name / "latency_timer"
    try:
        timer.write_text(f"{milliseconds}\n")
    except OSError as exc:
        return f"the latency timer of {port_name} stays as it is ({timer}: {exc.strerror or exc})"
    sdk().port_handler.LATENCY_TIMER = milliseconds
    return f"the latency timer of {port_name} set to {milliseconds} ms"


def open_chain(port_name: str):
    """The load cells' chain on a serial device, at the chain's 500 kbaud (pyserial, which
    ``dynamixel-sdk`` brings), reading without blocking."""
    from modkit.robot.bus import INSTALL_HINT
    from modkit.robot.errors import BackendMissing
    from modkit.robot.loadcells import BAUD_RATE

    try:
        import serial
    except ImportError as missing:
        raise BackendMissing("pyserial", INSTALL_HINT) from missing
    try:
        return serial.Serial(port_name, BAUD_RATE, timeout=0)
    except (OSError, ValueError) as failure:
        raise ChainError("serial device", port_name,
                         f"a load-cell chain's port that opens ({failure})") from None


class _RestingPlant:
    """A robot at rest at its neutral pose, nothing on its cells: what ``--dry-run`` answers from."""

    def __init__(self, manifest: RobotManifest) -> None:
        from modkit.robot.emulator import PlantState, ServoReading

        self._state = PlantState(tuple(ServoReading(e.angle(e.neutral) + (e.neutral - table.CENTRE)
                                                    * table.RADIANS_PER_UNIT) for e in manifest.servos),
                                 11.1, np.zeros((len(manifest.cells), 3)))

    def state(self):
        return self._state

    def advance(self, drives, period):
        return self._state


def dry_run(manifest: RobotManifest, action: str) -> list[str]:
    """The packets ``action`` sends first, one line each in hex (``FF FF 01 02 01 FB``), with
    the bus or chain it goes to: check's pings, reads and chain frame; stop's recentring and
    release; learn's and walk's set-up and first tick, then their stop. They are answered by
    emulated servos at rest at their neutral positions, so the SDK's own packets are what is
    printed; no port is opened."""
    from modkit.robot.emulator import EmulatedChainPort, EmulatedPort, EmulatedRobot

    lines: list[str] = []

    class Recording(EmulatedPort):
        def writePort(self, packet) -> int:  # noqa: N802 - the SDK's name
            lines.append("bus   " + bytes(packet).hex(" ").upper())
            return super().writePort(packet)

    class RecordingChain(EmulatedChainPort):
        def write(self, data: bytes) -> int:
            lines.append("chain " + bytes(data).hex(" ").upper())
            return super().write(data)

    period = 0.025 if action == "learn" else manifest.control_period
    robot = EmulatedRobot(_RestingPlant(manifest), manifest.ids, len(manifest.cells), imu=manifest.imu,
                          period=period)
    link = RobotLink(manifest, ServoBus(Recording(robot, latency_ms=0.0)), RecordingChain(robot),
                     SimulatedTicks(robot))
    if action == "check":
        check(link)
    elif action in ("learn", "walk"):
        setting = manifest.setting("holding" if action == "learn" else "walking")
        link.prepare(setting)
        link.frame()
        link.command(np.zeros(len(manifest.servos)))
        lines.append("... every control tick: these reads, the chain frame and the goals' SYNC_WRITE")
    if action != "check":
        link.recentre_and_release()
    return lines
