"""``docs/reproduction/reproduction.md`` of ``modkit reproduce``: the paper's results (sections
III-B, V-A, V-B and V-C) with modkit's beside them, a sentence where they differ.

The paper's values are one table, :data:`PAPER`: a row per result, with the section's table it
belongs to, what is compared, the paper's value and how modkit measures it (a function of the
:class:`Reproduction`, the walks' results as plain data). The report is those tables, with the
learned K against the real robots', the omega and sigma sweep, the walks in other directions
(beyond the paper) and the parameters around them; every table is made by
:func:`~modkit.report.tables.markdown_table`.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from modkit.report.tables import markdown_table, span
from modkit.sim.learning import OMEGA

if TYPE_CHECKING:
    from modkit.sim.learning import LearningResult

TROT = "(R1L2)(R2L1)"  # the quadruped's gait in the paper (section V-A)
BIPOD = "(R1L3)(R2L2)(R3L1)"  # the hexapod's


@dataclass(frozen=True)
class Walk:
    """One walk of the reproduction as the report lists it: its name, its group (which table it
    is a row of) and when its first event came (s; None: nothing perturbs it)."""

    name: str
    group: str
    event_at: float | None = None


@dataclass(frozen=True, eq=False)
class RobotCheck:
    """A real robot beside modkit's: its K (rows and columns in the learned K's limb order), the
    walks (by name) that ended in the gait the paper reports for it, and how the learned K agrees
    with its K (``modkit.runs.hardware.MatrixAgreement.to_dict()``): Pearson correlation over the
    entries and over their magnitudes, entries of the robot's sign (of how many), and rows whose
    diagonal is the largest, learned and robot's (of how many); the learned Jacobian against the
    robot's Fig. 3 and eq. (7) against its Fig. 4 (``modkit.runs.robot_learning``'s agreements,
    ``to_dict()``; None where the paper has no such table)."""

    k: np.ndarray
    in_paper_gait: frozenset[str]
    entries_r: float
    magnitudes_r: float
    signs: int
    n_entries: int
    diagonal_largest: int
    robot_diagonal_largest: int
    rows: int
    jacobian: dict | None = None
    impact: dict | None = None


@dataclass(frozen=True, eq=False)
class Reproduction:
    """What ``modkit reproduce`` measured, as the report reads it: each walk's result
    (``CaseResult.to_dict()``, by walk name), each robot's learning, the walks in the order they
    ran, the real robots' check, each robot's reach (m of foot travel per radian of its swing
    servos), the figures (key -> file, relative to the report), how many random starts each
    comparison walked, each robot's walk duration (s), the versions, the wall time (s) and the
    workers asked for."""

    results: Mapping[str, dict]
    learned: Mapping[str, LearningResult]
    walks: Sequence[Walk]
    robots: Mapping[str, RobotCheck]
    reach: Mapping[str, float]
    figures: Mapping[str, str]
    random_starts: int
    durations: Mapping[str, float]
    versions: Mapping[str, str]
    wall_time: float
    workers: int | None = None

    def after(self, walk: str) -> dict:
        """The summary of walk ``walk`` after its event (or convergence); empty if none."""
        return self.results[walk].get("after", {})

    def group(self, group: str, robot: str = "") -> list[Walk]:
        """The walks of ``group`` (of ``robot``, if given), in the order they ran."""
        return [w for w in self.walks if w.group == group and (not robot or w.name.startswith(f"{robot} "))]

    def random(self, robot: str, who: str = "learned") -> list[dict]:
        """The summaries of ``robot``'s walks from the random starts with ``who``'s K."""
        return [self.after(f"{robot} {who} random {i}") for i in range(self.random_starts)]


# --- how modkit's values read ---------------------------------------------------------------

def _fmt_s(x) -> str:
    return "never" if x is None else f"{x:.1f} s"


def _cm(x) -> str:
    return f"{x * 100:.1f} cm/s"


def _m(r) -> str:
    if r is None:
        return "straight"
    return f"{r:.0f} m (straight)" if r > 100 else f"{r:.1f} m"


def _deg(x, unit=" deg") -> str:
    return "-" if x is None else f"{x:+.1f}{unit}"


def _counted(items: Iterable) -> list[tuple[str, int]]:
    """Each distinct item with how often it came, the most common first."""
    return Counter(str(i) for i in items).most_common()


def _spread(values, scale: float, unit: str, digits: int = 1) -> str:
    """The mean +- the standard deviation of ``values`` (NaN: not measured) times ``scale``,
    with how many and their range, to ``digits`` decimals."""
    v = np.array([x for x in values if x is not None and not math.isnan(x)], dtype=float) * scale
    if not len(v):
        return "-"
    f = lambda x: f"{x:.{digits}f}"
    return f"{f(v.mean())} +- {f(v.std())}{unit} (n = {len(v)}, {f(v.min())} to {f(v.max())})"


def _apart(doc: dict, a: str, b: str) -> float:
    """How far apart in phase limbs ``a`` and ``b`` ended, degrees in [0, 180]."""
    p = doc.get("relative_phases") or {}
    if a not in p or b not in p:
        return math.nan
    return abs(math.degrees(math.remainder(p[a] - p[b], 2 * math.pi)))


def _bipod_pairs(doc: dict, capital: bool = False) -> str:
    """How far the paper's bipod pairs of the hexapod ended apart in walk summary ``doc``."""
    pairs = [f"{a}+{b} {_apart(doc, a, b):.0f}" for a, b in (("R1", "L3"), ("R3", "L1"), ("R2", "L2"))]
    return (("The" if capital else "the") + " paper's bipod pairs R1 with L3, R3 with L1 and R2 "
            "with L2; the limbs of each pair ended this many degrees apart here: "
            + ", ".join(pairs) + ".")


