"""Benchmark: wall time of a 20-run experiment on 1 and on 2 worker processes.

    python benchmarks/experiment_workers.py [--design quadruped] [--runs 20] [--duration 60]

Twenty walks from seeded random initial phases with the learned K (learning is
done once, before the timing). Not a test: nothing here asserts on time.
"""

from __future__ import annotations

import argparse
import time

import modkit
from modkit.runs.experiments import Case, run_cases
from modkit.runs.request import Coefficients, RunRequest, random_phases
from modkit.shipped import shipped_designs
from modkit.sim.learning import learn


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default="quadruped")
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    path = str(shipped_designs()[args.design])
    compiled = modkit.compile_design(path)
    learning = learn(compiled, record_history=False)
    n = len(learning.limbs)
    cases = [Case(f"random {i}", RunRequest(path, seed=i, duration=args.duration,
                                            start=tuple(random_phases(i, n)),
                                            coefficients=Coefficients.learned(learning)))
             for i in range(args.runs)]
    times = {}
    for workers in (1, 2):
        start = time.perf_counter()
        outcomes = run_cases(cases, workers)
        times[workers] = time.perf_counter() - start
        gaits = {}
        for o in outcomes:
            g = o.result.after.gait if o.result.after is not None else f"stopped: {o.result.failure}"
            gaits[g] = gaits.get(g, 0) + 1
        print(f"{workers} worker(s): {times[workers]:6.1f} s for {args.runs} walks of "
              f"{args.duration:g} s ({args.design}); gaits {gaits}")
    print(f"speed-up 1 -> 2 workers: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    main()
