"""Benchmark: what each kind of run costs, as a ratio to the bare physics it steps.

    python benchmarks/performance.py [--designs quadruped hexapod] [--repeat 5] [--runs 100]
                                     [--threads 2] [--revolve2-python PATH] [--markdown]

"Bare" is MuJoCo alone stepping the very physics of the run: the controls the run applied,
tick by tick (each servo's target and compliance, the gearbox friction), replayed through
``Simulation.actuate`` with nothing sensed, no controller and no bookkeeping. The replay is
checked to end in the run's state to the last bit, so the two step the same states. For
comparison each stage is also measured against "standing": the same model stepped as long
with the servos held at the neutral pose, which is cheaper physics (no contacts made and
broken): the reference of the issue that asked for this benchmark.

Rows, each the median of ``--repeat`` runs, measured and replayed in turn; each ratio is the
median of the repeats' own ratios, a run over the bare physics stepped just before or after it
(the project's VM changes speed by a quarter and more within minutes: that cancels out of a pair
measured seconds apart, not out of two medians measured minutes apart):

* ``learn``: twitch learning (the robots' protocol) against its replay;
* ``walk``: a 60 s walk with the learned K from phases 0 against its replay;
* ``process``: a whole ``modkit run DESIGN --no-video`` (a new Python process, into a
  temporary folder) against the replay of its learning and walk;
* ``worker``: ``--runs`` runs (seeds 0, 1, ...) of the first design in one
  :class:`modkit.runs.worker.Worker`, on one thread and on ``--threads``, against that many
  times the replay of the seed-0 run (learn + walk);
* with ``--revolve2-python`` (a Python with revolve2 installed, never a dependency of modkit),
  revolve2's spider through ``benchmarks/revolve2_spider.py`` beside modkit's quadruped; the
  whole processes (revolve2's spider, ``modkit walk`` of 60 s) run in turn, pair by pair.

Not a test: nothing asserts on time. About 15 minutes with the defaults on 2 cores; run it on
an idle machine (``--runs 10`` for a quicker look).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

import modkit
import modkit.shipped
from modkit.design.dsl import load_design
from modkit.runs.request import RunRequest
from modkit.runs.worker import Worker
from modkit.sim import runtime
from modkit.sim.learning import learn, learning_settings
from modkit.sim.runtime import RuntimeSettings, Simulation
from modkit.sim.walking import WalkSettings, walk

WALK_SECONDS = 60.0


class Recorder:
    """While active, keeps every (targets, compliance) that any Simulation steps its physics
    with (``Simulation.actuate``, which ``step`` and ``step_normal_forces`` call)."""

    def __init__(self):
        self.controls: list[tuple[np.ndarray, tuple | None]] = []
        self.sim: Simulation | None = None  # the last simulation stepped
        self._actuate = Simulation.actuate

    def __enter__(self):
        recorder, actuate = self, self._actuate

        def recording(sim, targets, compliance=None):
            recorder.controls.append((np.array(targets, dtype=float), compliance))
            recorder.sim = sim
            return actuate(sim, targets, compliance)

        Simulation.actuate = recording
        return self

    def __exit__(self, *exc):
        Simulation.actuate = self._actuate


def replay(compiled, settings: RuntimeSettings, controls) -> tuple[float, np.ndarray]:
    """(seconds, final qpos) of stepping ``controls`` through ``Simulation.actuate`` alone."""
    sim = Simulation(compiled, settings)
    actuate = sim.actuate
    start = time.perf_counter()
    for targets, compliance in controls:
        actuate(targets, compliance)
    return time.perf_counter() - start, sim.data.qpos.copy()


def standing(compiled, settings: RuntimeSettings, ticks: int) -> float:
    """Seconds to step ``ticks`` control periods with the servos held at 0."""
    sim = Simulation(compiled, settings)
    n = ticks * sim.substeps
    start = time.perf_counter()
    mujoco.mj_step(sim.model, sim.data, nstep=n)
    return time.perf_counter() - start


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def measure_stage(name, compiled, settings, run, repeat: int) -> dict:
    """Median wall time of ``run()`` (which makes one Simulation with ``settings``), of the replay
    of its controls, and of standing as long; the replay checked against the run's end state."""
    with Recorder() as rec:
        run()
    controls = rec.controls
    assert rec.sim is not None
    reference = rec.sim.data.qpos.copy()  # where the run ended
    runs, replays, stands = [], [], []
    for _ in range(repeat):
        runs.append(timed(run)[0])
        seconds, qpos = replay(compiled, settings, controls)
        if not np.array_equal(qpos, reference):
            raise SystemExit(f"{name}: the replay did not end in the run's state: not the same physics")
        replays.append(seconds)
        stands.append(standing(compiled, settings, len(controls)))
    return {"stage": name, "ticks": len(controls), "run": statistics.median(runs),
            "bare": statistics.median(replays), "standing": statistics.median(stands),
            "ratio": paired(runs, replays), "standing_ratio": paired(runs, stands),
            "replay": lambda: replay(compiled, settings, controls)[0]}