def _assignment_note(lr: LearningResult) -> str:
    """Which motors eq. (7) gives to another limb, and how close their own cell came."""
    wrong = [i for i, ok in enumerate(lr.agreement) if ok is False]
    limbs: list[str | None] = list(lr.limbs)  # the first cells are the limbs' own, in limb order
    share = [lr.own_cell_margin[i] for i in wrong]  # another cell is the highest
    kinds = {lr.motor_roles[i] for i in wrong}
    reach = span(100 * min(share), 100 * max(share), unit="%")
    text = (f"Differs: {', '.join(lr.motors[i] for i in wrong)} ({' and '.join(sorted(kinds))} servos) "
            f"go to another limb; their own cell reaches {reach} of the highest.")
    if kinds == {"lift"}:
        W = lr.jacobian
        sideways = [[r for r in range(3 * c, 3 * c + 3) if r != up] for c, up in enumerate(lr.normal_rows)]
        xy = [[np.linalg.norm(W[rows, i]) for rows in sideways] for i in wrong]
        xy_share = [row[limbs.index(lr.structural_limb[i])] / max(row) for i, row in zip(wrong, xy)]
        text += (" A lift twitch rocks the robot on its diagonals: the normal (z) channels of all "
                 "cells change by about the same amount, as in the paper's Fig. 3 (37 against 37 "
                 "and -34), so eq. (7) is decided by the other two channels, and there the "
                 f"twitching limb's cell reaches only {100 * min(xy_share):.0f}-"
                 f"{100 * max(xy_share):.0f} % of the largest.")
    return text


def _diagonal_largest(k: np.ndarray) -> int:
    """Rows of ``k`` whose diagonal is the largest entry in magnitude (to 1e-9)."""
    return int(sum(abs(k[i, i]) >= np.max(np.abs(k[i])) - 1e-9 for i in range(len(k))))


# --- how modkit measures the paper's results: the cells after the paper's value --------------

Measure = Callable[[Reproduction], tuple[str, ...]]


def _assigned(robot: str) -> Measure:
    def cells(m: Reproduction) -> tuple[str, ...]:
        lr = m.learned[robot]
        same = lr.found == lr.limb_motors
        return f"{lr.found}/{lr.limb_motors}", "Same." if same else _assignment_note(lr)
    return cells


def _twitch_directions(robot: str) -> Measure:
    def cells(m: Reproduction) -> tuple[str, ...]:
        lr = m.learned[robot]
        roles = ", ".join(f"{role} servos {r:.2f}" for role, r in lr.direction_agreement_by_role.items())
        lifted = lr.direction_agreement_by_role.get("lift", 1) < 0.5
        return (f"correlation {lr.direction_agreement:.2f} ({roles}); feet moved at most "
                f"{1000 * lr.foot_drift.max():.1f} mm while twitching",
                "A lift twitch that raises a foot the other limbs can carry lifts it off the ground "
                "after a few degrees, and the load stops changing: the two directions of a lift "
                "twitch differ for that reason." if lifted else "")
    return cells


