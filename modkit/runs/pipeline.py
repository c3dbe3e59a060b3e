"""``modkit walk`` and ``modkit run``: coefficients, initial phases, the walk and its report."""

from __future__ import annotations

import json
import math
from dataclasses import asdict
from pathlib import Path

import numpy as np

from modkit import controller
from modkit.errors import ModkitError
from modkit.export.compiler import CompiledRobot
from modkit.io.options import PHASE, numbers
from modkit.io.outputs import OutputFolder, OutputRefused
from modkit.io.schema import Range, excerpt, quote
from modkit.io.userfiles import read_json
from modkit.report.tables import markdown_table
from modkit.sim.learning import OMEGA, LearningResult, versions
from modkit.sim.walking import WalkRecord, WalkSummary

WALK_FORMAT = "modkit-walk/2"  # summary.json of a walk or run: a status, and a failure when it failed
NAMED_GAITS = {"trot": controller.TROT, "tripod": controller.TRIPOD, "bipod": controller.BIPOD}


class RunError(ModkitError):
    """Bad inputs to a walk, run or experiment (options, coefficient file, phases), or a stage
    of a run that failed; the command line reports it in one message and exits 1."""
    pass


def coefficients(mode: str, compiled: CompiledRobot, learning: LearningResult | None):
    """(K, sigma, label) for ``learned``, ``simple`` or a JSON file with ``k`` (and ``sigma``)."""
    m = compiled.limb_map
    n = len(m.limbs)
    if mode == "learned":
        if learning is None:
            raise RunError("learned coefficients need a learning result")
        return learning.k, learning.sigma, "learned"
    if mode == "simple":
        K = controller.simple_tegotae(n)
        return K, controller.sigma_from_k(K, OMEGA, m.weight), "simple"
    path = Path(mode)
    labels = [l.label for l in m.limbs]
    expected = (f"expected 'learned', 'simple', or a JSON file with 'k', a {n}x{n} list of "
                f"numbers within {K_ENTRY}, for the limbs {', '.join(labels)} (e.g. a learning.json)")
    doc = read_json(path, "a coefficient file")
    if not isinstance(doc, dict) or "k" not in doc:
        raise RunError(f"{path}: {expected}")
    if not _is_matrix(doc["k"], n):
        raise RunError(f"{path}: 'k' must be a {n}x{n} matrix of numbers within {K_ENTRY}: "
                       f"{m.robot} has {n} limbs ({', '.join(labels)})")
    K = np.array(doc["k"], dtype=float)
    limbs = doc.get("limbs", labels)
    if not (isinstance(limbs, list) and all(isinstance(x, str) for x in limbs)):
        raise RunError(f"{path}: 'limbs' must be a list of limb labels such as "
                       f"{', '.join(labels)}, not {quote(limbs)}")
    if limbs != labels:
        raise RunError(f"{path}: 'k' is for the limbs {excerpt(', '.join(limbs))}, "
                       f"but {m.robot} has {', '.join(labels)}")
    sigma = doc.get("sigma")
    if sigma is None:
        sigma = controller.sigma_from_k(K, OMEGA, m.weight)
    if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or sigma not in SIGMA:
        raise RunError(f"{path}: 'sigma' is {quote(sigma)}; valid: {SIGMA}")
    return K, float(sigma), f"file {path.name}"


K_ENTRY = Range(-100.0, 100.0)  # a learned K is normalised to [-1, 1] (eq. 8); room for others
SIGMA = Range(0.0, 1e4)  # feedback strength, eq. (3); the shipped robots learn about 1-10


def _is_matrix(value, n: int) -> bool:
    """``value`` is an ``n`` x ``n`` list of lists of numbers within :data:`K_ENTRY`."""
    return isinstance(value, list) and len(value) == n and all(
        isinstance(row, list) and len(row) == n and all(
            not isinstance(x, bool) and isinstance(x, (int, float)) and x in K_ENTRY for x in row)
        for row in value)


