"""The commands that learn and walk: ``learn``, ``walk``, ``run``, ``experiment`` and
``reproduce``. Each reads and checks its inputs, hands a request to :mod:`modkit.runs`, and
says what came out."""

from __future__ import annotations

import contextlib
import dataclasses
import math
from pathlib import Path

from modkit.cli.common import compiled_robot, run_folder
from modkit.cli.console import Console
from modkit.cli.process import long_lived
from modkit.errors import DesignError
from modkit.io.outputs import OutputFolder
from modkit.report.tables import text_table
from modkit.shipped import shipped_designs


def _robot_matrix(compiled, result):
    """The real robot's K when ``compiled`` is the shipped design that models it, else None."""
    from modkit.runs.hardware import ROBOTS

    robot = ROBOTS.get(compiled.name)
    shipped = shipped_designs().get(compiled.name)
    file = compiled.robot.design.file
    if robot is None or shipped is None or file is None or Path(file).resolve() != shipped.resolve():
        return None
    return robot if set(robot.limbs) == set(result.limbs) else None


def limb_table(result) -> str:
    """Eq. (7) per motor, and the own limb's cell against the strongest other cell: above 100 %
    the motor is assigned to its own limb, and by how clear a margin; below, how near it came."""
    rows = [[m, str(s or "-"), str(a or "body"), "-" if ok is None else "yes" if ok else "no",
             "-" if math.isnan(r) else f"{100 * r:.0f} %"]
            for m, s, a, ok, r in zip(result.motors, result.structural_limb, result.assigned_limb,
                                      result.agreement, result.own_cell_margin)]
    return text_table(rows, ["motor", "limb (map)", "limb (eq. 7)", "agree", "own / best other"])


def _learning_request(args, compiled):
    """The twitch session ``modkit learn`` asks for (a :class:`~modkit.runs.request.RunRequest`
    that only learns): its seed, cycles, amplitude and soft margin."""
    from modkit.runs.request import LearningSettings, RunRequest

    amplitude = None if args.amplitude is None else math.radians(args.amplitude)
    return RunRequest(compiled.robot.design, compiled.robot.catalogue, seed=args.seed,
                      learning=LearningSettings(args.cycles, amplitude, args.soft_margin, history=True))


def cmd_learn(args, out: Console) -> int:
    """Twitch every servo and learn eq. (6)-(8); write learning.json and figures (runs/<name>-learn)."""
    from modkit.report.figures import foot_layout, write_learning
    from modkit.runs.pipeline import learned

    compiled = compiled_robot(args)
    _refuse_unready(compiled)
    out_dir = Path(args.output or Path("runs") / f"{compiled.name}-learn")
    request = _learning_request(args, compiled)
    with OutputFolder.claim(out_dir, "learn", force=args.force, writes=("learning.json",)) as folder:
        result = learned(request, compiled, progress=not args.quiet)
        paths = write_learning(result, folder, figures=not args.no_figures, feet=foot_layout(compiled))
        robot = _robot_matrix(compiled, result)
        if robot is not None and not args.no_figures:  # the real robot's Fig. 3, 4 beside
            from modkit.runs.robot_learning import comparison_figures

            paths += list(comparison_figures(result, robot.design, folder.path_for).values())
        if not args.no_figures:
            from modkit.report.direction_figures import directions_figure
            from modkit.runs.run_files import directions

            paths.append(directions_figure(directions(compiled, result), folder.path_for("directions.png")))
    if args.json:
        out.document(result.to_dict(), indent=1)
    _say_learned(out, compiled, result)
    out.info(f"written: {out_dir}/ ({', '.join(p.name for p in paths)})")
    return 0