def _quadruped_k(m: Reproduction) -> tuple[str, ...]:
    k = m.learned["quadruped"].k
    n = len(k)
    checker = all(np.sign(k[i, j]) == (-1) ** (i + j + 1) for i in range(n) for j in range(n))
    dominant = _diagonal_largest(k)
    value = (f"checkerboard: {'yes' if checker else 'no'}; diagonal largest in {dominant}/{n} rows; "
             f"diagonal negative: {'yes' if np.all(np.diag(k) < 0) else 'no'}")
    if checker and dominant == n:
        return value, "Same."
    return value, ("The entries of a row are of similar size (the paper: 'each contribution has a "
                   "relatively similar importance'), so the diagonal is "
                   + ("never" if dominant == 0 else "not always") + " the largest.")


def _hexapod_k(m: Reproduction) -> tuple[str, ...]:
    k = m.learned["hexapod"].k
    dominant = _diagonal_largest(k)
    return (f"{dominant}/{len(k)} rows", "Same." if dominant == len(k) else
            "The learned couplings are less local than the paper's.")


def _gait(walk: str, paper: str, timed: bool = False, differs: Callable[[dict], str] | None = None
          ) -> Measure:
    """The gait walk ``walk`` ended in (and how soon, if ``timed``), "Same." if it is ``paper``,
    else ``differs`` of its summary (default "Differs.")."""
    def cells(m: Reproduction) -> tuple[str, ...]:
        a = m.after(walk)
        value = f"{a.get('gait')}" + (f" in {_fmt_s(a.get('convergence_time'))}" if timed else "")
        return value, "Same." if a.get("gait") == paper else (differs or (lambda _: "Differs."))(a)
    return cells


def _quadruped_convergence(m: Reproduction) -> tuple[str, ...]:
    t = m.after("quadruped learned zero").get("convergence_time")
    return _fmt_s(t), ("Faster here; sigma sets the convergence time almost alone, and it comes from "
                       "the same formula, but from a K of a different robot." if t is not None and t < 10
                       else "")


def _walked(walk: str, value: Callable[[dict], str]) -> Measure:
    """``value`` of walk ``walk``'s summary, with no note."""
    return lambda m: (value(m.after(walk)), "")


def _hexapod_bipod(m: Reproduction) -> tuple[dict, bool]:
    """The hexapod's emergent bipod for Table I: the first random start (learned K) that
    reached it, else the walk from phi = 0; and whether it is a bipod."""
    bipods = [a for a in m.random("hexapod") if a.get("gait") == BIPOD]
    return (bipods[0], True) if bipods else (m.after("hexapod learned zero"), False)


def _hexapod_tegotae(key: str) -> Measure:
    def cells(m: Reproduction) -> tuple[str, ...]:
        a, bipod = _hexapod_bipod(m)
        if key == "speed":
            return (_cm(a.get("speed", 0)) + ("" if bipod else f" (not a bipod: {a.get('gait')})"),)
        return (_m(a.get("radius_of_curvature")),)
    return cells


def _from_random_starts(robot: str, paper: str) -> Measure:
    """How many random starts (learned K) reached the paper's gait, how soon, and what else."""
    def cells(m: Reproduction) -> tuple[str, ...]:
        walks = m.random(robot)
        gaits = [a.get("gait") for a in walks]
        same = sum(g == paper for g in gaits)
        convs = [a["convergence_time"] for a in walks if a.get("convergence_time") is not None]
        others = sorted({str(g) for g in gaits if g != paper})
        value = (f"{same}/{m.random_starts} {paper}"
                 + (f"; median convergence {np.median(convs):.1f} s" if convs else "")
                 + (f"; others: {', '.join(others)}" if others else ""))
        if same == m.random_starts:
            return value, "Same."
        note = ("Every start reaches the same gait, not the paper's" if len(set(gaits)) == 1 else
                "Not every start reaches the same gait")
        return value, note + (": " + _bipod_pairs(walks[0]) if paper == BIPOD else ".")
    return cells


def _simple_from_random_starts(robot: str) -> Measure:
    def cells(m: Reproduction) -> tuple[str, ...]:
        gaits = [str(a.get("gait")) for a in m.random(robot, "simple")]
        return ", ".join(f"{g} x{gaits.count(g)}" for g in sorted(set(gaits))), ""
    return cells


def _one_cell(robot: str, keep: str) -> Measure:
    """Table II's cells of ``robot``'s walk with load cell ``keep`` only: gait, speed, radius."""
    def cells(m: Reproduction) -> tuple[str, ...]:
        a = m.after(f"{robot} only LC {keep}")
        return (f"{a.get('gait')} in {_fmt_s(a.get('convergence_time'))}", _cm(a.get("speed", 0)),
                _m(a.get("radius_of_curvature")))
    return cells