def initial_phases(spec: str, labels: tuple[str, ...], seed: int,
                   option: str = "--init") -> np.ndarray:
    """``zero``, ``random`` (seeded), a named gait (``trot``, ``tripod``, ``bipod``) or
    comma-separated phases in radians, one per limb in the paper's counter-clockwise order."""
    n = len(labels)
    if spec == "zero":
        return np.zeros(n)
    if spec == "random":
        return np.random.default_rng(seed).uniform(0.0, 2 * math.pi, n)
    if spec in NAMED_GAITS:
        return fixed_offsets(spec, labels)
    try:
        values = numbers(spec, PHASE, option, n)
    except ValueError:
        raise RunError(f"{option} {quote(spec)}: expected zero, random, {', '.join(NAMED_GAITS)}, or "
                       f"{n} comma-separated phases in radians ({PHASE}) for the limbs "
                       f"{', '.join(labels)}") from None
    return np.array(values)


def fixed_offsets(gait: str, labels: tuple[str, ...]) -> np.ndarray:
    """The phase offsets (rad) of a hard-coded gait: ``trot``, ``tripod``, ``bipod`` or
    phases as :func:`initial_phases` reads them (e.g. comma-separated radians); RunError if the
    robot lacks the named gait's limbs or the phases are bad."""
    if gait in NAMED_GAITS:
        try:
            return controller.gait_offsets(labels, NAMED_GAITS[gait])
        except controller.ControllerError:
            raise RunError(f"the {gait} gait needs the limbs "
                           f"{', '.join(sorted(l for g in NAMED_GAITS[gait] for l in g))}; this robot "
                           f"has {', '.join(labels)}") from None
    return initial_phases(gait, labels, 0, "--fixed")


def walk_document(record: WalkRecord, summary: WalkSummary | None, coefficient_label: str,
                  failure: str | None = None) -> dict:
    """The walk's ``summary.json``: its status, and the gait and speed only when it walked;
    when it failed, what happened and when instead."""
    return {
        "format": WALK_FORMAT,
        "status": "failed" if failure else "complete",
        "design": record.design,
        "coefficients": coefficient_label,
        **(summary.to_dict() if summary is not None and failure is None else {}),
        "failure": None if failure is None else {  # the time when the simulation stopped
            "reason": failure, "time": record.failure_time if record.failure else None},
        "limbs": list(record.limbs),
        "k": None if record.k is None else record.k.tolist(),
        "sigma": record.sigma,
        "initial_phases": record.initial_phases.tolist(),
        "settings": asdict(record.settings),
        "simulated_time": float(record.times[-1]) if len(record.times) else 0.0,
        "wall_time": record.wall_time,
        "versions": versions(),
    }


def stopped_document(compiled: CompiledRobot, status: str, stage: str, exc: BaseException) -> dict:
    """The ``summary.json`` of a run that did not come to its end: while ``stage``, ``exc``."""
    return {"format": WALK_FORMAT, "status": status, "design": compiled.name,
            "failure": {"reason": f"{status} while {stage}: "
                        f"{excerpt(str(exc) or type(exc).__name__, 300)}",
                        "time": getattr(exc, "time", None)},
            "versions": versions()}


def make_video(compiled: CompiledRobot, record: WalkRecord,
               folder: OutputFolder) -> tuple[Path | None, str]:
    """Render ``walk.mp4`` into ``folder``: (its path, ""), or (None, why not) when no frames
    were recorded, a file of the user's has that name or no video could be made."""
    from modkit.report.video import NoVideo, render_walk

    if record.qpos is None or len(record.qpos) < 2:
        return None, "no frames were recorded"
    try:
        target = folder.path_for("walk.mp4")
    except OutputRefused as exc:  # a file of the user's by that name: kept, no video
        return None, exc.reason
    try:
        return render_walk(compiled, record.qpos, record.times[1] - record.times[0], target), ""
    except NoVideo as exc:
        return None, str(exc)


def _fmt(x, unit="", digits=1, scale=1.0):
    if x is None:
        return "not converged"
    if isinstance(x, float) and math.isinf(x):
        return "straight (inf)"
    return f"{x * scale:.{digits}f}{unit}"


def _phase_text(phases: dict) -> str:
    """Each limb's final phase minus the first limb's, in degrees: "R2 0, R1 180, ..."."""
    return ", ".join(f"{limb} {round(math.degrees(p)) % 360}" for limb, p in phases.items())


