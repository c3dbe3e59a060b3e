"""``modkit sweep FAMILY --set NAME=V1,V2 ... --seeds N``: every combination of the settings,
each with every seed, compiled, learned and walked, in one table (:mod:`modkit.runs.sweep`);
and the options that choose where many runs go (local processes, or Ray), shared with
``experiment`` and ``reproduce``.

Nothing heavy is imported here until a command runs: the parser is built for every command.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from modkit.cli.options import add_cycles, add_duration, add_workers
from modkit.io import options as opt
from modkit.io.options import number

SUMMARY_COLUMNS = ("gait", "forward_speed", "crab_angle", "failure")


def add_executor_options(s: argparse.ArgumentParser) -> None:
    """Add ``--ray`` and ``--ray-address ADDR`` to a command that runs many walks (its
    ``--workers`` stays its own)."""
    s.add_argument("--ray", action="store_true",
                   help="run the walks on Ray, a local instance started for them, instead of local "
                   "processes (pip install 'modkit[cluster]')")
    s.add_argument("--ray-address", metavar="ADDR", default=None,
                   help="run them on the Ray cluster at ADDR (HOST:PORT of `ray start --head`; "
                   "implies --ray); every machine needs the same modkit, no shared files")


def executor_for(args):
    """The executor that ``--workers``, ``--ray`` and ``--ray-address`` choose
    (:mod:`modkit.runs.executor`); ExecutorError when Ray is asked for and not installed."""
    from modkit.runs.executor import choose_executor

    return choose_executor(args.workers, args.ray, args.ray_address)


def register(sub, parents: list[argparse.ArgumentParser]) -> None:
    """Add the ``sweep`` command to the subparsers ``sub``, with the common options of
    ``parents``."""
    s = sub.add_parser("sweep", parents=parents, help="a design family over a grid of settings and "
                       "seeds: every run learned and walked, one table",
                       description="Compile, learn and walk every combination of the --set values "
                       "of FAMILY with every seed, save each run as it finishes, and write the table "
                       "(sweep.csv, sweep.jsonl), its figures and sweep.md. Run again into the same "
                       "folder, it runs only what is missing (an interrupted sweep continues; a "
                       "changed design runs again).")
    s.add_argument("design", metavar="FAMILY", help="a design file (a family: with parameters), or "
                   "the name of a shipped design")
    s.add_argument("--set", dest="grid", action="append", default=[], metavar="NAME=V1,V2",
                   help="values of a parameter to sweep, comma-separated; repeatable (one --set per "
                   "parameter)")
    s.add_argument("--seeds", type=number(int, opt.RUNS), default=1,
                   help="seeds 0 to N-1 for every combination, 1-1000 (default 1)")
    add_duration(s, "of each run")
    add_cycles(s)
    s.add_argument("--kind", choices=("run", "random"), default="run",
                   help="run: walk from phases 0, as `modkit run` (default); random: from random "
                   "phases drawn from the seed")
    s.add_argument("--metric", default="forward_speed", metavar="COLUMN",
                   help="what the report sorts and plots by: forward_speed (default), sideways_speed, "
                   "crab_angle, yaw_rate, radius, convergence_time or distance")
    s.add_argument("-o", "--output", metavar="DIR", help="folder (default runs/<name>-sweep)")
    add_workers(s, "processes, or with --ray runs at a time (default: every core)")
    add_executor_options(s)
    s.set_defaults(func=cmd_sweep)


def grid(arguments: list[str]) -> dict[str, list[str]]:
    """``--set NAME=V1,V2`` arguments as name -> values as typed; DesignError, located at the
    argument, for one without '=', without a value, or with a name set twice."""
    from modkit.design.family import command_line
    from modkit.errors import DesignError, Problem
    from modkit.io.schema import excerpt, quote

    out: dict[str, list[str]] = {}
    problems = []
    for argument in arguments:
        name, equals, text = argument.partition("=")
        name = name.strip()
        values = [v.strip() for v in text.split(",")]
        where = command_line(argument)
        if not equals or not name or not all(values):
            problems.append(Problem("bad-setting", "expected NAME=VALUE[,VALUE...], as in --set "
                                    f"legs=4,6,8, not {quote(argument)}", where, subject=excerpt(argument)))
        elif name in out:
            problems.append(Problem("bad-setting", f"parameter {quote(name)} is set twice: give all its "
                                    f"values in one --set {name}=V1,V2,...", where, subject=excerpt(name)))
        else:
            out[name] = values
    if problems:
        raise DesignError(tuple(problems))
    return out


def cmd_sweep(args, out) -> int:
    """Plan the sweep (every combination's design resolved, bad values refused before any run),
    run what is not saved yet on the chosen executor, write the table and report."""
    from modkit.catalogue.parts import load_catalogue
    from modkit.runs.sweep import RunSettings, Sweep, check_metric, plan, run_sweep, saved_runs
    from modkit.shipped import resolve_design

    family = resolve_design(args.design)
    check_metric(args.metric)
    sweep = Sweep(family, tuple((n, tuple(v)) for n, v in grid(args.grid).items()), args.seeds,
                  RunSettings(duration=args.duration, kind=args.kind, cycles=args.cycles))
    runs = plan(sweep, load_catalogue(args.catalogue))
    folder = Path(args.output or Path("runs") / f"{family.stem}-sweep")
    runner = executor_for(args)
    out.detail(f"{len(runs)} runs of {family} on {runner.name}")
    try:
        with runner:
            outcome = run_sweep(sweep, folder, runner, metric=args.metric, force=args.force,
                                progress=not args.quiet, runs=runs)
    except KeyboardInterrupt:
        saved = len(set(saved_runs(folder)) & {r.key for r in runs})
        out.error(f"modkit sweep: {saved} of {len(runs)} runs are saved in {folder}; the same command "
                  f"again runs the other {len(runs) - saved}")
        raise
    if args.json:
        out.document({"folder": str(outcome.folder), "runs": outcome.runs,
                      "done_before": outcome.done_before, "ran": outcome.ran,
                      "files": {k: str(v) for k, v in outcome.files.items()}})
    _print_summary(out, outcome, sweep.names)
    return 0


def _print_summary(out, outcome, names) -> None:
    """The table for people: each run's settings, seed, gait, forward speed, crab angle and
    failure; then how many ran now and where the report is."""
    from modkit.report.tables import text_table

    def cell(row, column):
        v = row.get(column)
        if column == "forward_speed":
            return "-" if v is None else f"{v * 100:.2f} cm/s"
        if column == "crab_angle":
            return "-" if v is None else f"{v:+.1f} deg"
        if column == "gait" and row.get("gait_name"):
            return f"{row['gait_name']} {v}"
        return "-" if v is None else str(v)

    out.info(text_table([[*(str(r[n]) for n in names), str(r["seed"]), *(cell(r, c) for c in SUMMARY_COLUMNS)]
                         for r in outcome.rows], [*names, "seed", "gait", "forward", "crab", "failure"]))
    out.info(f"{outcome.runs} runs: {outcome.ran} run now, {outcome.done_before} saved before")
    out.info(f"report: {outcome.files['report']}")
