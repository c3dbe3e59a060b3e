"""Robustness experiments (paper IV-B, V-B), run as independent walks in a process pool.

An experiment is a list of :class:`Case`: one walk each, fixed by its own seed,
with its coefficients, initial phases and events. The twitching is learned once
and its K shared by all cases. Each case reports the gait before and after its
event, the re-convergence time, speed and curvature.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from modkit.export.compiler import compile_design
from modkit.io.outputs import OutputFolder
from modkit.report.tables import markdown_row, markdown_table
from modkit.sim import events as ev
from modkit.sim.learning import OMEGA, versions
from modkit.sim.walking import WalkSettings, summarize, walk, walk_failure


@dataclass(frozen=True)
class Case:
    """One walk of an experiment: the design file, K (None: a hard-coded gait with
    ``initial_phases`` as its offsets), sigma, the initial phases (rad, limb order), the
    duration (s), seed, events, omega (rad/s), the coefficients' label and a report group."""

    name: str
    design: str  # a design file
    k: tuple | None  # None: hard-coded gait
    sigma: float
    initial_phases: tuple[float, ...]
    duration: float
    seed: int = 0
    events: tuple = ()
    omega: float = OMEGA
    coefficients: str = "learned"
    group: str = ""


@dataclass(frozen=True, eq=False)
class Outcome:
    """A case's result (gait before and after its first event, re-convergence time, failure)
    and what its walk recorded for the figures: times, phases, normal forces, body path."""

    case: Case
    result: dict
    times: np.ndarray = field(repr=False)
    phases: np.ndarray = field(repr=False)
    normal_forces: np.ndarray = field(repr=False)
    body: np.ndarray = field(repr=False)
    limbs: tuple[str, ...] = ()


@lru_cache(maxsize=8)
def _compiled(design: str):
    return compile_design(design)


def run_case(case: Case) -> Outcome:
    """One walk, analysed before and after its first event (top level: it runs in workers)."""
    compiled = _compiled(case.design)
    settings = WalkSettings(duration=case.duration, omega=case.omega, seed=case.seed)
    fixed = np.array(case.initial_phases) if case.k is None else None
    record = walk(compiled, None if case.k is None else np.array(case.k), case.sigma,
                  np.array(case.initial_phases), settings,
                  mode="fixed" if fixed is not None else case.coefficients,
                  fixed_offsets=fixed, events=case.events)
    lost = {l for e in case.events if isinstance(e, ev.Amputation) for l in e.limbs}
    remaining = tuple(l for l in record.limbs if l not in lost)
    t_event = ev.first_event_time(case.events)
    result: dict[str, Any] = {"name": case.name, "group": case.group, "failure": record.failure,
                              "wall_time": record.wall_time}
    if t_event is not None and len(record.times) and t_event >= record.times[-1] - record.cycle:
        result["failure"] = result["failure"] or (
            f"the event at {t_event:g} s leaves less than a cycle of the {case.duration:g} s walk")
    elif len(record.times) > 10:
        if t_event is not None and t_event >= record.cycle:  # a cycle to classify
            before = summarize(record, end=t_event)
            result["before"] = before.to_dict()
        after = summarize(record, start=t_event if t_event else None, limbs=remaining)
        result["after"] = after.to_dict()
        result["failure"] = result["failure"] or walk_failure(record, after)
        if t_event is not None and after.convergence_time is not None:
            result["reconvergence_time"] = after.convergence_time - t_event
    return Outcome(case, result, record.times, record.phases, record.normal_forces, record.body,
                   record.limbs)


def run_cases(cases: list[Case], workers: int | None = None) -> list[Outcome]:
    """Every case, on ``workers`` processes (default: every core), in the order given."""
    workers = workers or os.cpu_count() or 1
    if workers == 1 or len(cases) == 1:
        return [run_case(c) for c in cases]
    pool = multiprocessing.Pool(min(workers, len(cases)), initializer=_ignore_interrupts)
    try:
        outcomes = pool.map(run_case, cases, chunksize=1)
    except BaseException:  # Ctrl-C or SIGTERM in the parent: stop the workers, now
        pool.terminate()
        raise
    finally:
        pool.close()
        pool.join()
    return outcomes


def _ignore_interrupts() -> None:
    """Workers leave Ctrl-C and SIGTERM to the parent, which stops them (no tracebacks)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def case_document(case: Case) -> dict:
    """``case`` as a JSON-ready dict, each event with its ``kind`` (its class name)."""
    d = asdict(case)
    d["events"] = [{"kind": type(e).__name__, **asdict(e)} for e in case.events]
    return d


def write_experiment(folder: OutputFolder, kind: str, design: str, outcomes: list[Outcome],
                     extra: dict | None = None, notes: Sequence[str] = ()) -> Path:
    """``experiment.json``, the first case's gait diagram and ``report.md`` (with ``notes``
    at its end), in that order, into ``folder``."""
    from modkit.report.walk_figures import experiment_figure

    doc = {"format": "modkit-experiment/1", "kind": kind, "design": design,
           "cases": [{"case": case_document(o.case), **o.result} for o in outcomes],
           "versions": versions(), **(extra or {})}
    folder.write_text("experiment.json", json.dumps(doc, indent=1, default=float) + "\n")
    figure = experiment_figure(outcomes[0], folder.path_for("event_gait_diagram.png"))
    lines = [f"# modkit experiment {kind}: {Path(design).stem}", "",
             *markdown_table(["case", "gait before", "gait after", "(re)convergence s",
                              "speed cm/s", "radius m"], [])]
    for o in outcomes:
        r = o.result
        b, a = r.get("before"), r.get("after", {})
        conv = r.get("reconvergence_time", a.get("convergence_time"))
        radius = a.get("radius_of_curvature")
        lines.append(markdown_row([r["name"], b["gait"] if b else "-", a.get("gait", "-"),
                                   "-" if conv is None else f"{conv:.1f}",
                                   f"{a.get('speed', 0) * 100:.2f}",
                                   "inf" if radius is None else f"{radius:.1f}"])
                     + (f" stopped: {r['failure']}" if r["failure"] else ""))
    lines += ["", f"![gait diagram]({figure.name})", "", *notes]
    return folder.write_text("report.md", "\n".join(lines) + "\n")
