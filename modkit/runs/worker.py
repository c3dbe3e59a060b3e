"""Many runs in one process: imports, catalogues and compiled models kept warm.

A :class:`Worker` compiles each design once, keyed by the digest of the resolved design and
its catalogue (:mod:`modkit.digest`), and then learns and walks as often as asked, without
writing files: what a sweep of many designs or seeds needs (:mod:`modkit.runs.sweep`; each
process an executor starts keeps one, :func:`process_worker`). :meth:`Worker.run_many` runs its
requests on several threads: each run steps MuJoCo models and data of its own, and MuJoCo
lets other threads go on while it steps, so on a machine of two cores two runs go at once.
A run's result is the same bit for bit on any thread, and the same as ``modkit run``'s.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from modkit.catalogue.parts import Catalogue, load_catalogue
from modkit.design.dsl import load_design
from modkit.design.graph import Design
from modkit.digest import digest
from modkit.export.compiler import CompiledRobot, compile_design
from modkit.runs.pipeline import execute
from modkit.runs.request import RunRequest


@dataclass(frozen=True, eq=False)
class RunResult:
    """What a run learned and how it walked: K and sigma (eq. (8) and section IV), the walk's
    summary as a dict (or None when it failed) and why it failed; the digest of the compiled
    design, the simulated and wall seconds of each stage, and the digest of the walk's record
    (:func:`modkit.runs.pipeline.record_digest`: equal for two runs that walked alike)."""

    design: str
    digest: str
    seed: int
    k: np.ndarray
    sigma: float
    summary: dict | None
    failure: str | None
    simulated: dict = field(default_factory=dict)  # stage -> simulated s
    wall: dict = field(default_factory=dict)  # stage -> wall s
    record_digest: str = ""  # of the walk's record (modkit.runs.pipeline.record_digest)


class Worker:
    """Runs :class:`RunRequest` s, compiling each distinct design once (kept for the worker's
    life, at most ``max_models`` of them, the oldest forgotten first)."""

    def __init__(self, max_models: int = 64):
        self.max_models = max_models
        self._models: dict[str, CompiledRobot] = {}
        self._lock = threading.Lock()
        self.compiles = 0  # how many designs this worker compiled

    def compiled(self, design: str | Path | Design,
                 catalogue: str | Path | Catalogue | None = None) -> tuple[str, CompiledRobot]:
        """(digest, compiled robot) of ``design`` with ``catalogue`` (a folder, or one read
        already; None: the shipped one), compiled the first time."""
        resolved = design if isinstance(design, Design) else load_design(design)
        parts = catalogue if isinstance(catalogue, Catalogue) else load_catalogue(catalogue)
        printed = parts.printed_parts(p.part_type for p in resolved.parts)
        key = digest(resolved, resolved.file, parts, *((printed,) if printed else ()))
        with self._lock:
            hit = self._models.get(key)
            if hit is None:
                hit = compile_design(resolved, parts)
                self.compiles += 1
                self._models[key] = hit
                while len(self._models) > self.max_models:
                    self._models.pop(next(iter(self._models)))
        return key, hit

    def run(self, request: RunRequest) -> RunResult:
        """Compile (once), learn by twitching and walk as the request says, through the one
        pipeline (:func:`modkit.runs.pipeline.execute`), as ``modkit run`` does."""
        start = time.perf_counter()
        key, compiled = self.compiled(request.design, request.catalogue)
        compiled_at = time.perf_counter()
        outcome = execute(request, compiled)
        k = outcome.coefficients.k if outcome.coefficients is not None else np.zeros((0, 0))
        return RunResult(compiled.name, key, request.seed, k,
                         float(outcome.coefficients.sigma) if outcome.coefficients else 0.0,
                         None if outcome.summary is None else outcome.summary.to_dict(), outcome.failure,
                         outcome.simulated, {"compile": compiled_at - start, **outcome.wall},
                         outcome.record_digest)

    def run_many(self, requests: Sequence[RunRequest], threads: int = 1) -> list[RunResult]:
        """Every request, in the order given, on ``threads`` threads."""
        if threads <= 1 or len(requests) <= 1:
            return [self.run(r) for r in requests]
        for r in requests:  # compiled here first: one thread each would compile it again
            self.compiled(r.design, r.catalogue)
        with ThreadPoolExecutor(max_workers=threads) as pool:
            return list(pool.map(self.run, requests))


_PROCESS_WORKER: Worker | None = None


def process_worker() -> Worker:
    """This process's own :class:`Worker`, made the first time: the tasks an executor runs in a
    worker process compile each design once there, whatever task asks for it."""
    global _PROCESS_WORKER
    if _PROCESS_WORKER is None:
        _PROCESS_WORKER = Worker()
    return _PROCESS_WORKER
