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

import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path, PurePath
from typing import Any

import numpy as np

from modkit.catalogue.parts import Catalogue, load_catalogue
from modkit.design.dsl import load_design
from modkit.design.graph import Design
from modkit.io.outputs import OutputFolder
from modkit.progress import Progress
from modkit.report.tables import markdown_row, markdown_table
from modkit.runs.executor import Executor, ProcessExecutor
from modkit.runs.worker import process_worker
from modkit.sim import events as ev
from modkit.sim.learning import OMEGA, versions
from modkit.sim.steering import followed
from modkit.sim.walking import WalkSettings, WalkSummary, summarize, walk, walk_failure


@dataclass(frozen=True)
class Case:
    """One walk of an experiment: the resolved design (a design file given is read here), K
    (None: a hard-coded gait with ``initial_phases`` as its offsets), sigma, the initial phases
    (rad, limb order), the duration (s), seed, events, omega (rad/s), the coefficients' label, a
    report group, where it is sent: a ``heading`` (degrees) or a ``turn`` ("left", "right"),
    walked with the swing servos' signed shares ``swing_drive`` (limb order,
    :mod:`modkit.sim.steering`), and the part catalogue (None given: the shipped one, read here)."""

    name: str
    design: Design  # resolved: a worker needs no file
    k: tuple | None  # None: hard-coded gait
    sigma: float
    initial_phases: tuple[float, ...]
    duration: float
    seed: int = 0
    events: tuple = ()
    omega: float = OMEGA
    coefficients: str = "learned"
    group: str = ""
    heading: float | None = None
    turn: str | None = None
    swing_drive: tuple[float, ...] | None = None
    catalogue: Catalogue | None = None  # None given: the shipped catalogue, read once, here

    def __post_init__(self):
        if isinstance(self.design, (str, PurePath)):
            object.__setattr__(self, "design", load_design(self.design))
        if self.catalogue is None:
            object.__setattr__(self, "catalogue", load_catalogue())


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
    and what its walk recorded for the figures: times, phases, normal forces, body path."""

    case: Case
    result: CaseResult
    times: np.ndarray = field(repr=False)
    phases: np.ndarray = field(repr=False)
    normal_forces: np.ndarray = field(repr=False)
    body: np.ndarray = field(repr=False)
    limbs: tuple[str, ...] = ()


def run_case(case: Case) -> Outcome:
    """One walk, analysed before and after its first event (top level: it runs in workers, each
    compiling a design once)."""
    _, compiled = process_worker().compiled(case.design, case.catalogue)
    settings = WalkSettings(duration=case.duration, omega=case.omega, seed=case.seed)
    fixed = np.array(case.initial_phases) if case.k is None else None
    record = walk(compiled, None if case.k is None else np.array(case.k), case.sigma,
                  np.array(case.initial_phases), settings,
                  mode="fixed" if fixed is not None else case.coefficients,
                  fixed_offsets=fixed, events=case.events,
                  swing_drive=None if case.swing_drive is None else np.array(case.swing_drive))
    lost = {l for e in case.events if isinstance(e, ev.Amputation) for l in e.limbs}
    remaining = tuple(l for l in record.limbs if l not in lost)
    t_event = ev.first_event_time(case.events)
    failure = record.failure
    before = after = reconvergence = command = None
    if t_event is not None and len(record.times) and t_event >= record.times[-1] - record.cycle:
        failure = failure or (
            f"the event at {t_event:g} s leaves less than a cycle of the {case.duration:g} s walk")
    elif len(record.times) > 10:
        if t_event is not None and t_event >= record.cycle:  # a cycle to classify
            before = summarize(record, end=t_event)
        after = summarize(record, start=t_event if t_event else None, limbs=remaining)
        failure = failure or walk_failure(record, after)
        if t_event is not None and after.convergence_time is not None:
            reconvergence = after.convergence_time - t_event
        if case.heading is not None:
            command = followed(after, case.heading)
    result = CaseResult(case.name, case.group, failure, record.wall_time, before, after, reconvergence,
                        command)
    return Outcome(case, result, record.times, record.phases, record.normal_forces, record.body,
                   record.limbs)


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
    """``case`` as a JSON-ready dict: its design by its file, each event with its ``kind`` (its
    class name); the catalogue left out (a run's versions and options name it)."""
    d = {f.name: getattr(case, f.name) for f in fields(case) if f.name not in ("design", "catalogue")}
    d["design"] = str(case.design.file)
    d["events"] = [{"kind": type(e).__name__, **asdict(e)} for e in case.events]
    return {f.name: d[f.name] for f in fields(case) if f.name in d}


EXPERIMENT_FILES = ("experiment.json", "report.md", "event_gait_diagram.png")  # write_experiment's


def write_experiment(folder: OutputFolder, kind: str, design: str | Path, outcomes: list[Outcome],
                     extra: dict | None = None, notes: Sequence[str] = ()) -> Path:
    """``experiment.json``, the first case's gait diagram and ``report.md`` (with ``notes``
    at its end), in that order, into ``folder``."""
    from modkit.report.walk_figures import experiment_figure

    doc = {"format": "modkit-experiment/1", "kind": kind, "design": design,
           "cases": [{"case": case_document(o.case), **o.result.to_dict()} for o in outcomes],
           "versions": versions(), **(extra or {})}
    folder.write_text("experiment.json", json.dumps(doc, indent=1, default=float) + "\n")
    figure = experiment_figure(outcomes[0], folder.path_for("event_gait_diagram.png"))
    lines = [f"# modkit experiment {kind}: {Path(design).stem}", "",
             *markdown_table(["case", "gait before", "gait after", "(re)convergence s",
                              "speed cm/s", "crab angle deg", "yaw rate deg/s", "radius m"], [])]
    for o in outcomes:
        r, a = o.result, o.result.after
        radius = None if a is None else a.radius_of_curvature
        lines.append(markdown_row([r.name, r.before.gait if r.before else "-", a.gait if a else "-",
                                   "-" if r.convergence is None else f"{r.convergence:.1f}",
                                   f"{(a.speed if a else 0) * 100:.2f}",
                                   f"{a.crab_angle:+.1f}" if a else "-", f"{a.yaw_rate:+.1f}" if a else "-",
                                   "inf" if radius is None or math.isinf(radius) else f"{radius:.1f}"])
                     + (f" stopped: {r.failure}" if r.failure else ""))
    lines += ["", f"![gait diagram]({figure.name})", "", *notes]
    return folder.write_text("report.md", "\n".join(lines) + "\n")