def _say_learned(out: Console, compiled, result) -> None:
    """What ``modkit learn`` prints of a twitch session: eq. (7) per motor, the two twitch
    directions, the twitches left out, K, and K against the real robot's when there is one."""
    out.info(f"{compiled.name}: twitched {len(result.motors)} servos for {result.simulated_time:.0f} s "
             f"simulated in {result.wall_time:.1f} s; eta {result.eta:.3g}, sigma {result.sigma:.3g}")
    out.info(limb_table(result))
    out.info(f"{result.found}/{result.limb_motors} motors assigned to their own limb by eq. (7)"
             + ("" if result.limb_motors == len(result.motors) else
                f" ({len(result.motors) - result.limb_motors} of no limb: body servos)"))
    roles = ", ".join(f"{role} servos {r:+.2f}" for role, r in result.direction_agreement_by_role.items())
    out.info(f"the two twitch directions agree: r = {result.direction_agreement:+.2f} ({roles}; 1 = "
             f"linear response); feet moved at most {1000 * result.foot_drift.max():.1f} mm while twitching")
    if result.unmoved_twitches:
        out.info(f"{result.unmoved_twitches} twitches left out: their servo did not move the commanded way"
                 + (f"; learned from the other direction only: {', '.join(result.one_way)}"
                    if result.one_way else ""))
    out.info("K (rows and columns: " + " ".join(result.limbs) + "):" if result.cells == result.limbs else
             "K (rows: the limbs' lift servos " + " ".join(result.limbs) + "; columns: the load cells "
             + " ".join(result.cells) + "):")
    for label, row in zip(result.limbs, result.k):
        out.info(f"  {label:>3} " + " ".join(f"{x:+.2f}" for x in row))
    robot = _robot_matrix(compiled, result)
    if robot is not None:
        from modkit.runs.hardware import agreement

        a = agreement(result.k, robot, result.limbs)
        out.info(f"against the real {robot.design}'s K (paper, Fig. {5 if len(robot.limbs) == 4 else 6}b): "
                 f"r = {a.entries:+.2f} over the entries, {a.magnitudes:+.2f} over their magnitudes, "
                 f"{a.signs}/{a.n_entries} signs alike, diagonal largest in {a.diagonal_largest}/{a.rows} "
                 f"rows (the robot's: {a.robot_diagonal_largest}/{a.rows})")
        _say_against_the_robot(out, result, robot.design)


def _say_against_the_robot(out: Console, result, robot: str) -> None:
    """The learned Jacobian against the real robot's Fig. 3 and eq. (7) against its Fig. 4."""
    from modkit.runs.robot_learning import ROBOT_OFF_AXIS, impact_agreement, jacobian_agreement

    j = jacobian_agreement(result) if robot == "quadruped" else None
    if j is not None:
        out.info(f"against the real quadruped's Jacobian (paper, Fig. 3, by limb and role): r = "
                 f"{j.load_z_r:+.2f} over the load-cell z rows ({j.load_z_signs}/64 signs alike), "
                 f"{j.gyro_r:+.2f} over the gyro rows (axes read {', '.join(f'{a:+d}' for a in j.gyro_signs)}"
                 "; "
                 f"{j.gyro_r_unsigned:+.2f} as they are); every hip rolls the body "
                 f"one way: {'yes' if j.hips_roll_alike else 'no'}; largest knee roll or pitch "
                 f"{j.off_axis_ratio:.2f} of the smallest hip roll (the robot's: {ROBOT_OFF_AXIS:.2f})")
    i = impact_agreement(result, robot)
    if i is not None:
        out.info(f"against the real {robot}'s eq. (7) table (paper, {i.figure}): r = {i.r:+.2f}, limb "
                 f"by limb {min(i.by_limb.values()):+.2f} to {max(i.by_limb.values()):+.2f}")