def _amputated(lost: str) -> Measure:
    """The hexapod's gait before and after losing ``lost``, and how soon it re-converged."""
    def cells(m: Reproduction) -> tuple[str, ...]:
        r = m.results[f"hexapod amputate {lost}"]
        a = r.get("after", {})
        stopped = f"; stopped: {r['failure']}" if r.get("failure") else ""
        return (f"{r.get('before', {}).get('gait')}",
                f"{a.get('gait')} ({_cm(a.get('speed', 0))}, radius {_m(a.get('radius_of_curvature'))}"
                f"{stopped})", _fmt_s(r.get("reconvergence_time")))
    return cells


@dataclass(frozen=True)
class PaperValue:
    """One result of the paper beside modkit's: the report's table it is a row of, what is
    compared (``{starts}``: how many random starts), the paper's value, and how modkit measures
    it: the row's cells after the paper's (modkit's value, then the note where they differ, or
    the table's other columns). ``column``: Table I's, "hard-coded" or "Tegotae"."""

    table: str
    result: str
    paper: str
    modkit: Measure
    column: str = ""


_LC_QUADRUPED = ("R2", "R1", "L1", "L2")
_TABLE_II = {"R3": "no straight gait", "R2": "no straight gait", "R1": "(R1L3)(R2R3L1), L2 not sync",
             "L1": "(R3L1)(R1L2L3), R2 not sync", "L2": "(R2L2)(R1L1L3), R3 not sync",
             "L3": "(R1L3)(R2L1)(R3L2)"}

PAPER: tuple[PaperValue, ...] = (
    PaperValue("Learning", "quadruped: motors assigned to their own limb, eq. (7)", "8/8",
               _assigned("quadruped")),
    PaperValue("Learning", "hexapod: motors assigned to their own limb, eq. (7)", "12/12 (Fig. 4b)",
               _assigned("hexapod")),
    PaperValue("Learning", "quadruped: the two twitch directions' load weights (Fig. 3)", "'very similar'",
               _twitch_directions("quadruped")),
    PaperValue("Learning", "hexapod: the two twitch directions' load weights (Fig. 3)", "'very similar'",
               _twitch_directions("hexapod")),
    PaperValue("Learning", "quadruped K: checkerboard signs, diagonal largest and negative (Fig. 5)",
               "yes", _quadruped_k),
    PaperValue("Learning", "hexapod K: diagonal dominates each row (Fig. 6)", "6/6 rows", _hexapod_k),
    PaperValue("Gait convergence", "quadruped, learned K, from phi = 0: gait", f"{TROT} trot",
               _gait("quadruped learned zero", TROT)),
    PaperValue("Gait convergence", "quadruped, learned K: convergence time", "about 10 s",
               _quadruped_convergence),
    PaperValue("Gait convergence", "quadruped, simple Tegotae (eq. 1): gait and convergence",
               "trot in about 30 s", _gait("quadruped simple zero", TROT, timed=True)),
    PaperValue("Gait convergence", "hexapod, learned K, from phi = 0: gait", f"{BIPOD} bipod",
               _gait("hexapod learned zero", BIPOD, differs=lambda a: "Differs: " + _bipod_pairs(a))),
    PaperValue("Gait convergence", "hexapod, learned K: convergence time", "about 25 s",
               _walked("hexapod learned zero", lambda a: _fmt_s(a.get("convergence_time")))),
    PaperValue("Gait convergence", "hexapod, simple Tegotae", "depends on the initial state",
               _walked("hexapod simple zero", lambda a: f"{a.get('gait')}")),
    PaperValue("Table I", "quadruped trot: speed", "4.9 cm/s",
               lambda m: (_cm(m.after("quadruped hard-coded trot").get("speed", 0)),), "hard-coded"),
    PaperValue("Table I", "quadruped trot: speed", "4.6 cm/s",
               lambda m: (_cm(m.after("quadruped learned zero").get("speed", 0)),), "Tegotae"),
    PaperValue("Table I", "quadruped trot: radius of curvature", "5.8 m",
               lambda m: (_m(m.after("quadruped hard-coded trot").get("radius_of_curvature")),),
               "hard-coded"),
    PaperValue("Table I", "quadruped trot: radius of curvature", "7.6 m",
               lambda m: (_m(m.after("quadruped learned zero").get("radius_of_curvature")),), "Tegotae"),
    PaperValue("Table I", "hexapod bipod: speed", "6.2 cm/s",
               lambda m: (_cm(m.after("hexapod hard-coded bipod").get("speed", 0)),), "hard-coded"),
    PaperValue("Table I", "hexapod bipod: speed", "5.6 cm/s", _hexapod_tegotae("speed"), "Tegotae"),
    PaperValue("Table I", "hexapod bipod: radius of curvature", "37 m",
               lambda m: (_m(m.after("hexapod hard-coded bipod").get("radius_of_curvature")),),
               "hard-coded"),
    PaperValue("Table I", "hexapod bipod: radius of curvature", "8.5 m", _hexapod_tegotae("radius"),
               "Tegotae"),
    *(row for robot, paper in (("quadruped", TROT), ("hexapod", BIPOD)) for row in (
        PaperValue("Robustness", f"{robot}: {{starts}} random initial phase sets, learned K",
                   f"all {paper}", _from_random_starts(robot, paper)),
        PaperValue("Robustness", f"{robot}: the same starts with simple Tegotae",
                   "(quadruped trot; hexapod depends on the start)", _simple_from_random_starts(robot)))),
    PaperValue("Robustness", "hexapod from a tripod start", "bipod, about 50 s",
               _gait("hexapod learned tripod start", BIPOD, timed=True,
                     differs=lambda a: _bipod_pairs(a, capital=True))),
    *(PaperValue("Table II", f"quadruped, LC {keep}", "trot in about 30 s", _one_cell("quadruped", keep))
      for keep in _LC_QUADRUPED),
    *(PaperValue("Table II", f"hexapod, LC {keep}", paper, _one_cell("hexapod", keep))
      for keep, paper in _TABLE_II.items()),
    PaperValue("Amputation", "R1+L2", "trot of the remaining limbs (R2L3)(R3L1)", _amputated("R1+L2")),
    PaperValue("Amputation", "R2+L3", "trot (R1L2)(R3L1)", _amputated("R2+L3")),
)
"""The paper's results, in the report's order."""

