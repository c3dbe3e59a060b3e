"""Robustness experiments (paper IV-B, V-B), run as independent walks on an executor.

An experiment is a list of :class:`Case`: one walk each, fixed by its own seed,
with its coefficients, initial phases and events. The twitching is learned once
and its K shared by all cases. Each case reports the gait before and after its
event, the re-convergence time, speed and curvature.

A case carries its resolved design and catalogue, not their files, so that it runs alike in a
local process or on another machine of a Ray cluster (:mod:`modkit.runs.executor`); each
worker process compiles a design once (:func:`modkit.runs.worker.process_worker`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from modkit.catalogue.parts import Catalogue
from modkit.design.graph import Design
from modkit.io import documents
from modkit.io.outputs import OutputFolder
from modkit.progress import Progress
from modkit.runs.executor import Executor, ProcessExecutor
from modkit.runs.pipeline import execute
from modkit.runs.request import RunRequest
from modkit.runs.worker import process_worker
from modkit.sim import events as ev
from modkit.sim.learning import versions
from modkit.sim.steering import followed
from modkit.sim.walking import WalkRecord, WalkSummary, summarize, walk_failure


@dataclass(frozen=True)
class Case:
    """One walk of an experiment: its name, what it runs (a :class:`~modkit.runs.request.RunRequest`
    with its coefficients given, or a hard-coded gait, and its design and catalogue read: a
    worker elsewhere needs no file) and the group it is reported in."""

    name: str
    request: RunRequest
    group: str = ""

    def __post_init__(self):
        if self.request.learns:
            raise ValueError(f"case {self.name!r}: an experiment's walks share coefficients learned once")
        if not isinstance(self.request.design, Design) or not isinstance(self.request.catalogue, Catalogue):
            object.__setattr__(self, "request", self.request.resolved())

    @property
    def events(self) -> tuple:
        """What perturbs the walk (:mod:`modkit.sim.events`)."""
        return self.request.events


@dataclass(frozen=True)
class CaseResult:
    """What one case's walk showed: the gait before its first event (if a cycle came before
    it) and after it, when it re-converged (s after the event), and why it failed, if it did.
    :meth:`to_dict` is its JSON form (``experiment.json``, ``reproduction.json``)."""

    name: str
    group: str
    failure: str | None
    wall_time: float  # s
    before: WalkSummary | None = None
    after: WalkSummary | None = None
    reconvergence_time: float | None = None
    command: dict | None = None  # how a walk sent at a heading followed it (modkit.sim.steering.followed)

    @property
    def convergence(self) -> float | None:
        """The re-convergence time after the event, else the convergence time of the walk (s)."""
        if self.reconvergence_time is not None:
            return self.reconvergence_time
        return None if self.after is None else self.after.convergence_time

    def to_dict(self) -> dict:
        """The JSON form: the summaries as dicts, absent keys for what was not measured."""
        doc: dict[str, Any] = {"name": self.name, "group": self.group, "failure": self.failure,
                               "wall_time": self.wall_time}
        if self.before is not None:
            doc["before"] = self.before.to_dict()
        if self.after is not None:
            doc["after"] = self.after.to_dict()
        if self.reconvergence_time is not None:
            doc["reconvergence_time"] = self.reconvergence_time
        if self.command is not None:
            doc["command"] = self.command
        return doc


@dataclass(frozen=True, eq=False)
class Outcome:
    """A case's result (gait before and after its first event, re-convergence time, failure)
    and its walk's record, for the figures."""

    case: Case
    result: CaseResult
    record: WalkRecord = field(repr=False)

    @property
    def limbs(self) -> tuple[str, ...]:
        """The walk's limbs, in the controller's order."""
        return self.record.limbs

    @property
    def times(self) -> np.ndarray:
        """The walk's control ticks (s)."""
        return self.record.times

    @property
    def phases(self) -> np.ndarray:
        """Each limb's phase at each tick (rad; ticks x limbs)."""
        return self.record.phases

    @property
    def body(self) -> np.ndarray:
        """The body's position at each tick (m; ticks x 3, ground truth)."""
        return self.record.body

    @property
    def normal_forces(self) -> np.ndarray:
        """Each limb's own load cell's normal force at each tick (N; ticks x limbs)."""
        return self.record.normal_forces


