"""Benchmark: a sweep's runs on 1 and 2 workers, on the process pool and on a local Ray.

    python benchmarks/sweep_scaling.py [--design quadruped] [--runs 8] [--duration 20] [--cycles 5]
                                       [--repeat 1]

Times ``--runs`` runs of one design (seeds 0 .. runs-1; each compiles, learns by twitching and
walks, as ``modkit sweep`` runs them, without the files) on the process pool and on Ray, with
1 and 2 workers, and prints the speed-up from 1 to 2 workers on each, Ray's overhead per run
against the pool with as many workers, what starting Ray costs once per session (``ray.init``
and its workers' first imports, left out of the runs' times), and whether every executor gave
the same results to the last bit. The median of ``--repeat`` timings of each. Needs Ray
(``pip install 'modkit[cluster]'``). Not a test: nothing here asserts on time.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from modkit.runs.executor import Executor, ProcessExecutor, RayExecutor
from modkit.runs.sweep import RunSettings, Sweep, plan, run_record
from modkit.shipped import resolve_design


def _imported(_: int) -> int:
    """A Ray worker's first task: modkit's run layers imported (as every run needs); its pid."""
    import modkit.runs.worker  # noqa: F401

    time.sleep(0.2)  # long enough for the other worker to take the next task
    return os.getpid()


def timed(executor: Executor, runs) -> tuple[float, list[dict]]:
    """Seconds to run every run on ``executor``, and the records in the runs' order."""
    records: list = [None] * len(runs)
    start = time.perf_counter()
    for i, record in executor.map(run_record, runs):
        records[i] = record
    return time.perf_counter() - start, records


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default="quadruped")
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--cycles", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    import ray

    runs = plan(Sweep(resolve_design(args.design), (), args.runs,
                      RunSettings(duration=args.duration, cycles=args.cycles)))
    print(f"{args.runs} runs of {args.design} (twitching {args.cycles} cycles per direction, walks of "
          f"{args.duration:g} s); load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    times: dict[tuple[str, int], float] = {}
    results: dict[tuple[str, int], list[dict]] = {}

    def measure(name: str, make) -> None:
        for workers in (1, 2):
            seconds = []
            for _ in range(args.repeat):
                t, records = timed(make(workers), runs)
                seconds.append(t)
            times[name, workers] = statistics.median(seconds)
            results[name, workers] = [r["row"] for r in records]
            print(f"{name:<4} {workers} worker{'s' if workers > 1 else ' '}: {times[name, workers]:6.1f} s, "
                  f"{times[name, workers] / args.runs:5.2f} s a run", flush=True)

    measure("pool", ProcessExecutor)  # first: a pool forked from a process holding Ray inherits its threads
    start = time.perf_counter()
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    started = time.perf_counter() - start
    warm = RayExecutor(2)
    pids: set[int] = set()
    while len(pids) < 2:
        pids |= {pid for _, pid in warm.map(_imported, [0, 1])}
    warmed = time.perf_counter() - start - started
    measure("ray", RayExecutor)
    ray.shutdown()
    for name in ("pool", "ray"):
        print(f"speed-up 1 -> 2 workers, {name}: {times[name, 1] / times[name, 2]:.2f}x (goal >= 1.8x)")
    for workers in (1, 2):
        over = times["ray", workers] / times["pool", workers] - 1
        print(f"Ray's overhead per run against the pool, {workers} worker{'s' if workers > 1 else ''}: "
              f"{100 * over:+.1f} % ({(times['ray', workers] - times['pool', workers]) / args.runs:+.3f} s a "
              "run; goal <= 10 %)")
    print(f"starting Ray, once a session: ray.init {started:.1f} s, its 2 workers' first imports "
          f"{warmed:.1f} s")
    same = all(rows == results["pool", 1] for rows in results.values())
    print("results identical on every executor, to the last bit: " + ("yes" if same else "NO"))


if __name__ == "__main__":
    main()
