"""``modkit experiment KIND DESIGN``: build the cases of one experiment kind and run them."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from modkit.cli.options import add_duration, add_seed, add_workers
from modkit.cli.sweep import add_executor_options, executor_for
from modkit.io import options as opt
from modkit.io.options import number, numbers
from modkit.io.outputs import OutputFolder
from modkit.io.schema import excerpt
from modkit.report.tables import markdown_table

KINDS = ("init", "push", "block", "load", "sensor-loss", "amputate", "sweep")
DIRECTIONS = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "-x": (-1, 0, 0), "-y": (0, -1, 0)}


def add_arguments(s: argparse.ArgumentParser) -> None:
    """Add ``modkit experiment``'s kind, design and per-kind options to its subparser ``s``."""
    s.add_argument("kind", choices=KINDS, help="what to test")
    s.add_argument("design", help="design file, or the name of a shipped design (`modkit designs`)")
    add_duration(s, "of each walk")
    add_seed(s, "the sensor noise and the random initial phases; init: run i uses seed + i")
    s.add_argument("--coefficients", default="learned", metavar="learned|simple|FILE",
                   help="learned by twitching once before the walks (default), simple Tegotae "
                   "(eq. 1), or a JSON file with 'k' such as a learning.json (and its 'body_coupling', which "
                   "drives a spine)")
    add_workers(s, "processes, or with --ray tasks at a time (default: every core)")
    add_executor_options(s)
    s.add_argument("-o", "--output", metavar="DIR", help="folder (default runs/<name>-<kind>)")
    s.add_argument("--runs", type=number(int, opt.RUNS), default=10,
                   help="init: random initial phase sets, 1-1000 (default 10)")
    s.add_argument("--phases", action="append", default=[], metavar="PHASES",
                   help="init: also these phases (zero, trot, tripod, bipod or radians); repeatable")
    s.add_argument("--at", type=number(float, opt.EVENT_TIME), default=30.0,
                   help="time of the event, s, within the walk (default 30)")
    s.add_argument("--for", dest="length", type=number(float, opt.EVENT_LENGTH), default=None,
                   metavar="S", help="push/block: how long, s (default: push 0.3, block 3)")
    s.add_argument("--newtons", dest="push_force", type=number(float, opt.FORCE), default=10.0,
                   metavar="N", help="push: how hard, up to 1000 N (default 10)")
    s.add_argument("--direction", choices=tuple(DIRECTIONS), default="y", help="push direction")
    s.add_argument("--mass", type=number(float, opt.LOAD), default=0.2,
                   help="load: kg added to the body, 0-10 (default 0.2)")
    s.add_argument("--limbs", default="", help="block/sensor-loss/amputate: comma-separated labels")
    s.add_argument("--keep-each", action="store_true",
                   help="sensor-loss: one walk per limb keeping only its load cell (Table II)")
    s.add_argument("--omega", default="1.571,3.142,6.283", help="sweep: omega values, rad/s")
    s.add_argument("--sigma-scale", default="0.5,1,2", help="sweep: multiples of sigma")


DEFAULT_LENGTH = {"push": 0.3, "block": 3.0}  # s


def build_cases(args, compiled, coefficients) -> list:
    """The experiment's walks (:class:`~modkit.runs.experiments.Case`), each walked with
    ``coefficients`` (:class:`~modkit.runs.request.Coefficients`); RunError for bad options."""
    import numpy as np

    from modkit.runs.experiments import Case
    from modkit.runs.inputs import initial_phases
    from modkit.runs.request import RunError, RunRequest
    from modkit.sim import events as ev

    labels = tuple(l.label for l in compiled.limb_map.limbs)
    base = RunRequest(compiled.robot.design, compiled.robot.catalogue, seed=args.seed,
                      duration=args.duration, coefficients=coefficients)
    case = lambda name, **changes: Case(name, dataclasses.replace(base, **changes))
    limbs = tuple(x for x in args.limbs.split(",") if x)
    bad = [l for l in limbs if l not in labels]
    if bad:
        raise RunError(f"--limbs: no limb {excerpt(', '.join(bad), 60)}; {compiled.name} has "
                       f"{', '.join(labels)}")
    kind = args.kind
    length = args.length if args.length is not None else DEFAULT_LENGTH.get(kind, 3.0)
    if kind in ("push", "block", "load", "amputate") or (kind == "sensor-loss" and not args.keep_each):
        if args.at + (length if kind in DEFAULT_LENGTH else 0.0) > args.duration:
            raise RunError(f"--at {args.at:g}" + (f" --for {length:g}" if kind in DEFAULT_LENGTH else "")
                           + f": the event must end within the {args.duration:g} s walk (--duration)")
    if kind == "init":
        return ([case(f"given {p}", start=tuple(initial_phases(p, labels, args.seed, "--phases")))
                 for p in args.phases]
                + [case(f"random {i}", start=tuple(initial_phases("random", labels, args.seed + i)),
                        seed=args.seed + i) for i in range(args.runs)])
    if kind == "push":
        force = tuple(args.push_force * np.array(DIRECTIONS[args.direction], dtype=float))
        return [case(f"push {args.push_force:g} N {args.direction} for {length:g} s at {args.at:g} s",
                     events=(ev.Push(args.at, length, force),))]
    if kind == "load":
        return [case(f"+{args.mass:g} kg at {args.at:g} s", events=(ev.ExtraLoad(args.at, args.mass),))]
    if not limbs and not (kind == "sensor-loss" and args.keep_each) and kind != "sweep":
        raise RunError(f"experiment {kind} needs --limbs (limbs: {', '.join(labels)})")
    if kind == "block":
        return [case(f"block {'+'.join(limbs)} for {length:g} s at {args.at:g} s",
                     events=(ev.BlockLimb(args.at, length, limbs),))]
    if kind == "amputate":
        return [case(f"amputate {'+'.join(limbs)} at {args.at:g} s", events=(ev.Amputation(args.at, limbs),))]
    if kind == "sensor-loss":
        if args.keep_each:
            return [case(f"only load cell {keep} kept",
                         events=(ev.SensorLoss(0.0, tuple(l for l in labels if l != keep)),))
                    for keep in labels]
        return [case(f"load cells {'+'.join(limbs)} lost at {args.at:g} s",
                     events=(ev.SensorLoss(args.at, limbs),))]
    omegas, scales = _grid(args)
    return [case(f"omega {w:.2f}, sigma x{c:g}", omega=w,
                 coefficients=dataclasses.replace(coefficients, sigma=coefficients.sigma * c))
            for w in omegas for c in scales]


