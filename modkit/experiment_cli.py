"""``modkit experiment KIND DESIGN``: build the cases of one experiment kind and run them."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from . import events as ev
from .experiments import Case, run_cases, write_experiment
from .pipeline import RunError, coefficients, initial_phases

KINDS = ("init", "push", "block", "load", "sensor-loss", "amputate", "sweep")
DIRECTIONS = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "-x": (-1, 0, 0), "-y": (0, -1, 0)}


def add_arguments(s: argparse.ArgumentParser) -> None:
    s.add_argument("kind", choices=KINDS, help="what to test")
    s.add_argument("design")
    from .cli import _number

    s.add_argument("--duration", type=_number(float, 1.0), default=60.0,
                   help="seconds per walk (default 60)")
    s.add_argument("--seed", type=_number(int, 0), default=0)
    s.add_argument("--coefficients", default="learned", metavar="learned|simple|FILE")
    s.add_argument("--workers", type=_number(int, 1), default=None,
                   help="processes (default: every core)")
    s.add_argument("-o", "--output", metavar="DIR", help="folder (default runs/<name>-<kind>)")
    s.add_argument("--runs", type=_number(int, 0), default=10, help="init: random initial phase sets")
    s.add_argument("--phases", action="append", default=[], metavar="PHASES",
                   help="init: also these phases (zero, trot, tripod, bipod or radians); repeatable")
    s.add_argument("--at", type=float, default=30.0, help="time of the event, s (default 30)")
    s.add_argument("--for", dest="length", type=float, default=3.0, metavar="S",
                   help="push/block: how long, s (default 3; push default 0.3)")
    s.add_argument("--force", type=float, default=10.0, help="push: newtons (default 10)")
    s.add_argument("--direction", choices=tuple(DIRECTIONS), default="y", help="push direction")
    s.add_argument("--mass", type=_number(float, 0.0), default=0.2, help="load: kg added to the body")
    s.add_argument("--limbs", default="", help="block/sensor-loss/amputate: comma-separated labels")
    s.add_argument("--keep-each", action="store_true",
                   help="sensor-loss: one walk per limb keeping only its load cell (Table II)")
    s.add_argument("--omega", default="1.571,3.142,6.283", help="sweep: omega values, rad/s")
    s.add_argument("--sigma-scale", default="0.5,1,2", help="sweep: multiples of sigma")


def build_cases(args, compiled, learning) -> list[Case]:
    labels = tuple(l.label for l in compiled.limb_map.limbs)
    K, sigma, label = coefficients(args.coefficients, compiled, learning)
    k = tuple(map(tuple, np.asarray(K)))
    design = str(compiled.robot.design.file)
    zero = tuple(np.zeros(len(labels)))
    base = dict(design=design, k=k, sigma=sigma, duration=args.duration, seed=args.seed,
                coefficients=label)
    limbs = tuple(x for x in args.limbs.split(",") if x)
    bad = [l for l in limbs if l not in labels]
    if bad:
        raise RunError(f"--limbs: no limb {', '.join(bad)}; {compiled.name} has {', '.join(labels)}")
    kind = args.kind
    if kind == "init":
        cases = [Case(f"given {p}", initial_phases=tuple(initial_phases(p, labels, args.seed)), **base)
                 for p in args.phases]
        cases += [Case(f"random {i}", initial_phases=tuple(initial_phases("random", labels, args.seed + i)),
                       **{**base, "seed": args.seed + i}) for i in range(args.runs)]
        return cases
    if kind == "push":
        length = args.length if args.length != 3.0 else 0.3
        force = tuple(args.force * np.array(DIRECTIONS[args.direction], dtype=float))
        return [Case(f"push {args.force:g} N {args.direction} for {length:g} s at {args.at:g} s",
                     initial_phases=zero, events=(ev.Push(args.at, length, force),), **base)]
    if kind == "load":
        return [Case(f"+{args.mass:g} kg at {args.at:g} s", initial_phases=zero,
                     events=(ev.ExtraLoad(args.at, args.mass),), **base)]
    if not limbs and not (kind == "sensor-loss" and args.keep_each) and kind != "sweep":
        raise RunError(f"experiment {kind} needs --limbs (limbs: {', '.join(labels)})")
    if kind == "block":
        return [Case(f"block {'+'.join(limbs)} for {args.length:g} s at {args.at:g} s",
                     initial_phases=zero, events=(ev.BlockLimb(args.at, args.length, limbs),), **base)]
    if kind == "amputate":
        return [Case(f"amputate {'+'.join(limbs)} at {args.at:g} s", initial_phases=zero,
                     events=(ev.Amputation(args.at, limbs),), **base)]
    if kind == "sensor-loss":
        if args.keep_each:
            return [Case(f"only load cell {keep} kept", initial_phases=zero,
                         events=(ev.SensorLoss(0.0, tuple(l for l in labels if l != keep)),), **base)
                    for keep in labels]
        return [Case(f"load cells {'+'.join(limbs)} lost at {args.at:g} s", initial_phases=zero,
                     events=(ev.SensorLoss(args.at, limbs),), **base)]
    omegas, scales = _grid(args)
    return [Case(f"omega {w:.2f}, sigma x{c:g}", initial_phases=zero,
                 **{**base, "omega": w, "sigma": sigma * c}) for w in omegas for c in scales]


def _grid(args) -> tuple[list[float], list[float]]:
    try:
        omegas = [float(x) for x in args.omega.split(",")]
        scales = [float(x) for x in args.sigma_scale.split(",")]
    except ValueError:
        raise RunError(f"--omega '{args.omega}' and --sigma-scale '{args.sigma_scale}' must be "
                       "comma-separated numbers") from None
    if min(omegas + scales) <= 0:
        raise RunError("--omega and --sigma-scale values must be positive")
    return omegas, scales


def sweep_table(outcomes, args) -> list[str]:
    omegas, scales = _grid(args)
    lines = ["", "Gait map (rows: omega in rad/s, columns: sigma scale):", "",
             "| omega | " + " | ".join(f"x{c:g}" for c in scales) + " |",
             "|---" * (len(scales) + 1) + "|"]
    it = iter(outcomes)
    for w in omegas:
        lines.append(f"| {w:.2f} | " + " | ".join(next(it).result.get("after", {}).get("gait", "-")
                                                  for _ in scales) + " |")
    return lines


def cmd_experiment(args, out, compiled) -> int:
    from .learning import learn

    learning = learn(compiled, seed=args.seed, record_history=False) \
        if args.coefficients == "learned" else None
    cases = build_cases(args, compiled, learning)
    outcomes = run_cases(cases, args.workers)
    folder = Path(args.output or Path("runs") / f"{compiled.name}-{args.kind}")
    extra = {"learned": None if learning is None else {"k": learning.k.tolist(), "sigma": learning.sigma}}
    report = write_experiment(folder, args.kind, compiled.robot.design.file, outcomes, extra)
    if args.kind == "sweep":
        with report.open("a") as f:
            f.write("\n".join(sweep_table(outcomes, args)) + "\n")
    for o in outcomes:
        r = o.result
        after = r.get("after", {})
        before = r.get("before", {}).get("gait", "-")
        conv = r.get("reconvergence_time", after.get("convergence_time"))
        out.info(f"{r['name']:<40} {before:>22} -> {after.get('gait', '-'):<22} "
                 f"conv {'-' if conv is None else f'{conv:5.1f} s'}  "
                 f"{after.get('speed', 0) * 100:6.2f} cm/s" + (f"  {r['failure']}" if r['failure'] else ""))
    out.info(f"report: {report}")
    return 0