PERTURBED = "same gait after"  # the paper's value for every walk an event perturbs (section V-B)


def paper_value(table: str, result: str, column: str = "") -> str:
    """The paper's value of ``result`` in ``table`` (and Table I's ``column``)."""
    return next(v.paper for v in PAPER if (v.table, v.result, v.column) == (table, result, column))


def _paper_rows(m: Reproduction, table: str) -> list[list[str]]:
    """The rows of ``table``: what is compared, the paper's value, then modkit's cells."""
    return [[v.result.format(starts=m.random_starts), v.paper, *v.modkit(m)]
            for v in PAPER if v.table == table]


# --- the report, section by section ---------------------------------------------------------

def _images(m: Reproduction, keys: Iterable[str]) -> str:
    return "\n".join(f"![{k}]({m.figures[k]})" for k in keys) + "\n"


def _preamble(m: Reproduction) -> list[str]:
    return [
        "# Reproduction of the paper's results with modkit\n",
        "Generated by `modkit reproduce` (do not edit by hand). Paper: *Emergent adaptive gait "
        "generation through Hebbian sensor-motor maps by morphological probing*. Robots: the "
        "shipped `designs/quadruped.yaml` and `designs/hexapod.yaml`, simulated in MuJoCo. "
        f"{len(m.walks)} walks, {m.wall_time:.0f} s of wall time. Every walk's seed, parameters "
        "and result are in `reproduction.json` beside this file.\n",
        "How to read it: the paper's value and modkit's side by side, with a sentence where "
        "they differ. Gaits are the groups of limbs moving in phase; convergence time is the "
        "earliest time after which every pairwise phase difference, averaged over each cycle, "
        "stays within 0.3 rad of its average over the last cycle for the rest of the walk. Speeds "
        "and radii are measured after convergence.\n"]


RESULT_HEADER = ("result", "paper", "modkit", "note")


def _learning(m: Reproduction) -> list[str]:
    return ["## Learning (section III-B)\n", *markdown_table(RESULT_HEADER, _paper_rows(m, "Learning")),
            "", _images(m, ("quadruped jacobian", "quadruped assignment", "hexapod assignment",
                            "quadruped k", "hexapod k")),
            *_against_the_robots(m)]


def _matrices(learned: np.ndarray, robot: np.ndarray, limbs: Sequence[str]) -> list[str]:
    """Both matrices in one markdown table: the learned K's columns, then the robot's."""
    header = ["limb i", *limbs, f"robot: {limbs[0]}", *limbs[1:]]
    return markdown_table(header, ([limbs[i], *(f"{v:+.2f}" for v in (*learned[i], *robot[i]))]
                                   for i in range(len(limbs))))