def run_case(case: Case) -> Outcome:
    """One walk through the pipeline (:func:`modkit.runs.pipeline.execute`), analysed before and
    after its first event (top level: it runs in workers, each compiling a design once)."""
    request = case.request
    _, compiled = process_worker().compiled(request.design, request.catalogue)
    record = execute(request, compiled).record
    lost = {l for e in request.events if isinstance(e, ev.Amputation) for l in e.limbs}
    remaining = tuple(l for l in record.limbs if l not in lost)
    t_event = ev.first_event_time(request.events)
    failure = record.failure
    before = after = reconvergence = command = None
    if t_event is not None and len(record.times) and t_event >= record.times[-1] - record.cycle:
        failure = failure or (
            f"the event at {t_event:g} s leaves less than a cycle of the {request.duration:g} s walk")
    elif len(record.times) > 10:
        if t_event is not None and t_event >= record.cycle:  # a cycle to classify
            before = summarize(record, end=t_event)
        after = summarize(record, start=t_event if t_event else None, limbs=remaining)
        failure = failure or walk_failure(record, after)
        if t_event is not None and after.convergence_time is not None:
            reconvergence = after.convergence_time - t_event
        if request.command.heading is not None:
            command = followed(after, request.command.heading)
    result = CaseResult(case.name, case.group, failure, record.wall_time, before, after, reconvergence,
                        command)
    return Outcome(case, result, record)


def run_cases(cases: Sequence[Case], workers: int | None = None, executor: Executor | None = None,
              progress: bool = False) -> list[Outcome]:
    """Every case on ``executor`` (default: a process pool of ``workers``, every core by
    default), the outcomes in the order of the cases; ``progress`` counts the walks done."""
    own = executor is None
    runner = ProcessExecutor(workers) if executor is None else executor
    outcomes: list[Outcome | None] = [None] * len(cases)
    bar = Progress(len(cases), "walks", progress)
    results = runner.map(run_case, cases)
    try:
        for done, (i, outcome) in enumerate(results, start=1):
            outcomes[i] = outcome
            bar.update(done)
    finally:
        results.close()
        if own:
            runner.close()
    return [o for o in outcomes if o is not None]


def case_document(case: Case) -> dict:
    """``case`` as a JSON-ready dict: its name, the coefficients' K, sigma and label (a
    hard-coded gait: no K, label ``fixed``), the initial phases, duration, seed, each event with
    its ``kind`` (its class name), omega, group, where it was sent and its design by its file;
    the catalogue left out (a run's versions and options name it)."""
    r = case.request
    n = len(r.coefficients.k) if r.coefficients is not None else len(r.gait.offsets)  # type: ignore[union-attr]
    return {"name": case.name, "design": str(r.design.file),  # type: ignore[union-attr]
            "k": None if r.coefficients is None else r.coefficients.k.tolist(),
            "sigma": 0.0 if r.coefficients is None else r.coefficients.sigma,
            "initial_phases": r.initial_phases(n).tolist(),
            "duration": r.duration, "seed": r.seed,
            "events": [{"kind": type(e).__name__, **asdict(e)} for e in r.events],
            "omega": r.omega,
            "coefficients": r.gait.label if r.gait is not None else r.coefficients.label,  # type: ignore[union-attr]
            "group": case.group, "heading": r.command.heading, "turn": r.command.turn}


EXPERIMENT_FILES = ("experiment.json", "report.md", "event_gait_diagram.png")  # write_experiment's


def write_experiment(folder: OutputFolder, kind: str, design: str | Path, outcomes: list[Outcome],
                     extra: dict | None = None, notes: Sequence[str] = ()) -> Path:
    """``experiment.json``, the first case's gait diagram and ``report.md`` (with ``notes``
    at its end, :func:`modkit.report.experiment_report.experiment_markdown`), in that order,
    into ``folder``."""
    from modkit.report.experiment_report import experiment_markdown
    from modkit.report.walk_figures import experiment_figure

    doc = {"format": documents.EXPERIMENT, "kind": kind, "design": design,
           "cases": [{"case": case_document(o.case), **o.result.to_dict()} for o in outcomes],
           "versions": versions(), **(extra or {})}
    folder.write_json("experiment.json", doc, finite=False)
    figure = experiment_figure(outcomes[0], folder.path_for("event_gait_diagram.png"))
    text = experiment_markdown(kind, Path(design).stem, [o.result for o in outcomes], figure.name, notes)
    return folder.write_text("report.md", text)
