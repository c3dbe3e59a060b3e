"""The inputs of a walk as a user gives them, read and checked before anything is written: the
coefficients (``learned``, ``simple`` or a JSON file), initial phases, a hard-coded gait's
offsets and waypoints. Each bad one is a :class:`~modkit.runs.request.RunError` that says what
was wrong and what would be valid."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from modkit import controller
from modkit.export.compiler import CompiledRobot
from modkit.io.options import MAX_WAYPOINTS, PHASE, WAYPOINT, numbers
from modkit.io.schema import Range, excerpt, quote
from modkit.io.userfiles import read_json
from modkit.runs.request import Coefficients, RunError, random_phases
from modkit.sim.learning import OMEGA
from modkit.sim.steering import REACHED

NAMED_GAITS = {"trot": controller.TROT, "tripod": controller.TRIPOD, "bipod": controller.BIPOD}
K_ENTRY = Range(-100.0, 100.0)  # a learned K is normalised to [-1, 1] (eq. 8); room for others
SIGMA = Range(0.0, 1e4)  # feedback strength, eq. (3); the shipped robots learn about 1-10


def simple_coefficients(compiled: CompiledRobot) -> Coefficients:
    """Eq. (1): each limb's own cell only (the one nearest its foot), sigma from section IV."""
    m = compiled.limb_map
    n, cells = len(m.limbs), len(m.load_cells)
    K = np.hstack([controller.simple_tegotae(n), np.zeros((n, cells - n))])
    return Coefficients(K, controller.sigma_from_k(K, OMEGA, m.weight, m.own_cells()), "simple")


def coefficients(mode: str, compiled: CompiledRobot) -> Coefficients | None:
    """The coefficients ``--coefficients`` names: None for ``learned`` (learned by twitching in
    the run), eq. (1) for ``simple``, or a JSON file's ``k`` (and ``sigma``)."""
    if mode == "learned":
        return None
    if mode == "simple":
        return simple_coefficients(compiled)
    return coefficient_file(Path(mode), compiled)


def coefficient_file(path: Path, compiled: CompiledRobot) -> Coefficients:
    """A JSON file's ``k`` (a limbs x load cells matrix, e.g. a learning.json), its ``sigma``
    (or section IV's from its K) and, for a robot with body servos, its ``body_coupling``,
    checked against ``compiled``'s limbs and servos."""
    m = compiled.limb_map
    n, cells = len(m.limbs), len(m.load_cells)
    labels = [l.label for l in m.limbs]
    shape = f"{n}x{cells}" + ("" if cells == n else f" (limbs x load cells: {', '.join(m.cell_labels)})")
    expected = (f"expected 'learned', 'simple', or a JSON file with 'k', a {shape} list of "
                f"numbers within {K_ENTRY}, for the limbs {', '.join(labels)} (e.g. a learning.json)")
    doc = read_json(path, "a coefficient file")
    if not isinstance(doc, dict) or "k" not in doc:
        raise RunError(f"{path}: {expected}")
    if not _is_matrix(doc["k"], n, cells):
        raise RunError(f"{path}: 'k' must be a {shape} matrix of numbers within {K_ENTRY}: "
                       f"{m.robot} has {n} limbs ({', '.join(labels)})")
    K = np.array(doc["k"], dtype=float)
    limbs = doc.get("limbs", labels)
    if not (isinstance(limbs, list) and all(isinstance(x, str) for x in limbs)):
        raise RunError(f"{path}: 'limbs' must be a list of limb labels such as "
                       f"{', '.join(labels)}, not {quote(limbs)}")
    if limbs != labels:
        raise RunError(f"{path}: 'k' is for the limbs {excerpt(', '.join(limbs))}, "
                       f"but {m.robot} has {', '.join(labels)}")
    sigma = _file_sigma(path, doc.get("sigma"), K, compiled)
    return Coefficients(K, float(sigma), f"file {excerpt(path.name)}",  # printable: it titles figures
                        _file_body_coupling(path, doc, compiled))


def _file_sigma(path: Path, sigma, K: np.ndarray, compiled: CompiledRobot) -> float:
    """A coefficient file's ``sigma``, or section IV's from its ``K`` when it has none."""
    m = compiled.limb_map
    if sigma is None:  # section IV's sigma from the file's K, which must allow one
        try:
            sigma = controller.sigma_from_k(K, OMEGA, m.weight, m.own_cells())
        except controller.ControllerError as exc:
            raise RunError(f"{path}: has no 'sigma', and its 'k' gives none (section IV): {exc}; "
                           "give 'sigma'") from None
        if sigma not in SIGMA:
            raise RunError(f"{path}: has no 'sigma', and the one its 'k' gives (section IV) is "
                           f"{quote(sigma)}; valid: {SIGMA}; give 'sigma'")
    if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or sigma not in SIGMA:
        raise RunError(f"{path}: 'sigma' is {quote(sigma)}; valid: {SIGMA}")
    return sigma


def _file_body_coupling(path: Path, doc: dict, compiled: CompiledRobot) -> np.ndarray | None:
    """A coefficient file's ``body_coupling`` (a learning.json's: a row per body servo, named in
    ``body_motors``, a column per limb), which drives ``compiled``'s body servos as the run that
    learned it did; None when the file has none (the body servos are then held at 0) or the robot
    has no body servos to drive."""
    m = compiled.limb_map
    body = [m.servos[i].name for i in m.body_motors]
    rows, motors = doc.get("body_coupling"), doc.get("body_motors")
    if not body or (not rows and not motors):
        return None
    if motors != body:
        raise RunError(f"{path}: 'body_motors' is {quote(motors)}, but {m.robot}'s servos of no limb "
                       f"are {quote(body)}: give the coupling of those, or leave both keys out")
    if not _is_matrix(rows, len(body), len(m.limbs)):
        raise RunError(f"{path}: 'body_coupling' must be a {len(body)}x{len(m.limbs)} matrix (body servos "
                       f"{', '.join(body)} x limbs {', '.join(l.label for l in m.limbs)}) of numbers "
                       f"within {K_ENTRY}")
    return np.array(rows, dtype=float)


def _is_matrix(value, n: int, columns: int) -> bool:
    """``value`` is an ``n`` x ``columns`` list of lists of numbers within :data:`K_ENTRY`."""
    return isinstance(value, list) and len(value) == n and all(
        isinstance(row, list) and len(row) == columns and all(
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
        return random_phases(seed, n)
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


def waypoints(text: str) -> tuple[tuple[float, float], ...]:
    """``--waypoints``: ``x,y;x,y;...``, metres forward and to the left of where the walk starts
    (in the frame the robot starts in); RunError for anything else."""
    points = text.split(";")
    try:
        if not 1 <= len(points) <= MAX_WAYPOINTS:
            raise ValueError
        pairs = tuple(tuple(numbers(p, WAYPOINT, "--waypoints", 2)) for p in points)
    except ValueError:
        raise RunError(f"--waypoints {quote(text)}: expected 1 to {MAX_WAYPOINTS} points x,y "
                       f"separated by ';', metres forward and to the left of the start, each "
                       f"number within {WAYPOINT} (e.g. '1,0;1,1;0,1;0,0', a 1 m square)") from None
    if all(math.hypot(x, y) < REACHED for x, y in pairs):  # reached before the first step
        raise RunError(f"--waypoints {quote(text)}: every point is within {REACHED * 100:.0f} cm of "
                       "the start, where a point counts as reached, so the walk would end before "
                       "it began; give a point farther away (e.g. '1,0;0,0', there and back)")
    return tuple((x, y) for x, y in pairs)