def _robot_row(m: Reproduction, name: str) -> list[str]:
    """How robot ``name``'s learned K agrees with the real robot's, and whether the learned K
    and the robot's walk the paper's gait, from phi = 0 and from the random starts."""
    lr, r = m.learned[name], m.robots[name]
    who = ("learned", "robot K")
    zero = " / ".join(f"{'yes' if f'{name} {k} zero' in r.in_paper_gait else 'no'} "
                      f"({m.after(f'{name} {k} zero').get('gait')})" for k in who)
    starts = [[f"{name} {k} random {i}" for i in range(m.random_starts)] for k in who]
    random = " / ".join(f"{sum(w in r.in_paper_gait for w in walks)}/{m.random_starts}" for walks in starts)
    return [name, f"{lr.found}/{lr.limb_motors}", f"{r.entries_r:.2f}", f"{r.magnitudes_r:.2f}",
            f"{r.signs}/{r.n_entries}",
            f"{r.diagonal_largest}/{r.rows} / {r.robot_diagonal_largest}/{r.rows}", zero, random]


def _against_the_robots(m: Reproduction) -> list[str]:
    """The learned K against the real robots' (the simulated kit against the robots' data), and
    the robots' K walked on the simulated robots."""
    rows = [_robot_row(m, name) for name in m.learned]
    L = ["### The learned K against the real robots' K\n",
         "The real robots' matrices (Fig. 5b, 6b, published with their firmware) are a check "
         "only: the learner never reads them. Agreement: Pearson correlation over the entries and "
         "over their magnitudes, entries of the same sign, rows whose diagonal is the largest. "
         "The robots' K is also walked on modkit's robots (sigma from the same formula): that "
         "tests the walking model apart from the learning.\n",
         *markdown_table(["robot", "own limb, eq. (7)", "r (entries)", "r (magnitudes)", "same sign",
                          "diagonal largest (learned / robot)",
                          "paper's gait from phi = 0: learned K / robot's K",
                          f"from {m.random_starts} random starts: learned K / robot's K"], rows), ""]
    for name, lr in m.learned.items():
        L += [f"{name}: K learned in modkit, then the real robot's (columns: load cell j):\n",
              *_matrices(lr.k, m.robots[name].k, lr.limbs), ""]
    return L + [_images(m, ("quadruped robot k", "hexapod robot k")), *_jacobians(m)]


def _jacobians(m: Reproduction) -> list[str]:
    """What the robots learned before K: the quadruped's Jacobian (Fig. 3) and the eq. (7)
    tables (Fig. 4a, 4b) against modkit's, matched by limb and role (the paper's hip is modkit's
    lift servo, its knee the swing servo)."""
    rows = []
    for name, r in m.robots.items():
        j, i = r.jacobian, r.impact
        rows.append([name, "-" if j is None else f"{j['load_z_r']:+.2f}, {j['load_z_signs']}/64 signs",
                     "-" if j is None else f"{j['gyro_r']:+.2f} ({j['gyro_r_unsigned']:+.2f})",
                     "-" if j is None else ("yes" if j["hips_roll_alike"] else "no"),
                     "-" if j is None else f"{j['off_axis_ratio']:.2f}",
                     "-" if i is None else f"{i['figure']}: {i['r']:+.2f}",
                     "-" if i is None else f"{i['by_limb_min']:+.2f}"])
    return ["### The learned Jacobian against the real robots' (Fig. 3, Fig. 4)\n",
            "Matched by limb and role (the paper's hip is modkit's lift servo, its knee the swing "
            "servo), in the robots' own motor and cell numbering (`modkit/runs/robot_learning.py`). "
            "Pearson r over Fig. 3's four load-cell z rows (and how many of their 64 entries have the "
            "robot's sign) and over its three gyro rows (read as through an IMU turned by half a "
            "revolution about one of its axes, if that agrees better: the IMU's mounting on the robot "
            "is unknown; in brackets as read). The robot's hips all roll the body one way, and its "
            "largest knee roll or motor pitch is 0.21 of its smallest hip roll (18 of 86). For scale: "
            "a table that marks each motor's own cell alone (1, else 0) correlates 0.72 with Fig. 4a "
            "and 0.87 with Fig. 4b.\n",
            *markdown_table(["robot", "load-cell z rows (Fig. 3)", "gyro rows (Fig. 3)",
                             "every hip rolls one way", "largest knee roll or pitch / smallest hip roll",
                             "eq. (7) table", "eq. (7) limb by limb (lowest r)"], rows), "",
            _images(m, [k for k in ("quadruped robot jacobian", "quadruped robot impact",
                                    "hexapod robot impact") if k in m.figures])]


def _convergence(m: Reproduction) -> list[str]:
    return ["## Gait convergence (section V-A)\n",
            *markdown_table(RESULT_HEADER, _paper_rows(m, "Gait convergence")), "",
            _images(m, ("quadruped gait", "hexapod gait"))]


