"""The one run pipeline: a :class:`~modkit.runs.request.RunRequest` executed, learning by twitching
if it must and then walking, into an outcome, and into an output folder when one is given.

``modkit run`` and ``modkit walk``, a sweep's runs (:mod:`modkit.runs.worker`), an experiment's
cases (:mod:`modkit.runs.experiments`) and ``modkit reproduce`` all walk through :func:`execute`;
the twitch session is :func:`learned` (which ``modkit learn``, an experiment and ``reproduce``
call to learn once for many walks) and the walk :func:`walked`, and this module is the only one
that calls MuJoCo's learning and walking (``tests/runs/test_pipeline.py``), so that the same
request gives the same walk to the last bit whichever of them asked for it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from dataclasses import dataclass, field

import numpy as np

from modkit import controller
from modkit.catalogue.parts import Catalogue
from modkit.design.graph import Design
from modkit.errors import ModkitError
from modkit.export.compiler import CompiledRobot, compile_design
from modkit.io import documents
from modkit.io.outputs import OutputFolder, Status
from modkit.io.schema import excerpt
from modkit.runs.request import Coefficients, Command, RunError, RunRequest
from modkit.sim.learning import LearningResult, learn, versions
from modkit.sim.walking import WalkRecord, WalkSummary, judged, walk
from modkit.sim.watching import StateLog, Watcher

RUN_FILES = ("summary.json", "report.md", "design.png", "replay.npz")  # what every walk and run writes


@dataclass(frozen=True, eq=False)
class RunOutcome:
    """What a run did: its request and compiled robot, what it learned (None when it was given
    its coefficients or walked a hard-coded gait), the coefficients it walked with, the walk's
    record, its summary (None when it failed) and why it failed, the navigator that steered it
    through waypoints, its ``summary.json`` document and the wall seconds of each stage."""

    request: RunRequest
    compiled: CompiledRobot
    learning: LearningResult | None
    coefficients: Coefficients | None
    record: WalkRecord = field(repr=False)
    summary: WalkSummary | None
    failure: str | None
    navigator: object | None
    document: dict = field(repr=False)
    wall: dict = field(default_factory=dict)  # stage -> wall s

    @property
    def simulated(self) -> dict[str, float]:
        """The simulated seconds of each stage."""
        walking = float(self.record.times[-1]) if len(self.record.times) else 0.0
        return ({"learning": self.learning.simulated_time} if self.learning else {}) | {"walking": walking}

    @property
    def record_digest(self) -> str:
        """SHA-256 of what the walk recorded (times, phases, loads, the body's path and heading):
        equal for two runs only if they walked alike to the last bit."""
        return record_digest(self.record)


def record_digest(record: WalkRecord) -> str:
    """SHA-256 (hex) of a walk record's times, phases, normal forces, body path and heading."""
    h = hashlib.sha256()
    for a in (record.times, record.phases, record.normal_forces, record.body, record.heading):
        h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    return h.hexdigest()


def compiled_for(request: RunRequest) -> CompiledRobot:
    """The request's design compiled with its catalogue, now."""
    resolved = request.resolved()
    design, catalogue = resolved.design, resolved.catalogue
    assert isinstance(design, Design) and isinstance(catalogue, Catalogue)  # as resolved() makes them
    return compile_design(design, catalogue)


def learned(request: RunRequest, compiled: CompiledRobot, progress: bool = False,
            watchers: tuple[Watcher, ...] = ()) -> LearningResult:
    """Twitch every servo of ``compiled`` as the request's learning settings say (paper III-B)
    and learn the Jacobian, the limb assignment and K (eq. 6-8); the ``watchers`` hear of every
    tick (:mod:`modkit.sim.watching`)."""
    s = request.learning
    return learn(compiled, seed=request.seed, protocol=s.protocol, progress=progress,
                 record_history=s.history, soft=s.soft, watchers=watchers)


def walked(request: RunRequest, compiled: CompiledRobot, coefficients: Coefficients | None,
           progress: bool = False, watchers: tuple[Watcher, ...] = ()) -> tuple[WalkRecord, object | None]:
    """Walk ``compiled`` as the request says, with ``coefficients`` (eq. 3-5; None: the request's
    hard-coded gait), the ``watchers`` told of every tick: (the record, the navigator of its
    waypoints or None)."""
    n = len(compiled.limb_map.limbs)
    phases, settings = request.initial_phases(n), request.walk_settings
    if phases.shape != (n,):
        raise RunError(f"{compiled.name} has {n} limbs, but the walk starts from {len(phases)} phases")
    if request.gait is not None:
        return walk(compiled, None, 0.0, phases, settings, mode="fixed", fixed_offsets=phases,
                    progress=progress, keep_qpos=request.frames, events=request.events,
                    energy=request.energy, watchers=watchers), None
    if coefficients is None:
        raise RunError("a walk with the Tegotae controller needs coefficients")
    command, jacobian = request.command, coefficients.jacobian
    navigator = drive = None
    if command.given:
        if jacobian is None:
            raise RunError("a commanded direction needs coefficients learned by twitching: the "
                           "direction comes from the twitches' Jacobian")
        navigator = command.navigator(compiled, jacobian) if command.waypoints else None
        drive = command.drive(compiled, jacobian) if navigator is None else None
    body = None if request.hold_body else coefficients.body_coupling
    record = walk(compiled, coefficients.k, coefficients.sigma, phases, settings, mode=coefficients.label,
                  progress=progress, keep_qpos=request.frames, events=request.events,
                  swing_drive=drive, navigator=navigator, body_coupling=body, energy=request.energy,
                  watchers=watchers)
    return record, navigator


def execute(request: RunRequest, compiled: CompiledRobot | None = None, folder: OutputFolder | None = None,
            *, progress: bool = False, drawing=None, model: bool = False, on_learning=None,
            watchers: tuple[Watcher, ...] = ()) -> RunOutcome:
    """Run ``request``: compile its design (unless ``compiled`` is given), learn by twitching if
    it has no coefficients, walk, judge the walk and make its ``summary.json`` document;
    ``on_learning`` hears of what the twitching learned before the walk begins, the ``watchers``
    of every tick (:mod:`modkit.sim.watching`: ``modkit run --view``). With a ``folder``, write
    the run into it as it goes (:class:`modkit.runs.run_files.RunFiles`): ``model/`` when
    ``model``, ``learning.json``, the figures (drawn by ``drawing``, a
    :class:`modkit.report.background.Drawing`; none given: drawn here, one after another), the
    video, ``replay.npz``, ``summary.json`` and ``report.md``; a run that an error or an interrupt
    stops leaves a summary that says so."""
    if compiled is None:
        compiled = compiled_for(request)
    if folder is None:
        return _execute(request, compiled, progress, on_learning=on_learning, watchers=watchers)
    if drawing is None:
        from modkit.report.background import Drawing

        with Drawing(folder, background=False) as here:
            return _execute_into(request, compiled, folder, here, progress, model, on_learning, watchers)
    return _execute_into(request, compiled, folder, drawing, progress, model, on_learning, watchers)


def _execute(request: RunRequest, compiled: CompiledRobot, progress: bool, on_stage=None,
             on_learning=None, watchers: tuple[Watcher, ...] = ()) -> RunOutcome:
    """Learn if need be, walk and judge: the run without files. ``on_stage`` hears of each
    stage as it begins, ``on_learning`` of what the twitching learned before the walk begins,
    the ``watchers`` of every tick."""
    wall: dict[str, float] = {}
    start = time.perf_counter()
    learning = None
    coefficients = request.coefficients
    if request.learns:
        if on_stage is not None:
            on_stage("learning by twitching")
        learning = learned(request, compiled, progress, watchers)
        coefficients = Coefficients.learned(learning)
        wall["learning"] = time.perf_counter() - start
        if on_learning is not None:
            on_learning(learning)
    if on_stage is not None:
        on_stage("walking")
    walk_start = time.perf_counter()
    record, navigator = walked(request, compiled, coefficients, progress, watchers)
    summary, failure = judged(record)
    label = request.gait.label if request.gait is not None else coefficients.label  # type: ignore[union-attr]
    doc = walk_document(record, summary, label, failure, request.command, navigator)
    wall["walking"] = time.perf_counter() - walk_start
    return RunOutcome(request, compiled, learning, coefficients, record, summary, failure, navigator,
                      doc, wall)


def _execute_into(request: RunRequest, compiled: CompiledRobot, folder: OutputFolder, drawing,
                  progress: bool, model: bool, on_learning=None,
                  watchers: tuple[Watcher, ...] = ()) -> RunOutcome:
    """:func:`_execute` with its files written into ``folder`` as the stages go
    (:mod:`modkit.runs.run_files`; imported here: a sweep's worker writes no files, nor
    imports what writes them), every tick's state kept for ``replay.npz``."""
    from modkit.runs.run_files import RunFiles

    files = RunFiles(folder, drawing, compiled, progress)
    log = StateLog()
    stages = ["writing the model"]

    def learning_done(learning: LearningResult) -> None:
        files.write_learning(learning)
        if on_learning is not None:
            on_learning(learning)

    try:
        files.start(model)
        outcome = _execute(request, compiled, progress, stages.append, learning_done, (log, *watchers))
        files.finish(outcome, log)
        return outcome
    except BaseException as exc:
        if folder.status is not Status.RUNNING:  # it had finished: its summary stands
            raise
        status = Status.INTERRUPTED if isinstance(exc, KeyboardInterrupt) else Status.FAILED
        summary = folder.write_json("summary.json", stopped_document(compiled, status.value, stages[-1], exc),
                                    finite=False)
        if isinstance(exc, ModkitError):  # e.g. the robot fell while twitching
            folder.finish(Status.FAILED)
            raise RunError(f"{compiled.name}: {stages[-1]} failed: {exc} (summary: {summary})") from None
        raise


def walk_document(record: WalkRecord, summary: WalkSummary | None, coefficient_label: str,
                  failure: str | None = None, command: Command = Command(), navigator=None) -> dict:
    """The walk's ``summary.json``: its status, and the gait (its name too: ``gait_name``, None
    for no named gait) and speed only when it walked; when it failed, what happened and when
    instead. Numbers are rounded here, at the JSON boundary (:func:`modkit.io.documents.walk_numbers`),
    and the report and the table read these same values."""
    walked_doc = {}
    if summary is not None and failure is None:
        walked_doc = summary.to_dict()
        walked_doc["gait_name"] = controller.gait_name(summary.groups, summary.relative_phases,
                                                       record.settings.gait_tolerance, record.ring)
        if navigator is not None:
            walked_doc.update(command.path_measures(record, navigator))
        elif command.given:
            walked_doc.update(command.measures(record, summary))
    return documents.walk_numbers({
        "format": documents.WALK,
        "status": "failed" if failure else "complete",
        "design": record.design,
        "coefficients": coefficient_label,
        **walked_doc,
        "failure": None if failure is None else {  # the time when the simulation stopped
            "reason": failure, "time": record.failure_time if record.failure else None},
        "limbs": list(record.limbs),
        "k": None if record.k is None else record.k.tolist(),
        "body_coupling": None if record.body_coupling is None else record.body_coupling.tolist(),
        "sigma": record.sigma,
        "initial_phases": record.initial_phases.tolist(),
        "settings": dataclasses.asdict(record.settings),
        "simulated_time": float(record.times[-1]) if len(record.times) else 0.0,
        "body_path": body_path(record),
        "wall_time": record.wall_time,
        "versions": versions(),
    })


BODY_DECIMALS = 4  # m: the body's start and end in summary.json, to a tenth of a millimetre


def body_path(record: WalkRecord) -> dict | None:
    """Where the body (its root's origin, in the world, m) was at the walk's first and last
    ticks; None for a walk of no tick."""
    if not len(record.body):
        return None
    return {"start": [round(float(x), BODY_DECIMALS) + 0.0 for x in record.body[0]],  # + 0.0: no -0.0
            "end": [round(float(x), BODY_DECIMALS) + 0.0 for x in record.body[-1]]}


def stopped_document(compiled: CompiledRobot, status: str, stage: str, exc: BaseException) -> dict:
    """The ``summary.json`` of a run that did not come to its end: while ``stage``, ``exc``."""
    return {"format": documents.WALK, "status": status, "design": compiled.name,
            "failure": {"reason": f"{status} while {stage}: "
                        f"{excerpt(str(exc) or type(exc).__name__, 300)}",
                        "time": getattr(exc, "time", None)},
            "versions": versions()}