def summary_rows(doc: dict) -> list[tuple[str, str]]:
    """The (label, value) rows of a complete walk's summary table: gait, phases (deg),
    convergence time (s), speed (cm/s), radius of curvature and distance (m), coefficients,
    sigma, simulated and wall time."""
    return [
        ("gait", doc["gait"]),
        ("phases (deg)", _phase_text(doc["relative_phases"])),
        ("convergence time", _fmt(doc["convergence_time"], " s")),
        ("speed (forward)", _fmt(doc["speed"], " cm/s", 2, 100)),
        ("radius of curvature", _fmt(doc["radius_of_curvature"] if doc["radius_of_curvature"]
                                     is not None else math.inf, " m")),
        ("distance walked", _fmt(doc["distance"], " m", 2)),
        ("coefficients", doc["coefficients"]),
        ("sigma", f"{doc['sigma']:.3g}"),
        ("simulated / wall time", f"{doc['simulated_time']:.0f} s / {doc['wall_time']:.1f} s"),
    ]


def failure_text(doc: dict) -> str:
    """What happened to a failed walk, and when (the reason says when)."""
    return doc["failure"]["reason"]


def write_report(folder: OutputFolder, compiled: CompiledRobot, learning: LearningResult | None,
                 doc: dict, walk_figs: list[Path], learn_figs: list[Path], video: Path | None,
                 no_video_reason: str) -> Path:
    """Write ``report.md`` into ``folder`` and return its path: what emerged (or why the walk
    failed), the video or why none, the figures, the learning (eq. (7), K of eq. (8)) when
    there was one, and the parameters and versions."""
    m = compiled.limb_map
    lines = [f"# modkit run: {m.robot}", "",
             f"{len(m.limbs)} limbs, {len(m.servos)} servos, {m.mass:.3f} kg. "
             f"Design: `{compiled.robot.design.file}`.", ""]
    if doc["status"] == "failed":
        lines += ["## The walk failed", "", failure_text(doc) + ".", "",
                  f"Coefficients: {doc['coefficients']}; sigma {doc['sigma']:.3g}; "
                  f"{doc['simulated_time']:.1f} s simulated. No gait or speed is given for a "
                  "walk that failed.", ""]
    else:
        lines += _emerged(doc)
    if video is not None:
        lines += [f"Video: [{video.name}]({video.name})", ""]
    else:
        lines += [f"No video: {no_video_reason}", ""]
    lines += [f"![{p.stem}]({p.name})" for p in walk_figs] + [""]
    if learning is not None:
        agree = sum(learning.agreement)
        lines += ["## Learning by twitching", "",
                  f"{learning.simulated_time:.0f} s of twitching simulated in "
                  f"{learning.wall_time:.1f} s; eta = {learning.eta:.3g}. "
                  f"Limb assignment, eq. (7): {agree}/{len(learning.motors)} motors on their own "
                  "limb. The two twitch directions' load-cell weights correlate with r = "
                  f"{learning.direction_agreement:.2f} ("
                  + ", ".join(f"{role} servos {r:.2f}"
                              for role, r in learning.direction_agreement_by_role.items())
                  + "; 1 is a linear response); the feet moved at most "
                  f"{1000 * learning.foot_drift.max():.1f} mm while twitching.",
                  "", *markdown_table(["limb", *learning.limbs],
                                      ([l, *(f"{x:+.2f}" for x in row)]
                                       for l, row in zip(learning.limbs, learning.k)))]
        lines += ["", "K (eq. 8, normalised): row i is limb i, column j the feedback from limb j.",
                  ""] + [f"![{p.stem}]({p.name})" for p in learn_figs] + [""]
    lines += ["## Parameters and versions", "", "```json",
              json.dumps({"settings": doc["settings"], "initial_phases": doc["initial_phases"],
                          "versions": doc["versions"]}, indent=1), "```", ""]
    return folder.write_text("report.md", "\n".join(lines))


def _emerged(doc: dict) -> list[str]:
    """The report's "What emerged": the summary table and what its numbers mean."""
    s = doc["settings"]
    return ["## What emerged", "", *markdown_table(["", ""], summary_rows(doc)),
            "", "Convergence time: the earliest time after which every pairwise phase difference "
            f"stays within {s['convergence_tolerance']:g} rad of its final value (circular mean "
            f"over the last cycle) for the rest of the walk, at least "
            f"{s['convergence_hold_cycles']} cycles. Speed and radius of curvature (least-squares "
            "circle through the body's path averaged over each stride) are measured from "
            "convergence on (or over the second half of the walk if it never converged); speed "
            "is along the body's forward axis as it turns. Phases: each limb's phase minus the "
            "first limb's, averaged over the last cycle.", ""]