def _table_i(m: Reproduction) -> list[str]:
    """Table I: the paper's hard-coded and emergent (Tegotae) gaits' speed and radius, and
    modkit's, with what they say about reach and straightness."""
    rows = []
    for result in dict.fromkeys(v.result for v in PAPER if v.table == "Table I"):
        row = [result]
        for column in ("hard-coded", "Tegotae"):
            v = next(v for v in PAPER if (v.table, v.result, v.column) == ("Table I", result, column))
            row += [v.paper, *v.modkit(m)]
        rows.append(row)
    header = ["", "paper HC", "modkit HC", "paper Tegotae", "modkit Tegotae (learned K)"]
    return ["## Table I: speed and straightness\n", *markdown_table(header, rows), "\n" + _table_i_note(m)]


def _table_i_note(m: Reproduction) -> str:
    """Whether the emergent gaits are slower and less straight than the hard-coded ones, as in
    the paper, and how far the feet reach."""
    pairs = (("quadruped", m.after("quadruped hard-coded trot"), m.after("quadruped learned zero")),
             ("hexapod", m.after("hexapod hard-coded bipod"), _hexapod_bipod(m)[0]))
    slower = [f"the {n}" for n, hc, em in pairs if em.get("speed", 0) < hc.get("speed", 0)]
    curve = [f"the {n} ({_m(hc.get('radius_of_curvature'))} against {_m(em.get('radius_of_curvature'))})"
             for n, hc, em in pairs
             if (hc.get("radius_of_curvature") or math.inf) > (em.get("radius_of_curvature") or math.inf)]
    radius = lambda robot, column: paper_value("Table I", f"{robot}: radius of curvature", column)
    reach = m.reach
    return ("Speeds are along the body's forward axis as it turns. They are of the same order as the "
            "paper's; " + ("as in the paper, the emergent gaits are a little slower than the hard-coded "
                           "ones." if len(slower) == len(pairs) else
                           "the paper's emergent gaits are a little slower than its hard-coded ones; "
                           f"here that holds for {' and '.join(slower) or 'neither robot'}.")
            + " The speed measures the legs' reach, which the paper does not give: modkit's estimate "
            f"swings the foot {1000 * reach['quadruped']:.0f} mm per radian (quadruped) and "
            f"{1000 * reach['hexapod']:.0f} (hexapod), so a 20 degree swing moves it "
            f"{1000 * reach['quadruped'] * math.radians(20):.0f} mm each way; the shin row of "
            "`python benchmarks/calibrate.py` walks the same robots with an 80 mm shin, 40 mm more "
            "reach. In the paper the hard-coded gait walked straighter for the hexapod "
            f"({radius('hexapod bipod', 'hard-coded')} against {radius('hexapod bipod', 'Tegotae')}) "
            "and the emergent one for the quadruped "
            f"({radius('quadruped trot', 'Tegotae')} against {radius('quadruped trot', 'hard-coded')}); "
            "here the hard-coded ones walk straighter for "
            + (" and ".join(curve) if curve else "neither robot") + ".\n")


def _perturbed(m: Reproduction, robot: str, walk: Walk) -> list[str]:
    """The row of a walk an event perturbs: its gait before and after, and how soon it came back."""
    r = m.results[walk.name]
    return [f"{walk.name[len(robot) + 1:]} at {walk.event_at:g} s ({robot})", PERTURBED,
            f"{r.get('before', {}).get('gait')} -> {r.get('after', {}).get('gait')}, back in "
            f"{_fmt_s(r.get('reconvergence_time'))}", ""]


def _robustness(m: Reproduction) -> list[str]:
    """Section V-B: random starts, the tripod start, the perturbations, Table II (one load cell
    kept) and the amputations."""
    perturbed = [_perturbed(m, robot, w) for robot in m.learned for w in m.group("perturbation", robot)]
    at = {w.event_at for w in m.group("amputation")}
    when = f" at {', '.join(f'{t:g}' for t in sorted(t for t in at if t is not None))} s" if at else ""
    return ["## Robustness (section V-B)\n",
            *markdown_table(RESULT_HEADER, [*_paper_rows(m, "Robustness"), *perturbed]), "",
            "### Table II: one load cell kept\n",
            *markdown_table(["robot, load cell kept", "paper", "modkit", "speed", "radius"],
                            _paper_rows(m, "Table II")), "",
            "### Amputation (Fig. 9e2)\n",
            *markdown_table([f"limbs amputated{when}", "paper", "modkit before",
                             "modkit after (remaining limbs)", "re-convergence"],
                            _paper_rows(m, "Amputation")),
            "\nThe paper writes the first case as (R2L3)(R1L3), which names L3 twice; the remaining "
            "limbs are R2, R3, L1 and L3, and the trot it describes pairs them diagonally.\n"]


