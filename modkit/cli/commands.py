"""The ``modkit`` command line. ``main(argv)`` returns the exit code.

Exit codes: 0 success; 1 an error in the user's input (design, catalogue, coefficients
file, options, output folder) or a walk that failed (the robot fell, the simulation became
unstable, no foot lifted), reported as one message each; 2 bad usage (argparse); 130 and 143
interrupted by SIGINT (Ctrl-C) and SIGTERM; 70 an internal error (a bug: -v shows the traceback).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import signal
import sys
import threading
import time
import traceback
from pathlib import Path

from modkit._version import __version__
from modkit.errors import DesignError, ModkitError, ProblemsFound, deduplicated, summarised
from modkit.io import options as opt
from modkit.io.options import number
from modkit.io.outputs import OutputFolder, Status
from modkit.io.schema import excerpt, quote
from modkit.progress import clear_stage_times, stage_times
from modkit.report.tables import text_table
from modkit.shipped import resolve_design, shipped_designs
from modkit.signals import imports_held


class Console:
    """What the command line prints, by verbosity: -1 (``--quiet``) errors only, 0 the results,
    1 or more (``-v``) the details too. With ``--json`` (``document_mode``) stdout carries one
    JSON document and nothing else (:meth:`document`); the lines for people go to stderr."""

    def __init__(self, verbosity: int, document_mode: bool = False):
        self.verbosity = verbosity
        self.document_mode = document_mode
        self.documents = 0  # JSON documents printed on stdout
        self.errors: list[str] = []  # what error() printed, for the document of a failure

    def _text(self, text: str) -> None:
        _write(text, sys.stderr if self.document_mode else sys.stdout)

    def info(self, text: str = "") -> None:
        """Print ``text`` for people unless ``--quiet`` was given (stdout; stderr under ``--json``)."""
        if self.verbosity >= 0:
            self._text(text)

    def detail(self, text: str) -> None:
        """Print ``text`` for people only with ``-v`` (stdout; stderr under ``--json``)."""
        if self.verbosity > 0:
            self._text(text)

    def document(self, doc, indent: int = 2) -> None:
        """Print ``doc`` as the command's one JSON document on stdout (``--json``; ``--quiet``
        does not silence it). A second document in one command is a bug."""
        if self.documents:
            raise RuntimeError("a command printed a second JSON document")
        self.documents += 1
        _write(json.dumps(doc, indent=indent), sys.stdout)

    def error(self, text: str) -> None:
        """Print ``text`` to stderr, whatever the verbosity."""
        self.errors.append(text)
        print(text, file=sys.stderr)

    def failed(self, command: str, code: int) -> int:
        """Under ``--json``, a command that ends with ``code`` before printing its document prints
        one saying so (its exit code and error lines), so that stdout is always one document."""
        if self.document_mode and self.documents == 0 and code != 0:
            self.document({"command": command, "exit": code, "errors": self.errors})
        return code


class StreamError(ModkitError):
    """stdout or stderr could not be written (a full disk, a closed file): its name and why."""

    def __init__(self, name: str, exc: OSError):
        super().__init__(f"{name}: {exc.strerror or exc}; modkit's output could not be written there")


def _write(text: str, stream) -> None:
    """``text`` and a line break on ``stream``; :class:`StreamError` if it cannot be written (a
    reader that went away is a BrokenPipeError, which :func:`main` handles)."""
    try:
        print(text, file=stream)
    except BrokenPipeError:
        raise
    except OSError as exc:
        if stream is sys.stdout:
            _drop_stdout()  # what is buffered would fail again at the end
        raise StreamError("stdout" if stream is sys.stdout else "stderr", exc) from None


def _settings(args) -> dict[str, str]:
    """The ``--set NAME=VALUE`` of the command line, name -> value as typed; DesignError for one
    that is not NAME=VALUE."""
    from modkit.design.family import settings_from_arguments

    return settings_from_arguments(args.settings)


def _design(arg: str, settings: dict[str, str]):
    """The design a command-line argument names (a file or a shipped design's name): the member
    of its family that ``settings`` pick."""
    from modkit.design.dsl import load_design

    return load_design(resolve_design(arg), settings)


def _compiled(args):
    """The design named on the command line (the member ``--set`` picks), compiled with the
    chosen catalogue."""
    from modkit.catalogue.parts import load_catalogue
    from modkit.export.compiler import compile_design

    return compile_design(_design(args.design, _settings(args)), load_catalogue(args.catalogue))


def _parameters_text(design) -> str:
    """A family member's parameter values for a line of output: ``legs=6, leg=leg``."""
    return ", ".join(f"{name}={value}" for name, value in design.parameters)


def _run_folder(args, compiled) -> Path:
    """Where a walk or run writes: ``-o DIR``, else ``runs/<name>``."""
    return Path(args.output or Path("runs") / compiled.name)


def cmd_parts(args, out: Console) -> int:
    """List the part catalogue, or describe one part type (bodies, joint, ports); writes no files."""
    from modkit.catalogue.parts import load_catalogue

    catalogue = load_catalogue(args.catalogue)
    names = list(catalogue.names) if args.name is None else [args.name] if args.name in catalogue else []
    if args.name and not names:
        out.error(catalogue.unknown_type_message(args.name))
        return 1
    if args.json:
        out.document({n: {"kind": catalogue[n].kind.value, "mass": catalogue[n].mass,
                          "description": catalogue[n].description,
                          "ports": {p.name: {"body": p.body, "pos": p.pos, "normal": p.normal,
                                             "ref": p.ref} for p in catalogue[n].ports}}
                      for n in names})
        return 0
    if args.name is None:
        out.info(text_table([[n, catalogue[n].kind.value, f"{catalogue[n].mass * 1000:.1f}",
                              ", ".join(catalogue[n].port_names) or "-", catalogue[n].description]
                             for n in names], ["part", "kind", "mass g", "ports", "description"]))
        return 0
    pt = catalogue[args.name]
    out.info(f"{pt.name} ({pt.kind.value}): {pt.description}\nfile: {pt.file}")
    for b in pt.bodies:
        mp = b.mass_properties
        out.info(f"body {b.name}: {b.mass.value * 1000:.1f} g ({b.mass.source}); centre of mass "
                 f"{tuple(round(x * 1000, 1) for x in mp.com)} mm")
    if pt.servo:
        s = pt.servo
        out.info(f"joint: axis {s.axis} through {s.point.value}, range {s.range.value} rad, "
                 f"stall torque {s.stall_torque.value} N m, no-load speed {s.no_load_speed.value} rad/s")
    if pt.ports:
        out.info(text_table([[p.name, p.body, _vec(p.pos, 1000), _vec(p.normal), _vec(p.ref)]
                             for p in pt.ports], ["port", "body", "position mm", "normal", "ref"]))
    return 0


def _vec(v, scale: float = 1.0) -> str:
    return "(" + ", ".join(f"{round(x * scale, 1) + 0.0:g}" for x in v) + ")"


def cmd_designs(args, out: Console) -> int:
    """List the shipped designs and their files; writes no files."""
    designs = shipped_designs()
    if args.json:
        out.document({k: str(v) for k, v in designs.items()})
    else:
        out.info(text_table([[k, str(v)] for k, v in designs.items()], ["design", "file"]))
    return 0


def cmd_validate(args, out: Console) -> int:
    """Report every problem of the designs, exit 1 if any has an error; writes no files."""
    from modkit.assembly.stability import analyse, stability_problems
    from modkit.catalogue.parts import load_catalogue
    from modkit.export.compiler import compile_design

    status = 0
    report = {}
    settings = _settings(args)
    for arg in args.designs:
        path = Path(arg)
        try:
            path = resolve_design(arg)
            compiled = compile_design(_design(arg, settings), load_catalogue(args.catalogue))
        except DesignError as exc:  # reported (no such file, or its errors), the others checked
            problems = deduplicated(exc.problems)
        else:  # its warnings, and whether it can stand and step (modkit.assembly.stability)
            problems = list(compiled.warnings) + stability_problems(
                analyse(compiled.robot, compiled.limb_map), compiled.robot.design.location)
        report[str(path)] = [{"code": p.code, "severity": p.severity.value, "message": p.message,
                              "location": str(p.location) if p.location else None,
                              "subject": p.subject, "valid": list(p.valid)} for p in problems]
        errors = [p for p in problems if p.is_error]
        if errors:
            status = 1
        for line in summarised(errors):  # for people: on stderr under --json
            out.error(line)
        for line in summarised([p for p in problems if not p.is_error]):
            out.info(line)
        if not problems:
            out.info(f"{path}: ok")
        elif errors:
            out.error(f"{path}: {len(errors)} error(s), {len(problems) - len(errors)} warning(s)")
    if args.json:
        out.document(report)
    return status


def limb_rows(limb_map) -> list[list[str]]:
    """The rows of ``modkit show``'s table, one per servo of each limb: the limb, its ccw index,
    the servo's role, sign and override, its foot velocity (mm/rad; up, forward, lateral),
    and the limb's load-cell sensor and its address."""
    rows = []
    for limb in limb_map.limbs:
        for s in limb.servos:
            r = limb_map.servo(s)
            cell = limb.load_cell
            sensor = limb_map.addresses.forces.get(cell.part) if cell else None
            rows.append([limb.label, str(limb.ccw_index), s, r.role.value, f"{r.sign:+d}",
                         "yes" if r.overridden else "",
                         _vec(r.foot_velocity, 1000),
                         sensor if cell and sensor else "-",
                         str(limb_map.addresses.sensors.get(sensor, ("-",))[0]) if cell else "-"])
    return rows


def cmd_show(args, out: Console) -> int:
    """Print a design's derived limb map (limbs, servos, load cells, IMU); with ``--picture PATH``
    also render its picture there (:mod:`modkit.report.render`), else write no files."""
    from modkit.assembly.stability import analyse, stability_lines, stability_problems

    compiled = _compiled(args)
    m = compiled.limb_map
    stability = analyse(compiled.robot, m)
    picture = None
    if args.picture:
        from modkit.report.render import check_picture_path, render_design, write_picture

        target = check_picture_path(_picture_path(args.picture, compiled.name))  # before rendering
        picture = write_picture(render_design(compiled), target)
    design = compiled.robot.design
    if args.json:
        member = {"parameters": dict(design.parameters)} if design.parameters else {}
        shown = {"picture": str(picture)} if picture else {}
        out.document({**compiled.maps_document(), **member, "stability": stability.to_dict(), **shown})
        return 0
    for w in deduplicated(compiled.warnings) + stability_problems(stability, design.location):
        out.error(str(w))
    out.info(f"{m.robot}: {len(m.limbs)} limbs, {len(m.servos)} servos, mass {m.mass:.3f} kg "
             f"(weight {m.weight:.2f} N), forward {m.forward}, labels by {m.labelling}")
    if design.parameters:
        out.info(f"parameters: {_parameters_text(design)}")
    out.info(text_table(limb_rows(m), ["limb", "ccw", "servo", "role", "sign", "override",
                                       "foot mm/rad (up, fwd, lat)", "load cell", "sensor adr"]))
    own = {l.load_cell for l in m.limbs if l.load_cell is not None}
    extra = [c for c in m.load_cells if c not in own]
    if extra:
        place = lambda c: f"limb {c.limb}, {1000 * c.to_foot:.0f} mm from its foot" if c.limb else "body"
        out.info("load cells besides each limb's own (every one a column of K): "
                 + ", ".join(f"{c.part} ({place(c)})" for c in extra))
    for line in stability_lines(stability):
        out.info(line)
    imu = [f"{name} @ {m.addresses.sensors[name][0]}" for name in m.addresses.imu.values()]
    out.info("IMU: " + ", ".join(imu))
    if picture is not None:
        out.info(f"picture: {picture}")
    return 0


def cmd_compile(args, out: Console) -> int:
    """Compile a design; write <name>.urdf, <name>.xml, meshes/, maps.json and the picture
    <name>.png (unless ``--no-picture``) to -o (models/<name>), all or nothing."""
    compiled = _compiled(args)
    path = compiled.robot.design.file
    out_dir = Path(args.output or Path("models") / compiled.name)
    no_picture = None
    picture_name = () if args.no_picture else (f"{compiled.name}.png",)
    with OutputFolder.claim(out_dir, "compile", force=args.force, transactional=True,
                            writes=(*compiled.files.values(), *picture_name)) as folder:
        paths = compiled.write_into(folder)
        if not args.no_picture:
            from modkit.report.render import NoPicture, render_design

            try:
                picture = render_design(compiled)
            except NoPicture as exc:  # the model is complete without it
                no_picture = str(exc)
            else:
                paths["picture"] = folder.write_bytes(f"{compiled.name}.png", picture.png)
    for w in deduplicated(compiled.warnings):
        out.error(str(w))
    if no_picture:
        out.error(no_picture)
    if args.json:
        out.document({k: str(v) for k, v in paths.items()})
        return 0
    m = compiled.limb_map
    out.info(f"compiled {path} -> {out_dir}/: {compiled.model.nbody - 1} bodies, "
             f"{compiled.model.nu} servos, {len(m.limbs)} limbs, mass {m.mass:.3f} kg")
    for kind, p in paths.items():
        out.detail(f"  {kind}: {p}")
    return 0


def _picture_path(output: str, name: str) -> Path:
    """Where a picture of design ``name`` goes for ``-o OUTPUT``: OUTPUT itself, or
    ``OUTPUT/<name>.png`` when OUTPUT is a folder (one that exists, or a name ending in /)."""
    if output.endswith("/") or Path(output).is_dir():
        return Path(output) / f"{name}.png"
    return Path(output)


def cmd_render(args, out: Console) -> int:
    """Render each design's neutral pose (perspective, top and side panels, limbs labelled) to a
    PNG: -o FILE.png for one design, -o DIR for <name>.png each (default ./<name>.png); writes
    only those pictures, and none unless every design compiled and rendered."""
    from modkit.catalogue.parts import load_catalogue
    from modkit.export.compiler import compile_design
    from modkit.io.outputs import OutputRefused
    from modkit.report.render import check_picture_path, render_design, write_picture

    catalogue = load_catalogue(args.catalogue)
    settings = _settings(args)
    compiled: list = []
    problems: list = []  # every design's problems are reported before anything is written
    for design in args.designs:
        try:
            compiled.append(compile_design(_design(design, settings), catalogue))
        except DesignError as exc:
            problems.extend(exc.problems)
    if problems:
        raise DesignError(tuple(problems))
    several = len(compiled) > 1
    if several and args.output and Path(args.output).exists() and not Path(args.output).is_dir():
        raise OutputRefused(Path(args.output), "is a file; the pictures of several designs go into a "
                            "folder (-o DIR)")
    targets: list[Path] = []
    for c in compiled:
        if args.output is None:
            target = Path(f"{c.name}.png")
        else:
            target = Path(args.output) / f"{c.name}.png" if several else _picture_path(args.output, c.name)
        if target in targets:
            raise OutputRefused(target, "would hold the pictures of two designs of one name; "
                                "render them one at a time, each with its own -o FILE.png")
        targets.append(check_picture_path(target))
    pictures = [render_design(c) for c in compiled]
    written = {}
    for c, picture, target in zip(compiled, pictures, targets):
        for w in deduplicated(c.warnings):
            out.error(str(w))
        written[str(c.robot.design.file)] = write_picture(picture, target)
        limbs = len(picture.drawn(picture.panels[1], "limb"))
        out.info(f"rendered {c.robot.design.file} -> {target} ({picture.width}x{picture.height}"
                 f", {limbs} limb{'' if limbs == 1 else 's'} labelled, {picture.render_time:.1f} s)")
    if args.json:
        out.document({k: str(v) for k, v in written.items()})
    return 0


def _robot_matrix(compiled, result):
    """The real robot's K when ``compiled`` is the shipped design that models it, else None."""
    from modkit.runs.hardware import ROBOTS

    robot = ROBOTS.get(compiled.name)
    shipped = shipped_designs().get(compiled.name)
    file = compiled.robot.design.file
    if robot is None or shipped is None or file is None or Path(file).resolve() != shipped.resolve():
        return None
    return robot if set(robot.limbs) == set(result.limbs) else None


def _limb_table(result) -> str:
    """Eq. (7) per motor, and the own limb's cell against the strongest other cell: above 100 %
    the motor is assigned to its own limb, and by how clear a margin; below, how near it came."""
    rows = [[m, str(s or "-"), str(a or "body"), "-" if ok is None else "yes" if ok else "no",
             "-" if math.isnan(r) else f"{100 * r:.0f} %"]
            for m, s, a, ok, r in zip(result.motors, result.structural_limb, result.assigned_limb,
                                      result.agreement, result.own_cell_margin)]
    return text_table(rows, ["motor", "limb (map)", "limb (eq. 7)", "agree", "own / best other"])


def cmd_learn(args, out: Console) -> int:
    """Twitch every servo and learn eq. (6)-(8); write learning.json and figures (runs/<name>-learn)."""
    import dataclasses

    from modkit.controller.servo import TWITCH_SOFT
    from modkit.controller.twitch import TwitchProtocol
    from modkit.report.figures import write_learning
    from modkit.sim.learning import learn

    compiled = _compiled(args)
    out_dir = Path(args.output or Path("runs") / f"{compiled.name}-learn")
    protocol = TwitchProtocol(cycles=args.cycles)
    if args.amplitude is not None:
        protocol = dataclasses.replace(protocol, amplitude=math.radians(args.amplitude))
    soft = TWITCH_SOFT if args.soft_margin is None else dataclasses.replace(TWITCH_SOFT,
                                                                          margin=args.soft_margin)
    with OutputFolder.claim(out_dir, "learn", force=args.force, writes=("learning.json",)) as folder:
        result = learn(compiled, seed=args.seed, protocol=protocol, progress=not args.quiet, soft=soft)
        from modkit.report.figures import foot_layout

        paths = write_learning(result, folder, figures=not args.no_figures, feet=foot_layout(compiled))
        if not args.no_figures:
            from modkit.report.direction_figures import directions_figure
            from modkit.runs.pipeline import directions

            paths.append(directions_figure(directions(compiled, result), folder.path_for("directions.png")))
    if args.json:
        out.document(result.to_dict(), indent=1)
    out.info(f"{compiled.name}: twitched {len(result.motors)} servos for {result.simulated_time:.0f} s "
             f"simulated in {result.wall_time:.1f} s; eta {result.eta:.3g}, sigma {result.sigma:.3g}")
    out.info(_limb_table(result))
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
    out.info(f"written: {out_dir}/ ({', '.join(p.name for p in paths)})")
    return 0


def _walk_and_report(args, out: Console, compiled, coefficients, phases, learning, learn_figs,
                     folder: OutputFolder, drawing, picture) -> int:
    """Walk, then write the figures, the video, ``summary.json`` and last ``report.md``;
    exit 1 (the summary and report say what happened, and when) if the walk failed.
    ``drawing`` (:class:`modkit.report.background.Drawing`) draws the figures; ``learn_figs``
    and ``picture`` are its jobs for the learning's figures (or None) and the design's picture."""
    from modkit.runs import pipeline
    from modkit.sim.walking import WalkSettings, judged, walk

    settings = WalkSettings(duration=args.duration, seed=args.seed)
    command = pipeline.Command(args.heading, args.turn,
                               None if args.waypoints is None else pipeline.waypoints(args.waypoints))
    navigator = command.navigator(compiled, learning) if command.waypoints else None
    if args.fixed:
        record = walk(compiled, None, 0.0, phases, settings, mode="fixed", fixed_offsets=phases,
                      progress=not args.quiet, keep_qpos=not args.no_video)
        label = f"hard-coded {args.fixed}"
    else:
        K, sigma, label = coefficients if coefficients else pipeline.coefficients(
            "learned", compiled, learning)
        body = (learning.body_coupling if learning is not None and learning.body_motors
                and not args.hold_body else None)
        record = walk(compiled, K, sigma, phases, settings, mode=label, progress=not args.quiet,
                      keep_qpos=not args.no_video,
                      swing_drive=command.drive(compiled, learning)
                      if command.given and navigator is None else None, navigator=navigator,
                      body_coupling=body)
    summary, failure = judged(record)
    doc = pipeline.walk_document(record, summary, label, failure, command, navigator)
    from modkit.report.figures import foot_layout

    walk_figs = (drawing.submit("walk figures", record, summary, foot_layout(compiled),
                                pipeline.course(command, record, doc, navigator))
                 if failure is None else None)
    direction_figs = (drawing.submit("directions figure", pipeline.directions(compiled, learning, command))
                      if command.given and learning is not None else None)
    video, why = (None, "--no-video was given") if args.no_video else pipeline.make_video(
        compiled, record, folder, progress=not args.quiet, navigator=navigator)
    doc["video"] = video.name if video else None
    doc["no_video_reason"] = why or None
    figs = (drawing.result(walk_figs) if walk_figs else []) + (
        drawing.result(direction_figs) if direction_figs else [])
    learning_figs = drawing.result(learn_figs) if learn_figs else []
    picture_lines = drawing.result(picture)
    folder.write_text("summary.json", json.dumps(doc, indent=1) + "\n")
    report = pipeline.write_report(folder, compiled, learning, doc, figs, learning_figs, video, why,
                                   picture_lines)
    folder.finish(Status.FAILED if failure else Status.COMPLETE)
    if args.json:
        out.document(doc, indent=1)
    elif failure is None:
        out.info(text_table([[k, v] for k, v in pipeline.summary_rows(doc)], [compiled.name, ""]))
        if video is None:
            out.info(f"no video: {why}")
    if failure is not None:
        out.error(f"{compiled.name}: the walk failed: {failure} (report: {report})")
        return 1
    out.info(f"report: {report}")
    return 0


def _learning_for(args, compiled, folder: OutputFolder, out: Console, drawing):
    """Learn by twitching, write ``learning.json`` and have ``drawing`` draw the learning's
    figures: (the learning, the drawing's job)."""
    from modkit.report.figures import foot_layout, write_learning
    from modkit.sim.learning import learn

    learning = learn(compiled, seed=args.seed, progress=not args.quiet)
    write_learning(learning, folder, figures=False)
    figs = drawing.submit("learning figures", learning, foot_layout(compiled))
    out.detail(f"learned: {learning.found}/{learning.limb_motors} motors on their own limb")
    return learning, figs


def _walk_inputs(args, compiled):
    """Coefficients read from a file and the initial phases, checked before anything is written:
    (coefficients or None when they are learned, phases). A design that cannot step (lifting any
    one foot tips it: :mod:`modkit.assembly.stability`) is refused first, unless ``--fixed`` asks for
    a hard-coded gait, which needs no learning and is judged by its walk."""
    from modkit.assembly.stability import analyse, stability_problem
    from modkit.errors import Severity
    from modkit.runs import pipeline

    refusal = stability_problem(analyse(compiled.robot, compiled.limb_map),
                                compiled.robot.design.location, Severity.ERROR)
    if refusal is not None and not args.fixed:
        raise DesignError((refusal,))
    labels = tuple(l.label for l in compiled.limb_map.limbs)
    if args.waypoints is not None:
        pipeline.waypoints(args.waypoints)  # checked before anything is written
    given = [o for o in ("heading", "turn", "waypoints") if getattr(args, o) is not None]
    if given and (args.fixed or args.coefficients != "learned"):
        raise pipeline.RunError(f"--{given[0]} needs "
                                "coefficients learned by this run: the direction comes from the "
                                "twitches' Jacobian (leave out --coefficients and --fixed)")
    if args.fixed:
        return None, pipeline.fixed_offsets(args.fixed, labels)
    coefficients = None if args.coefficients == "learned" else pipeline.coefficients(
        args.coefficients, compiled, None)
    return coefficients, pipeline.initial_phases(args.init, labels, args.seed)


def _run(args, out: Console, kind: str, with_model: bool) -> int:
    """``walk`` and ``run``: inputs checked, the run folder claimed, learning if the
    coefficients are learned, the walk and its report; an interrupted or failed run leaves a
    summary that says so."""
    from modkit.runs import pipeline

    compiled = _compiled(args)
    coefficients, phases = _walk_inputs(args, compiled)  # refuses a design that cannot step
    if args.fixed:
        from modkit.assembly.stability import analyse, stability_problems

        for w in stability_problems(analyse(compiled.robot, compiled.limb_map),
                                    compiled.robot.design.location):
            out.error(str(w))
    from modkit.report.background import Drawing

    with OutputFolder.claim(_run_folder(args, compiled), kind, force=args.force,
                            writes=pipeline.RUN_FILES) as folder, \
            Drawing(folder) as drawing:
        stage = "writing the model"
        try:
            picture = drawing.submit("design picture", dataclasses.replace(compiled, spec=None))
            if with_model:
                compiled.write_into(folder, "model")
            learning, figs = None, None
            if coefficients is None and not args.fixed:
                stage = "learning by twitching"
                learning, figs = _learning_for(args, compiled, folder, out, drawing)
            stage = "walking"
            return _walk_and_report(args, out, compiled, coefficients, phases, learning, figs, folder,
                                    drawing, picture)
        except BaseException as exc:
            if folder.status is not Status.RUNNING:  # it had finished: its summary stands
                raise
            status = Status.INTERRUPTED if isinstance(exc, KeyboardInterrupt) else Status.FAILED
            summary = folder.write_text("summary.json", json.dumps(
                pipeline.stopped_document(compiled, status.value, stage, exc), indent=1) + "\n")
            if isinstance(exc, ModkitError):  # e.g. the robot fell while twitching
                folder.finish(Status.FAILED)
                raise pipeline.RunError(f"{compiled.name}: {stage} failed: {exc} (summary: "
                                        f"{summary})") from None
            raise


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

    compiled = _compiled(args)
    return cmd_experiment(args, out, compiled)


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


def parser() -> argparse.ArgumentParser:
    """The ``modkit`` argument parser: the common options and every command's subparser."""
    p = argparse.ArgumentParser(prog="modkit", description="Author, compile and simulate modular "
                                "legged robots built from the Robotis Bioloid kit.")
    p.add_argument("--version", action="version", version=f"modkit {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="count", default=0, help="say more")
    common.add_argument("-q", "--quiet", action="store_true", help="print only errors")
    common.add_argument("--json", action="store_true", help="machine-readable output")
    catalogue = argparse.ArgumentParser(add_help=False)  # not reproduce's nor designs': shipped parts only
    catalogue.add_argument("--catalogue", metavar="DIR", help="part catalogue folder (default: "
                       "the shipped parts/)")
    with_parts = [common, catalogue]
    writes = argparse.ArgumentParser(add_help=False)
    writes.add_argument("--force", action="store_true", help="write into the output folder even "
                        "if it holds files modkit did not write (they are kept)")
    family = argparse.ArgumentParser(add_help=False)
    family.add_argument("--set", dest="settings", action="append", default=[], metavar="NAME=VALUE",
                        help="a parameter of a design family (a design with 'parameters:'), "
                        "repeatable; the others take their defaults (docs/designing.md, section 10)")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    s = sub.add_parser("compile", parents=[*with_parts, writes, family],
                       help="compile a design to URDF, MJCF, "
                       "meshes and maps.json", description="Validate DESIGN and write "
                       "<name>.urdf, <name>.xml (MuJoCo), meshes/ and maps.json into one folder.")
    s.add_argument("design", help="design file, or the name of a shipped design")
    s.add_argument("-o", "--output", metavar="DIR", help="output folder (default models/<name>)")
    s.add_argument("--no-picture", action="store_true", help="skip the picture <name>.png "
                   "(see `modkit render`)")
    s.set_defaults(func=cmd_compile)
    s = sub.add_parser("render", parents=[*with_parts, family],
                       help="pictures of designs at their neutral pose",
                       description="Compile each DESIGN in memory and render its neutral pose "
                       "(perspective, top and side; limbs labelled with their name and paper index, "
                       "servos marked by role, load cells, the forward arrow) to a PNG.")
    s.add_argument("designs", nargs="+", metavar="DESIGN",
                   help="design file, or the name of a shipped design")
    s.add_argument("-o", "--output", metavar="FILE.png|DIR", help="the picture (one design), or a "
                   "folder for <name>.png each (default ./<name>.png); replaces only pictures "
                   "modkit rendered")
    s.set_defaults(func=cmd_render)
    s = sub.add_parser("validate", parents=[*with_parts, family], help="report every problem of designs",
                       description="Check designs completely, report every problem with its "
                       "location, and exit 1 if any has an error.")
    s.add_argument("designs", nargs="+", metavar="DESIGN",
                   help="design files, or names of shipped designs (`modkit designs`)")
    s.set_defaults(func=cmd_validate)
    s = sub.add_parser("show", parents=[*with_parts, family],
                       help="the limb/sensor map of a design as a table",
                       description="Compile DESIGN in memory and print its derived limb map.")
    s.add_argument("design", help="design file, or the name of a shipped design (`modkit designs`)")
    s.add_argument("-o", "--picture", metavar="FILE.png|DIR", help="also render the design's "
                   "picture (as `modkit render -o` does)")
    s.set_defaults(func=cmd_show)
    s = sub.add_parser("learn", parents=[*with_parts, writes, family],
                       help="twitch in simulation and learn the "
                       "Jacobian, the limb assignment and the Tegotae matrix",
                       description="Compile DESIGN, twitch every servo in MuJoCo (paper III-B) and "
                       "write learning.json and figures.")
    s.add_argument("design", help="design file, or the name of a shipped design (`modkit designs`)")
    s.add_argument("-o", "--output", metavar="DIR", help="output folder (default runs/<name>-learn)")
    s.add_argument("--seed", type=number(int, opt.SEED), default=0,
                   help="fixes the sensor noise (default 0)")
    s.add_argument("--cycles", type=number(int, opt.CYCLES), default=5,
                   help="twitch cycles per direction, 1-100 (default 5)")
    s.add_argument("--amplitude", type=number(float, opt.AMPLITUDE), default=None, metavar="DEG",
                   help="twitch ramp amplitude, up to 45 (default 8.2, the robots' firmware: 20 "
                   "samples of 1.4 position units; the paper's text says 10)")
    s.add_argument("--soft-margin", type=number(int, opt.MARGIN), default=None, metavar="UNITS",
                   help="compliance margin, in AX-12A position units of 0.29 deg, of the servos "
                   "that are not twitching (default 2, the robots'; 50 is the paper's 15 deg)")
    s.add_argument("--no-figures", action="store_true", help="skip the figures")
    s.set_defaults(func=cmd_learn)
    walk_opts = argparse.ArgumentParser(add_help=False)
    walk_opts.add_argument("--duration", type=number(float, opt.DURATION), default=60.0,
                           help="seconds of walking, 1-3600 (default 60)")
    walk_opts.add_argument("--seed", type=number(int, opt.SEED), default=0,
                           help="fixes every random choice (default 0)")
    walk_opts.add_argument("-o", "--output", metavar="DIR", help="run folder (default runs/<name>)")
    walk_opts.add_argument("--no-video", action="store_true", help="skip the MP4")
    walk_opts.add_argument("--hold-body", action="store_true",
                           help="hold the body servos (a spine: servos of no limb) at 0 instead of "
                           "driving them from the limbs' phases with the learned coupling")
    direction = walk_opts.add_mutually_exclusive_group()
    direction.add_argument("--heading", type=number(float, opt.HEADING), metavar="DEG",
                           help="walk this way: degrees from the design's forward axis, "
                           "counter-clockwise seen from above (90: to the left); learned coefficients only")
    direction.add_argument("--turn", choices=("left", "right"),
                           help="turn in place; learned coefficients only")
    direction.add_argument("--waypoints", metavar="X,Y;X,Y;...",
                           help="walk through these points, metres forward and to the left of the "
                           "start, and end at the last (e.g. '1,0;1,1;0,1;0,0'); learned coefficients only")
    s = sub.add_parser("walk", parents=[*with_parts, writes, family, walk_opts],
                       help="walk a design with the "
                       "Tegotae controller and report the gait", description="Walk DESIGN with the "
                       "generalized Tegotae controller (eq. 3-5) or a hard-coded gait, and write "
                       "summary.json, report.md, figures and walk.mp4 into the run folder.")
    s.add_argument("design", help="design file, or the name of a shipped design (`modkit designs`)")
    s.add_argument("--coefficients", default="learned", metavar="learned|simple|FILE",
                   help="learned by twitching now (default), simple Tegotae (eq. 1), or a JSON "
                   "file with 'k' such as a learning.json")
    s.add_argument("--init", default="zero", metavar="zero|random|trot|tripod|bipod|PHASES",
                   help="initial phases (PHASES: comma-separated radians, counter-clockwise limb order)")
    s.add_argument("--fixed", metavar="trot|tripod|bipod|PHASES",
                   help="hard-coded gait with these phase offsets and no feedback (the baseline)")
    s.set_defaults(func=cmd_walk)
    s = sub.add_parser("run", parents=[*with_parts, writes, family, walk_opts],
                       help="compile, learn and walk "
                       "with defaults: the main job", description="Compile DESIGN, learn by twitching, "
                       "walk it from phases 0 with the learned coefficients and report what emerged.")
    s.add_argument("design", help="design file, or the name of a shipped design (`modkit designs`)")
    s.set_defaults(func=cmd_run)
    from modkit.cli.experiment import add_arguments

    s = sub.add_parser("experiment", parents=[*with_parts, writes, family],
                       help="robustness experiments: initial "
                       "phases, push, block, load, sensor loss, amputation, parameter sweep",
                       description="Learn once, then run the experiment's walks in parallel and "
                       "report the gait before and after each event.")
    add_arguments(s)
    s.set_defaults(func=cmd_experiment_entry)
    s = sub.add_parser("reproduce", parents=[common, writes], help="run the paper's experiments on the "
                       "shipped quadruped and hexapod and write docs/reproduction/reproduction.md",
                       description="Learn and walk the shipped quadruped and hexapod through the "
                       "paper's experiments (sections V-A and V-B), the walks in parallel, and write "
                       "FILE with the paper's numbers side by side, its raw results (.json) beside it "
                       "and its figures in figures/ (about 2 minutes).")
    s.add_argument("-o", "--output", default="docs/reproduction/reproduction.md", metavar="FILE",
                   help="the report to write (default docs/reproduction/reproduction.md)")
    s.add_argument("--workers", type=number(int, opt.WORKERS), default=None,
                   help="processes (default: every core)")
    s.set_defaults(func=cmd_reproduce)
    from modkit.cli.sweep import add_executor_options
    from modkit.cli.sweep import register as register_sweep

    add_executor_options(s)  # reproduce's --ray, --ray-address
    register_sweep(sub, [*with_parts, writes])
    s = sub.add_parser("parts", parents=with_parts, help="the part catalogue and each part's ports",
                       description="List the part catalogue, or describe one part type.")
    s.add_argument("name", nargs="?", help="a part type to describe")
    s.set_defaults(func=cmd_parts)
    s = sub.add_parser("designs", parents=[common], help="the shipped designs",
                       description="List the designs shipped with modkit, by the name that every "
                       "command accepts in place of a design file, and their files.")
    s.set_defaults(func=cmd_designs)
    return p


TIMED = ("compile", "render", "learn", "walk", "run", "experiment", "reproduce",
         "sweep")  # end on their wall time


def wall_time_line(command: str, seconds: float, stages: list[tuple[str, float]]) -> str:
    """The last line of a command that works for a while: its whole wall time, and that of the
    stages that showed progress (:func:`modkit.progress.stage_times`; a stage run more than once,
    e.g. twitching each robot of ``reproduce``, summed under its label), with what is left over."""
    totals: dict[str, float] = {}
    for label, t in stages:
        totals[label] = totals.get(label, 0.0) + t
    shown = [(label, t) for label, t in totals.items() if t >= 0.05]
    parts = [f"{label} {t:.1f} s" for label, t in shown]
    if parts:
        parts.append(f"other {max(0.0, seconds - sum(t for _, t in shown)):.1f} s")
    return f"modkit {command}: {seconds:.1f} s wall time" + (f" ({', '.join(parts)})" if parts else "")


EXIT_INTERRUPTED = {signal.SIGINT: 130, signal.SIGTERM: 143}  # 128 + the signal, as shells do
EXIT_INTERNAL = 70  # a bug in modkit (EX_SOFTWARE)
WHAT_AN_INTERRUPT_LEAVES = {
    "compile": "; the output folder is as it was",
    "learn": "; its folder's manifest says so",
    "walk": "; its summary.json and manifest say so",
    "run": "; its summary.json and manifest say so",
    "experiment": "; nothing is written before every walk has ended",
    "reproduce": "; nothing is written before every walk has ended",
}


STOPPING = (signal.SIGINT, signal.SIGTERM)


def _stop_on(signum, frame) -> None:
    """SIGTERM ends a run as Ctrl-C does: temporary files removed, the run marked interrupted.
    SIGINT comes here too, not to Python's own handler: a KeyboardInterrupt that one raises
    inside an extension's import (MuJoCo's) made Python end by SIGINT after modkit had handled it
    (exit -2, not 130)."""
    raise Interrupted(signum)


class Interrupted(KeyboardInterrupt):
    """A KeyboardInterrupt that keeps its signal (SIGTERM, raised by the handler :func:`main`
    installs), so that the exit code is 128 + the signal."""

    def __init__(self, signum: int = signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``) and return its exit code (see the
    module docstring); bad usage exits 2 through argparse's SystemExit instead."""
    p = parser()
    args = p.parse_args(_negative_values_joined(p, sys.argv[1:] if argv is None else list(argv)))
    out = Console(-1 if args.quiet else args.verbose, document_mode=getattr(args, "json", False))
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = {s: signal.getsignal(s) for s in STOPPING} if in_main_thread else {}
    for s in previous:
        signal.signal(s, _stop_on)
    try:
        with imports_held():  # a command imports what it needs as it goes
            code = out.failed(args.command, _dispatch(args, out))
        sys.stdout.flush()  # here, where a reader that has gone, or a full disk, is still seen
        return code
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        return _closed_pipe()
    except OSError as exc:  # the last of stdout could not be written
        _drop_stdout()
        out.error(f"modkit {args.command}: {StreamError('stdout', exc)}")
        return 1
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)


NEGATIVE = re.compile(r"-[0-9.]\S*")  # a value that starts with a minus: -6.28,0,0,0 or -90


def _negative_values_joined(p: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``--init -6.28,0,0,0`` as ``--init=-6.28,0,0,0``: argparse takes a value that starts with
    '-' and is not one plain number for an option, and says the option lacks its argument."""
    sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
    taking = {o for command in sub.choices.values() for a in command._actions
              if a.option_strings and a.nargs is None for o in a.option_strings}
    joined: list[str] = []
    at = 0
    while at < len(argv):
        if argv[at] in taking and at + 1 < len(argv) and NEGATIVE.fullmatch(argv[at + 1]):
            joined.append(f"{argv[at]}={argv[at + 1]}")
            at += 2
        else:
            joined.append(argv[at])
            at += 1
    return joined


EXIT_CLOSED_PIPE = 128 + 13  # as a program that SIGPIPE ended: never 0, whatever the command did


def _closed_pipe() -> int:
    """The exit code once stdout's reader has gone; what is still buffered is dropped quietly."""
    _drop_stdout()
    return EXIT_CLOSED_PIPE


def _drop_stdout() -> None:
    """Point stdout at the null device: what is still buffered goes nowhere, and the flush at
    exit raises no second error."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _dispatch(args, out: Console) -> int:
    """The command ``args`` names, its errors turned into messages and exit codes."""
    start = time.perf_counter()
    clear_stage_times()
    try:
        code = args.func(args, out)
        if args.command in TIMED:  # on stderr under --json
            out.info(wall_time_line(args.command, time.perf_counter() - start, stage_times()))
        return code
    except ProblemsFound as exc:
        for line in summarised(deduplicated(exc.problems)):
            out.error(line)
        return 1
    except ModkitError as exc:  # the controller's errors too
        out.error(str(exc))
        return 1
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        out.error(f"modkit {args.command}: interrupted ({signal.Signals(signum).name})"
                  + WHAT_AN_INTERRUPT_LEAVES.get(args.command, ""))
        return EXIT_INTERRUPTED[signum]
    except BrokenPipeError:
        raise
    except OSError as exc:
        where = str(exc.filename or "")
        out.error(f"{where if len(where) <= 200 else where[:197] + '...'}: {exc.strerror or exc}")
        return 1
    except Exception as exc:  # a bug: one line for the user, the traceback with -v
        if isinstance(exc, (RuntimeError, ImportError)) and "MUJOCO_GL" in str(exc):  # at import
            gl = excerpt(os.environ.get("MUJOCO_GL", ""))
            out.error(f"MUJOCO_GL={gl}: MuJoCo could not start this OpenGL backend "
                      f"({quote(str(exc), 120)}); use MUJOCO_GL=egl (modkit's default), "
                      "MUJOCO_GL=osmesa (Debian libosmesa6) or, with a display, MUJOCO_GL=glfw")
            return 1
        if args.verbose:
            traceback.print_exc()
        out.error(f"modkit {args.command}: internal error ({type(exc).__name__}: "
                  f"{quote(str(exc), 200)}); please report it, with the input and -v output")
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