def _walk_request(args, compiled, checks):
    """The walk or run the command line asks for (a :class:`~modkit.runs.request.RunRequest`), its
    inputs read and checked before anything is written: coefficients from a file, the initial
    phases, a hard-coded gait, the direction. A design that ``checks`` (the
    :class:`~modkit.sim.settling.DesignChecks` that ``validate`` makes) find unready (a limb
    without a lift or swing servo or a load cell) is refused first, and one that cannot step after
    settling (:mod:`modkit.assembly.stability`) unless ``--fixed`` asks for a hard-coded gait,
    which needs no learning and is judged by its walk."""
    from modkit.runs import inputs
    from modkit.runs.request import Command, HardCodedGait, LearningSettings, RunError, RunRequest

    refusals = checks.refusals(fixed_gait=bool(args.fixed))
    if refusals:
        raise DesignError(refusals)
    labels = tuple(l.label for l in compiled.limb_map.limbs)
    points = None if args.waypoints is None else inputs.waypoints(args.waypoints)
    command = Command(args.heading, args.turn, points)
    given = [o for o in ("heading", "turn", "waypoints") if getattr(args, o) is not None]
    if given and (args.fixed or args.coefficients != "learned"):
        raise RunError(f"--{given[0]} needs coefficients learned by this run: the direction comes "
                       "from the twitches' Jacobian (leave out --coefficients and --fixed)")
    request = RunRequest(compiled.robot.design, compiled.robot.catalogue, seed=args.seed,
                         duration=args.duration, learning=LearningSettings(history=True),
                         command=command, hold_body=args.hold_body, frames=not args.no_video,
                         energy=args.energy)
    if args.fixed:
        offsets = tuple(inputs.fixed_offsets(args.fixed, labels))
        return dataclasses.replace(request, gait=HardCodedGait(offsets, f"hard-coded {args.fixed}"))
    return dataclasses.replace(request, coefficients=inputs.coefficients(args.coefficients, compiled),
                               start=tuple(inputs.initial_phases(args.init, labels, args.seed)))


def _run(args, out: Console, kind: str, with_model: bool) -> int:
    """``walk`` and ``run``: the request read and checked, the run folder claimed, the run
    executed into it (:func:`modkit.runs.pipeline.execute`) and what came out said; exit 1 if
    the walk failed (the summary and report say what happened, and when)."""
    from modkit.report.background import Drawing, DrawingProcess

    # A walk that does not learn first waits for its figures at once: its drawing process starts
    # before anything else, so that its imports (0.7 s) go on beside this process's own and the
    # compile (a 60 s walk's whole process: 1.66 s against 1.88 s when it started after this
    # process's imports, medians of 8 runs in turn). One that learns hides that start-up behind
    # the twitching, and starting it earlier only competed with the compile (2.9 s against 2.8 s
    # for `modkit run quadruped`).
    if args.view:  # a --host the viewer cannot bind is refused before the run folder is claimed
        from modkit.view.server import check_host

        check_host(args.host)
    learns = not args.fixed and args.coefficients == "learned"
    with contextlib.nullcontext(None) if learns else DrawingProcess() as started:
        with long_lived():  # the simulator, the compiler, the run's files: imported for good
            from modkit.cli.view import live_view
            from modkit.runs.pipeline import RUN_FILES, execute
            from modkit.runs.run_files import RunFiles  # noqa: F401 - what writes the run
            from modkit.sim.settling import design_checks

        compiled = compiled_robot(args)
        checks = design_checks(compiled)  # validate's: can it learn and walk, stand and step?
        request = _walk_request(args, compiled, checks)  # refuses a design that cannot
        for w in checks.stability_warnings():  # a foot of no weight; a hard-coded gait's tripod
            out.error(str(w))
        with OutputFolder.claim(run_folder(args, compiled), kind, force=args.force,
                                writes=RUN_FILES) as folder, Drawing(folder, started=started) as drawing, \
                live_view(args, compiled, out) as watcher:
            outcome = execute(request, compiled, folder, progress=not args.quiet, drawing=drawing,
                              model=with_model, on_learning=lambda learning: _say_learned_for_walk(
                                  out, compiled, request, learning),
                              watchers=(watcher,) if watcher is not None else ())
    return _say_walked(args, out, outcome, folder.path / "report.md")


