"""Benchmark: wall time of twitch learning and of the learn-and-walk pipeline.

    python benchmarks/pipeline_time.py [--designs quadruped hexapod] [--walk 60] [--repeat 3]

For each design: ``learn`` (the paper's protocol, 5 cycles) and ``run`` without
the video (compile + learn + walk), the simulated time each covers, the
real-time factor, and the ratio to stepping the same MuJoCo model the same
number of physics steps with no controller, sensors read or Python in the
loop (the robot standing still), and, for learning, to replaying the same
twitching physics alone. Each time is the best of ``--repeat`` runs: on a
shared virtual machine single runs vary by about +-30 %, and the best is the
one least disturbed. Not a test: nothing here asserts on time. Run it on an
idle machine; it uses one core.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

import modkit
from modkit.sim.learning import learn, learning_settings
from modkit.sim.runtime import RuntimeSettings, Simulation
from modkit.sim.walking import WalkSettings, walk


def best_of(repeat: int, run):
    """(seconds, result) of the fastest of ``repeat`` calls of ``run()``."""
    best = None
    for _ in range(repeat):
        start = time.perf_counter()
        result = run()
        elapsed = time.perf_counter() - start
        if best is None or elapsed < best[0]:
            best = (elapsed, result)
    return best


def bare_stepping(compiled, duration: float, settings: RuntimeSettings = RuntimeSettings()) -> float:
    """Seconds to step the runtime's model through ``duration`` simulated seconds with constant
    controls (at the runtime's timestep, which divides the control period)."""
    sim = Simulation(compiled, settings)
    m, d = sim.model, sim.data
    n_steps = round(duration / m.opt.timestep)
    start = time.perf_counter()
    mujoco.mj_step(m, d, nstep=n_steps)
    return time.perf_counter() - start


def replayed_twitching(compiled) -> tuple[float, float]:
    """Seconds to step the same twitching (the routine's targets and compliance, computed
    beforehand) with ``mj_step(nstep=10)`` per tick: the physics alone, without sensing,
    filtering or the controller. Returns (seconds, simulated seconds)."""
    from modkit.controller.probing import TwitchRoutine
    from modkit.controller.twitch import TwitchProtocol
    sim = Simulation(compiled, learning_settings())
    routine = TwitchRoutine(TwitchProtocol(), sim.n_motors)
    frame = sim.reset()
    plan = []
    while not routine.done:
        plan.append((routine.step(frame), routine.settings))
    sim.reset()
    start = time.perf_counter()
    for targets, compliance in plan:
        sim._set_targets(targets, compliance)
        mujoco.mj_step(sim.model, sim.data, nstep=sim.substeps)
    return time.perf_counter() - start, sim.time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", nargs="+", default=["quadruped", "hexapod"])
    ap.add_argument("--walk", type=float, default=60.0, help="seconds of walking")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each measurement; the best counts")
    args = ap.parse_args()
    print(f"modkit {modkit.__version__}, MuJoCo {mujoco.__version__}")
    print(f"{'design':>10} {'stage':>6} {'sim s':>7} {'wall s':>7} {'x real':>7} {'bare s':>7} {'/ bare':>7}")
    for name in args.designs:
        t0 = time.perf_counter()
        compiled = modkit.compile_design(name if name.endswith(".yaml") else
                                         modkit.shipped.shipped_designs()[name])
        t_compile = time.perf_counter() - t0
        t_learn, result = best_of(args.repeat, lambda: learn(compiled, record_history=False))
        bare = min(bare_stepping(compiled, result.simulated_time, learning_settings())
                   for _ in range(args.repeat))
        print(f"{name:>10} {'learn':>6} {result.simulated_time:7.1f} {t_learn:7.2f} "
              f"{result.simulated_time / t_learn:7.1f} {bare:7.2f} {t_learn / bare:7.2f}")
        replay = min(replayed_twitching(compiled)[0] for _ in range(args.repeat))
        print(f"{name:>10} {'':>6} {'':>7} {'':>7} {'':>7} {replay:7.2f} {t_learn / replay:7.2f}"
              "   (against replaying the same twitching physics only)")
        t_walk, record = best_of(args.repeat, lambda: walk(
            compiled, result.k, result.sigma, np.zeros(len(result.limbs)), WalkSettings(duration=args.walk)))
        bare_walk = min(bare_stepping(compiled, args.walk) for _ in range(args.repeat))
        print(f"{name:>10} {'walk':>6} {args.walk:7.1f} {t_walk:7.2f} {args.walk / t_walk:7.1f} "
              f"{bare_walk:7.2f} {t_walk / bare_walk:7.2f}")
        total = t_compile + t_learn + t_walk
        sim_total = result.simulated_time + args.walk
        print(f"{name:>10} {'run':>6} {sim_total:7.1f} {total:7.2f} {sim_total / total:7.1f} "
              f"{bare + bare_walk:7.2f} {total / (bare + bare_walk):7.2f}   (compile {t_compile:.2f} s,"
              f" no video; gait {record.failure or 'ok'})")


if __name__ == "__main__":
    import modkit.shipped  # noqa: F401

    main()