def paired(seconds: list[float], bare: list[float]) -> float:
    """The median of each repeat's own ratio, a run over the bare physics measured just before or
    after it: the VM's speed drifts by a quarter and more within minutes, and cancels out of a
    pair measured seconds apart, not out of two medians."""
    return statistics.median(a / b for a, b in zip(seconds, bare))


def process_seconds(argv: list[str], repeat: int, bare=None, warm_up: bool = True) -> dict:
    """Median seconds of ``python -m modkit ARGV --no-video --quiet -o TMP`` as a new process,
    into a new temporary folder each time; with ``bare`` (a callable that steps the process's
    bare physics and returns its seconds), each process measured right after its bare physics,
    and the median of their ratios. ``warm_up``: a first process, not counted, writes the
    bytecode."""
    # as an installed modkit starts, from compiled bytecode: a checkout run with
    # PYTHONDONTWRITEBYTECODE set compiles every module again in every process (0.2 s)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    times, bares = [], []
    first = 1 if warm_up else 0
    for i in range(repeat + first):
        if bare is not None and i >= first:
            bares.append(bare())
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "modkit", *argv, "--no-video", "--quiet",
                            "-o", str(Path(tmp) / "out")], check=True, stdout=subprocess.DEVNULL, env=env)
            times.append(time.perf_counter() - start)
    times = times[first:]
    return {"seconds": statistics.median(times), "times": times,
            **({"bare": statistics.median(bares), "ratio": paired(times, bares)} if bares else {})}


def whole_process(design: str, repeat: int, bare) -> dict:
    """``modkit run DESIGN --no-video`` as a new process, each against ``bare()`` just before it."""
    return process_seconds(["run", design], repeat, bare)


def worker_runs(design: str, runs: int, threads: int) -> float:
    """Seconds for ``runs`` runs (seeds 0 ...) in one fresh Worker on ``threads`` threads."""
    worker = Worker()
    requests = [RunRequest(design, seed=s, duration=WALK_SECONDS) for s in range(runs)]
    return timed(lambda: worker.run_many(requests, threads=threads))[0]


def revolve2(python: str, repeat: int, coefficients: Path, design: str) -> dict:
    """revolve2's spider measured by benchmarks/revolve2_spider.py under ``python``, and its
    whole process side by side with modkit's ``modkit walk DESIGN --coefficients FILE
    --no-video`` (60 s): the two processes in turn, ``repeat`` times, with the median of each
    pair's ratio (revolve2's over modkit's)."""
    script = str(Path(__file__).with_name("revolve2_spider.py"))
    doc = json.loads(subprocess.run([python, script, "--repeat", str(repeat)], check=True,
                                    capture_output=True, text=True).stdout)
    theirs, mine = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([python, script, "--whole-process"], check=True, capture_output=True)
        theirs.append(time.perf_counter() - start)
        mine.append(process_seconds(["walk", design, "--coefficients", str(coefficients)], 1,
                                    warm_up=False)["seconds"])
    doc["whole_process"] = statistics.median(theirs)
    doc["modkit_whole_process"] = statistics.median(mine)
    doc["whole_process_ratio"] = paired(theirs, mine)
    return doc