def _transitions(m: Reproduction) -> list[str]:
    """Section V-C: the quadruped's gait over omega and sigma."""
    scales = (0.5, 1.0, 2.0)
    rows = [[f"{w:.2f}", *(m.after(f"quadruped sweep omega {w:.2f} sigma x{c:g}").get("gait", "-")
                           for c in scales)] for w in (OMEGA / 2, OMEGA, 2 * OMEGA)]
    return ["## Gait transitions (section V-C)\n",
            "The paper saw no gait transitions when changing omega or sigma. modkit's quadruped, "
            "walked from phi = 0 with the learned K:\n",
            *markdown_table(["omega (rad/s)", *(f"sigma x{c:g}" for c in scales)], rows), ""]


def _directions(m: Reproduction) -> list[str]:
    """Walking in other directions (beyond the paper, issue 13): each robot sent sideways,
    backwards and turning in place."""
    rows = []
    for w in m.group("directions"):
        r = m.results[w.name]
        c, a = r.get("command") or {}, r.get("after", {})
        along, drift = c.get("speed_along_command"), c.get("drift")
        name = f"{w.name} (stopped: {r['failure']})" if r.get("failure") else w.name
        rows.append([name, a.get("gait", "-"), "-" if along is None else _cm(along),
                     _deg(c.get("heading_error")), "-" if drift is None else _cm(drift),
                     _deg(a.get("yaw_rate"), " deg/s")])
    table = markdown_table(["robot, command", "gait", "speed along the command", "heading error",
                            "drift across", "yaw rate"], rows)
    return ["## Directions (beyond the paper)\n",
            "The paper names steering as future work. From the same twitch session, each limb's push "
            "in stance (its load cell's tangential weights of the Jacobian, in the body's frame) sets "
            "its swing servo's signed share of the amplitude for a commanded heading or turn; K and "
            "the lift servos are those of every direction (`docs/directions.md`). Walked from "
            "phi = 0, measured from convergence on; heading error = direction of travel minus the "
            "command.\n",
            *table, "", *_heading_zero(m)]


def _heading_zero(m: Reproduction) -> list[str]:
    """Each robot sent ahead (heading 0) from the random starts, against the same starts walked
    without a command."""
    rows = []
    for name in ("quadruped", "hexapod"):
        plain = m.random(name)
        ahead = [m.after(f"{name} heading 0 random {i}") for i in range(m.random_starts)]
        gaits = lambda docs: ", ".join(f"{g} x{n}" for g, n in _counted(d.get("gait") for d in docs))
        of = lambda docs, key: [d.get(key, math.nan) for d in docs]
        measured = (("speed", 100, " cm/s", 2), ("crab_angle", 1, " deg", 1))
        rows.append([name, gaits(plain), gaits(ahead),
                     *(_spread(of(docs, key), scale, unit, digits) for key, scale, unit, digits in measured
                       for docs in (plain, ahead))])
    return ["Sent ahead (heading 0) against no command (the limb map's swing signs), from the same "
            f"{m.random_starts} random starts (learned K): the shares for heading 0 come from the learned "
            "pushes, not the limb map's +-1, so the walk may differ. Crab angle: the direction of "
            "travel in the body's frame, from its forward axis (positive: to its left).\n",
            *markdown_table(["robot", "gaits, no command", "gaits, heading 0", "speed, no command",
                             "speed, heading 0", "crab angle, no command", "crab angle, heading 0"], rows),
            ""]


def _parameters(m: Reproduction) -> list[str]:
    seeds = {lr.seed for lr in m.learned.values()}
    doc = {"versions": dict(m.versions), "random_starts": m.random_starts,
           "durations_s": dict(m.durations), "sigma": {n: lr.sigma for n, lr in m.learned.items()},
           "learning_seed": seeds.pop() if len(seeds) == 1 else {n: lr.seed for n, lr in m.learned.items()},
           "workers": m.workers}
    return ["## Parameters and versions\n", "```json\n" + json.dumps(doc, indent=1) + "\n```\n"]


def reproduction_markdown(m: Reproduction) -> str:
    """The report's markdown: the paper's results beside modkit's, section by section."""
    sections = (_preamble, _learning, _convergence, _table_i, _robustness, _transitions, _directions,
                _parameters)
    return "\n".join(line for section in sections for line in section(m))