def _grid(args) -> tuple[list[float], list[float]]:
    from modkit.runs.request import RunError

    try:
        return (numbers(args.omega, opt.OMEGA, "--omega"),
                numbers(args.sigma_scale, opt.SIGMA_SCALE, "--sigma-scale"))
    except ValueError as exc:
        raise RunError(str(exc)) from None


def _gait_after(outcome) -> str:
    return outcome.result.after.gait if outcome.result.after else "-"


def sweep_table(outcomes, args) -> list[str]:
    """A sweep's gait map for report.md, as markdown lines: a row per omega (rad/s), a column per
    sigma scale, each cell the gait after; ``outcomes`` in :func:`build_cases`' order.
    RunError for a bad ``--omega`` or ``--sigma-scale``."""
    omegas, scales = _grid(args)
    it = iter(outcomes)
    rows = [[f"{w:.2f}", *(_gait_after(next(it)) for _ in scales)] for w in omegas]
    return ["", "Gait map (rows: omega in rad/s, columns: sigma scale):", "",
            *markdown_table(["omega", *(f"x{c:g}" for c in scales)], rows)]


def cmd_experiment(args, out, compiled) -> int:
    """Learn once if need be, run the walks in parallel; write experiment.json, report.md, a gait diagram."""
    from modkit.runs.experiments import EXPERIMENT_FILES, run_cases, write_experiment
    from modkit.runs.inputs import coefficients, simple_coefficients
    from modkit.runs.pipeline import learned
    from modkit.runs.request import Coefficients, RunRequest

    folder_path = Path(args.output or Path("runs") / f"{compiled.name}-{args.kind}")
    # bad options, a bad coefficient file, a folder in the way or no Ray: refused before any work
    given = coefficients(args.coefficients, compiled)
    build_cases(args, compiled, given or simple_coefficients(compiled))
    OutputFolder.check(folder_path, f"experiment {args.kind}", force=args.force, writes=EXPERIMENT_FILES)
    runner = executor_for(args)
    learning = None
    if given is None:
        request = RunRequest(compiled.robot.design, compiled.robot.catalogue, seed=args.seed)
        learning = learned(request, compiled, progress=not args.quiet)
    cases = build_cases(args, compiled, given if learning is None else Coefficients.learned(learning))
    with runner:
        outcomes = run_cases(cases, executor=runner, progress=not args.quiet)
    extra = {"learned": None if learning is None else {"k": learning.k.tolist(), "sigma": learning.sigma}}
    notes = sweep_table(outcomes, args) if args.kind == "sweep" else []
    with OutputFolder.claim(folder_path, f"experiment {args.kind}", force=args.force,
                            writes=EXPERIMENT_FILES) as folder:
        report = write_experiment(folder, args.kind, compiled.robot.design.file, outcomes, extra,
                                  notes)
    if args.json:  # the document experiment.json holds
        from modkit.io import documents

        out.document(documents.read(report.parent / "experiment.json", documents.EXPERIMENT,
                                    max_bytes=1 << 30), indent=1)
    for o in outcomes:
        r = o.result
        before = r.before.gait if r.before else "-"
        conv = r.convergence
        out.info(f"{r.name:<40} {before:>22} -> {_gait_after(o):<22} "
                 f"conv {'-' if conv is None else f'{conv:5.1f} s'}  "
                 f"{(r.after.speed if r.after else 0) * 100:6.2f} cm/s"
                 + (f"  {r.failure}" if r.failure else ""))
    out.info(f"report: {report}")
    return 0