def rows_of(args) -> list[list[str]]:
    designs = modkit.shipped.shipped_designs()
    rows: list[list[str]] = []

    def row(what, seconds, bare, standing=None, bar=None, ratio=None, standing_ratio=None):
        """A row; ``ratio`` (and ``standing_ratio``): the median of the repeats' own ratios, where
        each was measured beside its bare physics."""
        ratio = seconds / bare if ratio is None else ratio
        if standing is not None and standing_ratio is None:
            standing_ratio = seconds / standing
        rows.append([what, f"{seconds:.2f}", f"{bare:.2f}", f"{ratio:.2f}",
                     "" if standing_ratio is None else f"{standing_ratio:.2f}", bar or ""])
        print(" | ".join(rows[-1]), flush=True)

    first = None
    for name in args.designs:
        path = str(designs[name])
        compiled = modkit.compile_design(path)
        learned = learn(compiled, record_history=False)
        stage = measure_stage(f"{name} learn", compiled, learning_settings(),
                              lambda: learn(compiled, record_history=False), args.repeat)
        row(f"{name}: learning, {learned.simulated_time:.0f} s simulated", stage["run"], stage["bare"],
            stage["standing"], "<= 1.1", stage["ratio"], stage["standing_ratio"])
        phases = np.zeros(len(learned.limbs))
        walked = measure_stage(f"{name} walk", compiled, RuntimeSettings(),
                               lambda: walk(compiled, learned.k, learned.sigma, phases,
                                            WalkSettings(duration=WALK_SECONDS)), args.repeat)
        row(f"{name}: walk, {WALK_SECONDS:.0f} s", walked["run"], walked["bare"], walked["standing"],
            "<= 1.2", walked["ratio"], walked["standing_ratio"])
        bare_run = stage["bare"] + walked["bare"]
        process = whole_process(path, args.repeat, lambda s=stage, w=walked: s["replay"]() + w["replay"]())
        row(f"{name}: `modkit run --no-video`, whole process", process["seconds"], process["bare"],
            stage["standing"] + walked["standing"], "<= 1.6" if name == "quadruped" else None,
            process["ratio"])
        if first is None:
            first = (name, path, bare_run, walked, learned, compiled)
    assert first is not None
    name, path, bare_run, walked, learned, compiled = first
    if args.runs:
        for threads in sorted({1, args.threads}):
            seconds = worker_runs(path, args.runs, threads)
            row(f"{name}: {args.runs} runs in one worker, {threads} thread{'s' * (threads > 1)}",
                seconds, args.runs * bare_run, None, "<= 1.2")
    if args.revolve2_python:
        with tempfile.TemporaryDirectory() as tmp:
            coefficients = Path(tmp) / "k.json"
            coefficients.write_text(json.dumps({"k": learned.k.tolist(), "sigma": learned.sigma,
                                                "limbs": list(learned.limbs)}))
            r2 = revolve2(args.revolve2_python, args.repeat, coefficients, path)
        design = load_design(path)
        modkit.compile_design(design)
        compile_warm = statistics.median(timed(lambda: modkit.compile_design(design))[0]
                                         for _ in range(max(5, args.repeat)))
        print(f"\nrevolve2 {r2['revolve2']} (MuJoCo {r2['mujoco']}, {r2['integrator']}, "
              f"{1000 * r2['timestep_s']:g} ms steps, CPG at {r2['control_hz']} Hz) against modkit "
              f"{modkit.__version__} (MuJoCo {mujoco.__version__}, "
              f"{mujoco.mjtIntegrator(compiled.model.opt.integrator).name}, "
              f"{1000 * runtime.Simulation(compiled).model.opt.timestep:g} ms steps, 50 Hz)")
        comparison = [
            ("60 s walk, simulation only", walked["run"], r2["simulate"]),
            ("60 s walk, whole process", r2["modkit_whole_process"], r2["whole_process"],
             r2["whole_process_ratio"]),
            ("design to MuJoCo model, warm", compile_warm, r2["to_model"]),
        ]
        for what, mine, theirs, *ratio in comparison:
            rows.append([f"vs revolve2: {what}", f"{mine:.3f}", f"{theirs:.3f}",
                         f"{ratio[0] if ratio else theirs / mine:.2f}x", "", "revolve2 / modkit"])
            print(" | ".join(rows[-1]), flush=True)
        loops = walked["ratio"]
        rows.append(["vs revolve2: the loop over its own bare stepping", f"{loops:.2f}",
                     f"{r2['simulate_over_bare']:.2f}", "", "", "modkit, revolve2"])
        print(" | ".join(rows[-1]), flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", nargs="+", default=["quadruped", "hexapod"],
                    help="shipped designs to measure (the first also for the worker rows)")
    ap.add_argument("--repeat", type=int, default=5, help="runs of each measurement; the median counts")
    ap.add_argument("--runs", type=int, default=100, help="runs in one worker (0: none)")
    ap.add_argument("--threads", type=int, default=2, help="threads of the second worker row")
    ap.add_argument("--revolve2-python", help="a Python with revolve2 installed, to compare with")
    ap.add_argument("--markdown", action="store_true", help="print the table as markdown at the end")
    args = ap.parse_args()
    print(f"modkit {modkit.__version__}, MuJoCo {mujoco.__version__}, numpy {np.__version__}, "
          f"Python {sys.version.split()[0]}")
    header = ["what", "modkit s", "bare s", "/ bare", "/ standing", "goal"]
    print(" | ".join(header))
    rows = rows_of(args)
    if args.markdown:
        print("\n| " + " | ".join(header) + " |\n|" + "---|" * len(header))
        for r in rows:
            print("| " + " | ".join(r) + " |")


if __name__ == "__main__":
    main()