# A heading more than SLANT (rad) off the line the limbs push along best is warned of where they
# push across it at less than CRABBING of along it. Measured (docs/directions.md): the robots as
# built push across at 17 % (quadruped) and 6 % (hexapod) and do not walk sideways; the earlier
# models at 48-50 % and walk sideways at 2.5-2.9 cm/s; the bilateral octopod 33 %, quadruped_3dof 69 %.
SLANT, CRABBING = math.radians(15.0), 0.3


def _say_learned_for_walk(out: Console, compiled, request, learning) -> None:
    """What a run that learns says once it has: how many motors eq. (7) found on their own limb,
    and a warning when its limbs can hardly push the body the commanded way (the robots as built:
    their knees swing every foot fore and aft, so none walks sideways, docs/directions.md)."""
    from modkit.sim.steering import crabbing

    out.detail(f"learned: {learning.found}/{learning.limb_motors} motors on their own limb")
    heading = request.command.heading
    if heading is None:
        return
    across, best = crabbing(compiled, learning.jacobian)
    if abs(math.sin(math.radians(heading - best))) > math.sin(SLANT) and across < CRABBING:
        out.warning(f"warning: {compiled.name}'s limbs push the body across heading {best:.0f} (their "
                    f"best) only {100 * across:.0f} % as strongly as along it: it can walk that way and "
                    f"back and turn, but expect heading {heading:g} to be missed (docs/directions.md)")


def _say_walked(args, out: Console, outcome, report: Path) -> int:
    """What ``walk`` and ``run`` print of a run: the summary table (or its document under
    ``--json``), why there is no video, and the report's path; 1 if the walk failed."""
    from modkit.report.run_report import summary_rows

    doc = outcome.document
    if args.json:
        out.document(doc, indent=1)
    elif outcome.failure is None:
        out.info(text_table([[k, v] for k, v in summary_rows(doc)], [outcome.compiled.name, ""]))
        if doc["video"] is None:
            out.info(f"no video: {doc['no_video_reason']}")
    if outcome.failure is not None:
        out.error(f"{outcome.compiled.name}: the walk failed: {outcome.failure} (report: {report})")
        return 1
    out.info(f"report: {report}")
    return 0


def cmd_walk(args, out: Console) -> int:
    """Walk a design (eq. (3)-(5) or a hard-coded gait); write summary.json, report.md, figures, walk.mp4."""
    return _run(args, out, "walk", with_model=False)


def cmd_run(args, out: Console) -> int:
    """Compile, learn, walk from phases 0; write model/, learning.json, summary.json, report.md, figures."""
    args.coefficients, args.init, args.fixed = "learned", "zero", None
    return _run(args, out, "run", with_model=True)


def cmd_experiment_entry(args, out: Console) -> int:
    """Compile the design and run ``modkit experiment``: write experiment.json and report.md."""
    from modkit.cli.experiment import cmd_experiment

    compiled = compiled_robot(args)
    _refuse_unready(compiled)
    return cmd_experiment(args, out, compiled)


def _refuse_unready(compiled) -> None:
    """Refuse, before any folder is claimed, a design that ``run`` would refuse before it learns
    (:meth:`modkit.sim.settling.DesignChecks.refusals`: a limb without a lift or swing servo or a
    load cell, or a robot that cannot step after settling), with the same messages at the same
    lines as ``validate``."""
    from modkit.sim.settling import design_checks

    refusals = design_checks(compiled).refusals()
    if refusals:
        raise DesignError(refusals)


def cmd_reproduce(args, out: Console) -> int:
    """Run the paper's experiments on both shipped robots; write docs/reproduction/reproduction.md,
    its .json and figures/."""
    from modkit.cli.sweep import executor_for
    from modkit.runs.reproduce import reproduce

    with executor_for(args) as executor:
        path = reproduce(Path(args.output), args.workers, progress=not args.quiet, force=args.force,
                         executor=executor)
    if args.json:
        out.document({"report": str(path), "results": str(path.with_suffix(".json")),
                      "figures": str(path.parent / "figures")})
    out.info(f"written: {path}")
    return 0
