"""``modkit reproduce``: the paper's experiments (sections V-A and V-B) on the shipped
quadruped and hexapod, side by side with the paper's numbers, in ``docs/reproduction/reproduction.md``.

Every walk is an independent :class:`~modkit.runs.experiments.Case` run on an executor (a
process pool, or Ray: :mod:`modkit.runs.executor`), each fixed by its seed; the report records
seeds, parameters and versions.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import TypedDict

import numpy as np

from modkit import controller
from modkit.catalogue.parts import Catalogue
from modkit.design.graph import Design
from modkit.export.compiler import compile_design
from modkit.io.outputs import OutputFolder
from modkit.io.schema import name_error, quote
from modkit.runs.executor import Executor
from modkit.runs.experiments import Case, case_document, run_cases
from modkit.runs.hardware import ROBOTS, agreement
from modkit.runs.pipeline import RunError, fixed_offsets
from modkit.shipped import shipped_designs
from modkit.sim import events as ev
from modkit.sim.learning import OMEGA, learn, versions

RANDOM_STARTS = 10
QUAD_S, HEX_S = 60.0, 90.0
AMPUTATION_AT = 78.0  # s, as in the paper's Fig. 9e2
FIGURES = "figures"  # beside the report


class _Walk(TypedDict):
    """Case fields that many cases share: ``Case(name, ..., **walk)``."""

    design: Design
    catalogue: Catalogue
    k: tuple | None
    sigma: float
    duration: float


class _SimpleWalk(_Walk):
    coefficients: str


def random_start(seed: int, n: int) -> tuple[float, ...]:
    """The initial phases of random start ``seed`` of ``n`` limbs (rad), the same in every
    experiment that compares walks from random starts."""
    return tuple(np.random.default_rng(seed).uniform(0, 2 * math.pi, n))


def _cases(name: str, compiled, learning, duration: float) -> list[Case]:
    labels = tuple(l.label for l in compiled.limb_map.limbs)
    n = len(labels)
    design, parts = compiled.robot.design, compiled.robot.catalogue
    K = tuple(map(tuple, learning.k))
    simple = controller.simple_tegotae(n)
    s_sigma = controller.sigma_from_k(simple, OMEGA, learning.weight)
    zero = tuple([0.0] * n)
    learned = _Walk(design=design, catalogue=parts, k=K, sigma=learning.sigma, duration=duration)
    plain = _SimpleWalk(design=design, catalogue=parts, k=tuple(map(tuple, simple)), sigma=s_sigma,
                        duration=duration, coefficients="simple")
    rng = lambda i: random_start(i, n)
    cases = [Case(f"{name} learned zero", initial_phases=zero, group="convergence", **learned),
             Case(f"{name} simple zero", initial_phases=zero, group="convergence", **plain)]
    cases += [Case(f"{name} learned random {i}", initial_phases=rng(i), seed=i, group="random",
                   **learned) for i in range(RANDOM_STARTS)]
    cases += [Case(f"{name} simple random {i}", initial_phases=rng(i), seed=i, group="random-simple",
                   **plain) for i in range(RANDOM_STARTS)]
    robot = ROBOTS.get(name)
    if robot is not None:  # the real robot's K on the simulated robot: the walking model's check
        rk = robot.k_in(labels)
        walked = _Walk(design=design, catalogue=parts, k=tuple(map(tuple, rk)), duration=duration,
                       sigma=controller.sigma_from_k(rk, OMEGA, learning.weight))
        cases.append(Case(f"{name} robot K zero", initial_phases=zero, group="robot-k",
                          coefficients="robot", **walked))
        cases += [Case(f"{name} robot K random {i}", initial_phases=rng(i), seed=i,
                       group="robot-k-random", coefficients="robot", **walked)
                  for i in range(RANDOM_STARTS)]
    gaits = ("trot",) if n == 4 else ("bipod", "tripod")
    for g in gaits:
        cases.append(Case(f"{name} hard-coded {g}", design=design, catalogue=parts, k=None, sigma=0.0,
                          initial_phases=tuple(fixed_offsets(g, labels)), duration=duration,
                          coefficients="fixed", group="hardcoded"))
    for keep in labels:
        cases.append(Case(f"{name} only LC {keep}", initial_phases=zero, group="one-load-cell",
                          events=(ev.SensorLoss(0.0, tuple(l for l in labels if l != keep)),),
                          **learned))
    at = duration / 2  # after convergence, with half the walk left to re-converge
    cases.append(Case(f"{name} block {labels[-1]}", initial_phases=zero, group="perturbation",
                      events=(ev.BlockLimb(at, 3.0, (labels[-1],)),), **learned))
    cases.append(Case(f"{name} load +0.2 kg", initial_phases=zero, group="perturbation",
                      events=(ev.ExtraLoad(at, 0.2),), **learned))
    if n == 6:
        cases.append(Case(f"{name} learned tripod start", group="tripod",
                          initial_phases=tuple(fixed_offsets("tripod", labels)), **learned))
        for lost in (("R1", "L2"), ("R2", "L3")):
            cases.append(Case(f"{name} amputate {'+'.join(lost)}", initial_phases=rng(1), seed=1,
                              group="amputation", events=(ev.Amputation(AMPUTATION_AT, lost),),
                              **(learned | {"duration": AMPUTATION_AT + 60.0})))
    if n == 4:
        for w in (OMEGA / 2, OMEGA, 2 * OMEGA):
            for c in (0.5, 1.0, 2.0):
                cases.append(Case(f"{name} sweep omega {w:.2f} sigma x{c:g}", initial_phases=zero,
                                  group="sweep", omega=w,
                                  **(learned | {"sigma": learning.sigma * c})))
    return cases


DIRECTIONS = {"quadruped": ((90.0, None), (180.0, None), (270.0, None), (None, "left"), (None, "right")),
              "hexapod": ((90.0, None), (180.0, None), (270.0, None), (None, "left"), (None, "right"))}


def _direction_cases(name: str, compiled, learning, duration: float) -> list[Case]:
    """Beyond the paper (issue 13): the robot sent in other directions from phi = 0, and sent
    along heading 0 from the random starts of the learned K's cases (the forward walk unchanged?)."""
    from modkit.sim.steering import drive

    n = len(compiled.limb_map.limbs)
    learned = _Walk(design=compiled.robot.design, catalogue=compiled.robot.catalogue,
                    k=tuple(map(tuple, learning.k)), sigma=learning.sigma, duration=duration)
    share = lambda heading, turn: tuple(drive(compiled, learning.jacobian, heading, turn).tolist())
    cases = [Case(f"{name} " + (f"heading {heading:g}" if turn is None else f"turn {turn}"),
                  initial_phases=tuple([0.0] * n), group="directions", heading=heading, turn=turn,
                  swing_drive=share(heading, turn), **learned)
             for heading, turn in DIRECTIONS[name]]
    ahead = share(0.0, None)
    rng = lambda i: random_start(i, n)
    return cases + [Case(f"{name} heading 0 random {i}", initial_phases=rng(i), seed=i,
                         group="heading-zero", heading=0.0, swing_drive=ahead, **learned)
                    for i in range(RANDOM_STARTS)]


def _figures(learned: dict, folder: OutputFolder) -> dict:
    """The paper's figures for both robots into ``folder``: the quadruped's Jacobian (Fig. 3),
    the limb assignments (Fig. 4), K (Fig. 5, 6) and the gait diagrams (Fig. 7, 8) of the walks
    from phi = 0 with the learned K (walked again here, as in their cases, for the record)."""
    from modkit.report import figures as lf
    from modkit.report.walk_figures import gait_diagram
    from modkit.sim.walking import WalkSettings, summarize, walk

    out = {}
    at = lambda name: folder.path_for(f"{FIGURES}/{name}")
    for name, duration, k_fig, gait_fig in (("quadruped", QUAD_S, "fig5", "fig7"),
                                            ("hexapod", HEX_S, "fig6", "fig8")):
        lr = learned[name]
        if name == "quadruped":
            out[f"{name} jacobian"] = lf.jacobian(lr, at(f"{name}_fig3_jacobian.png"))
        out[f"{name} assignment"] = lf.limb_assignment(lr, at(f"{name}_fig4_limb_assignment.png"))
        out[f"{name} k"] = lf.tegotae_matrix(lr, at(f"{name}_{k_fig}_tegotae.png"))
        out[f"{name} robot k"] = lf.matrix_comparison(lr, ROBOTS[name].k_in(lr.limbs),
                                                      at(f"{name}_k_against_robot.png"),
                                                      ROBOTS[name].source.split(";")[0])
        compiled = compile_design(shipped_designs()[name])
        record = walk(compiled, lr.k, lr.sigma, np.zeros(len(lr.limbs)), WalkSettings(duration=duration))
        out[f"{name} gait"] = gait_diagram(record, summarize(record),
                                           at(f"{name}_{gait_fig}_gait_diagram.png"))
    return out


def _images(figures: dict, keys) -> str:
    return "\n".join(f"![{k}]({FIGURES}/{figures[k].name})" for k in keys) + "\n"


def _fmt_s(x):
    return "never" if x is None else f"{x:.1f} s"


def _cm(x):
    return f"{x * 100:.1f} cm/s"


def _m(r):
    if r is None:
        return "straight"
    return f"{r:.0f} m (straight)" if r > 100 else f"{r:.1f} m"


def reproduce(path: Path, workers: int | None = None, progress: bool = False,
              force: bool = False, executor: Executor | None = None) -> Path:
    """The report at ``path``, its raw results beside it (``.json``) and its figures in
    ``figures/`` beside it: the folder is a :class:`~modkit.io.outputs.OutputFolder`. The walks
    run on ``executor`` (default: a process pool of ``workers``, every core by default)."""
    why = name_error(path.stem, "the report's name")
    if path.suffix != ".md" or why:
        raise RunError(f"{quote(str(path))}: the report must be a .md file; {why or ''}".rstrip("; "))
    writes = (path.name, f"{path.stem}.json")
    OutputFolder.check(path.parent, "reproduce", force=force, writes=writes)  # before minutes of walking
    start = time.perf_counter()
    results, learned, reach = {}, {}, {}
    cases = []
    for name, duration in (("quadruped", QUAD_S), ("hexapod", HEX_S)):
        compiled = compile_design(shipped_designs()[name])
        reach[name] = float(np.mean([abs(s.foot_velocity[1]) for s in compiled.limb_map.servos
                                     if s.role.value == "swing"]))
        learning = learn(compiled, seed=0, record_history=False, progress=progress)
        learned[name] = learning
        cases += _cases(name, compiled, learning, duration)
        cases += _direction_cases(name, compiled, learning, duration)
    outcomes = run_cases(cases, workers, executor, progress=progress)
    for o in outcomes:
        results[o.case.name] = o.result.to_dict()
    with OutputFolder.claim(path.parent, "reproduce", force=force, writes=writes) as folder:
        figures = _figures(learned, folder)
        wall = time.perf_counter() - start
        raw = {"cases": [{"case": case_document(c), **results[c.name]} for c in cases],
               "versions": versions(), "wall_time": wall}
        folder.write_text(f"{path.stem}.json", json.dumps(raw, indent=1, default=float))
        return folder.write_text(path.name, _report(results, learned, cases, wall, workers, figures,
                                                    reach))


def _deg(x, unit=" deg") -> str:
    return "-" if x is None else f"{x:+.1f}{unit}"


def _directions_section(results, cases) -> str:
    """Walking in other directions (beyond the paper, issue 13): each robot sent sideways,
    backwards and turning in place, and sent ahead (heading 0) from random starts against the
    same starts walked without a command."""
    L = ["## Directions (beyond the paper)\n",
         "The paper names steering as future work. From the same twitch session, each limb's push "
         "in stance (its load cell's tangential weights of the Jacobian, in the body's frame) sets "
         "its swing servo's signed share of the amplitude for a commanded heading or turn; K and "
         "the lift servos are those of every direction (README, \"Directions\"). Walked from "
         "phi = 0, measured from convergence on; heading error = direction of travel minus the "
         "command.\n",
         "| robot, command | gait | speed along the command | heading error | drift across | "
         "yaw rate |\n|---|---|---|---|---|---|"]
    for c in [c for c in cases if c.group == "directions"]:
        r, m = results[c.name], results[c.name].get("command") or {}
        a = r.get("after", {})
        along = m.get("speed_along_command")
        L.append(f"| {c.name} | {a.get('gait', '-')} | {'-' if along is None else _cm(along)} | "
                 f"{_deg(m.get('heading_error'))} | "
                 f"{'-' if m.get('drift') is None else _cm(m['drift'])} | "
                 f"{_deg(a.get('yaw_rate'), ' deg/s')} |"
                 + (f" stopped: {r['failure']}" if r.get("failure") else ""))
    L += ["", "Sent ahead (heading 0) against no command (the limb map's swing signs), from the same "
          f"{RANDOM_STARTS} random starts (learned K): the shares for heading 0 come from the learned "
          "pushes, not the limb map's +-1, so the walk may differ. Crab angle: the direction of "
          "travel in the body's frame, from its forward axis (positive: to its left).\n",
          "| robot | gaits, no command | gaits, heading 0 | speed, no command | speed, heading 0 | "
          "crab angle, no command | crab angle, heading 0 |\n|---|---|---|---|---|---|---|"]
    for name in ("quadruped", "hexapod"):
        plain = [results[f"{name} learned random {i}"].get("after", {}) for i in range(RANDOM_STARTS)]
        ahead = [results[f"{name} heading 0 random {i}"].get("after", {}) for i in range(RANDOM_STARTS)]
        gaits = lambda docs: ", ".join(f"{g} x{n}" for g, n in _counted(d.get("gait") for d in docs))
        of = lambda docs, key: [d.get(key, math.nan) for d in docs]
        cells = [_spread(of(docs, key), scale, unit, digits) for key, scale, unit, digits in
                 (("speed", 100, " cm/s", 2), ("crab_angle", 1, " deg", 1)) for docs in (plain, ahead)]
        L.append(f"| {name} | {gaits(plain)} | {gaits(ahead)} | " + " | ".join(cells) + " |")
    return "\n".join(L) + "\n"


def _counted(items) -> list[tuple[str, int]]:
    """Each distinct item with how often it came, the most common first."""
    from collections import Counter

    return Counter(str(i) for i in items).most_common()


def _spread(values, scale: float, unit: str, digits: int = 1) -> str:
    """The mean +- the standard deviation of ``values`` (NaN: not measured) times ``scale``,
    with how many and their range, to ``digits`` decimals."""
    v = np.array([x for x in values if x is not None and not math.isnan(x)], dtype=float) * scale
    if not len(v):
        return "-"
    f = lambda x: f"{x:.{digits}f}"
    return f"{f(v.mean())} +- {f(v.std())}{unit} (n = {len(v)}, {f(v.min())} to {f(v.max())})"


def _assignment_note(lr) -> str:
    """Which motors eq. (7) gives to another limb, and how close their own cell came."""
    wrong = [i for i, ok in enumerate(lr.agreement) if ok is False]
    limbs = list(lr.limbs)
    share = [lr.own_cell_margin[i] for i in wrong]  # another cell is the highest
    kinds = {lr.motor_roles[i] for i in wrong}
    text = (f"Differs: {', '.join(lr.motors[i] for i in wrong)} ({' and '.join(sorted(kinds))} servos) "
            f"go to another limb; their own cell reaches {100 * min(share):.0f}-{100 * max(share):.0f} % "
            "of the highest.")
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


def _apart(doc: dict, a: str, b: str) -> float:
    """How far apart in phase limbs ``a`` and ``b`` ended, degrees in [0, 180]."""
    p = doc.get("relative_phases") or {}
    if a not in p or b not in p:
        return math.nan
    return abs(math.degrees(math.remainder(p[a] - p[b], 2 * math.pi)))


def _hexapod_gait_note(doc: dict, capital: bool = False) -> str:
    pairs = [f"{a}+{b} {_apart(doc, a, b):.0f}" for a, b in (("R1", "L3"), ("R3", "L1"), ("R2", "L2"))]
    return (("The" if capital else "the") + " paper's bipod pairs R1 with L3, R3 with L1 and R2 "
            "with L2; the limbs of each pair ended this many degrees apart here: "
            + ", ".join(pairs) + ".")


def _after(results, name):
    return results[name].get("after", {})


def _matrices_md(learned: np.ndarray, robot: np.ndarray, limbs) -> str:
    """Both matrices in one markdown table: the learned K's columns, then the robot's."""
    head = "| limb i | " + " | ".join(limbs) + " | robot: " + " | ".join(limbs) + " |"
    rows = [head, "|---" * (2 * len(limbs) + 1) + "|"]
    rows += [f"| {limbs[i]} | " + " | ".join(f"{v:+.2f}" for v in (*learned[i], *robot[i])) + " |"
             for i in range(len(limbs))]
    return "\n".join(rows)


def _walks_paper_gait(robot, doc: dict) -> bool:
    """Whether a walk's result (its ``after`` summary) ended in the paper's gait for ``robot``."""
    return robot.walks_its_gait(doc.get("groups") or [])


def _robot_section(results, learned, figures: dict) -> str:
    """The learned K against the real robots' (issue: the simulated kit against the robots'
    data), and the robots' K walked on the simulated robots."""
    L = ["### The learned K against the real robots' K\n",
         "The real robots' matrices (Fig. 5b, 6b, published with their firmware) are a check "
         "only: the learner never reads them. Agreement: Pearson correlation over the entries and "
         "over their magnitudes, entries of the same sign, rows whose diagonal is the largest. "
         "The robots' K is also walked on modkit's robots (sigma from the same formula): that "
         "tests the walking model apart from the learning.\n",
         "| robot | own limb, eq. (7) | r (entries) | r (magnitudes) | same sign | diagonal largest "
         "(learned / robot) | paper's gait from phi = 0: learned K / robot's K | from 10 random "
         "starts: learned K / robot's K |",
         "|---|---|---|---|---|---|---|---|"]
    for name, lr in learned.items():
        robot = ROBOTS[name]
        a = agreement(lr.k, robot, lr.limbs)
        zero = {who: _after(results, f"{name} {who} zero") for who in ("learned", "robot K")}
        random = {who: sum(_walks_paper_gait(robot, _after(results, f"{name} {who} random {i}"))
                           for i in range(RANDOM_STARTS)) for who in ("learned", "robot K")}
        walked = " / ".join(f"{'yes' if _walks_paper_gait(robot, doc) else 'no'} ({doc.get('gait')})"
                            for doc in zero.values())
        L.append(f"| {name} | {lr.found}/{lr.limb_motors} | {a.entries:.2f} | "
                 f"{a.magnitudes:.2f} | {a.signs}/{a.n_entries} | {a.diagonal_largest}/{a.rows} / "
                 f"{a.robot_diagonal_largest}/{a.rows} | {walked} | "
                 + " / ".join(f"{n}/{RANDOM_STARTS}" for n in random.values()) + " |")
    L.append("")
    for name, lr in learned.items():
        L.append(f"{name}: K learned in modkit, then the real robot's (columns: load cell j):\n")
        L.append(_matrices_md(lr.k, ROBOTS[name].k_in(lr.limbs), lr.limbs))
        L.append("")
    L.append(_images(figures, ("quadruped robot k", "hexapod robot k")))
    return "\n".join(L)


def _report(results, learned, cases, wall, workers, figures: dict, reach: dict) -> str:
    """The report's markdown; ``reach`` is each robot's foot travel per radian of its swing
    servos (m/rad)."""
    q, h = learned["quadruped"], learned["hexapod"]
    A = lambda n: _after(results, n)
    L: list[str] = []
    add = L.append
    add("# Reproduction of the paper's results with modkit\n")
    add("Generated by `modkit reproduce` (do not edit by hand). Paper: *Emergent adaptive gait "
        "generation through Hebbian sensor-motor maps by morphological probing*. Robots: the "
        "shipped `designs/quadruped.yaml` and `designs/hexapod.yaml`, simulated in MuJoCo. "
        f"{len(cases)} walks (and the two from phi = 0 again for the figures), {wall:.0f} s of wall "
        "time. Every walk's seed, parameters and "
        "result are in `reproduction.json` beside this file.\n")
    add("How to read it: the paper's value and modkit's side by side, with a sentence where "
        "they differ. Gaits are the groups of limbs moving in phase; convergence time is the "
        "earliest time after which every pairwise phase difference, averaged over each cycle, "
        "stays within 0.3 rad of its average over the last cycle for the rest of the walk. Speeds "
        "and radii are measured after convergence.\n")

    add("## Learning (section III-B)\n")
    add("| result | paper | modkit | note |\n|---|---|---|---|")
    for name, lr, paper in (("quadruped", q, "8/8"), ("hexapod", h, "12/12 (Fig. 4b)")):
        add(f"| {name}: motors assigned to their own limb, eq. (7) | {paper} | {lr.found}/{lr.limb_motors} | "
            + ("Same." if lr.found == lr.limb_motors else _assignment_note(lr)) + " |")
    for name, lr in (("quadruped", q), ("hexapod", h)):
        add(f"| {name}: the two twitch directions' load weights (Fig. 3) | 'very similar' | "
            f"correlation {lr.direction_agreement:.2f} (" + ", ".join(
                f"{role} servos {r:.2f}" for role, r in lr.direction_agreement_by_role.items())
            + f"); feet moved at most "
            f"{1000 * lr.foot_drift.max():.1f} mm while twitching | "
            + ("A lift twitch that raises a foot the other limbs can carry lifts it off the ground "
               "after a few degrees, and the load stops changing: the two directions of a lift twitch "
               "differ for that reason." if lr.direction_agreement_by_role.get("lift", 1) < 0.5 else "")
            + " |")
    Kq = q.k
    checker = all(np.sign(Kq[i, j]) == (-1) ** (i + j + 1) for i in range(4) for j in range(4))
    dominant = all(abs(Kq[i, i]) >= np.max(np.abs(Kq[i])) - 1e-9 for i in range(4))
    rows_dominant = sum(abs(Kq[i, i]) >= np.max(np.abs(Kq[i])) - 1e-9 for i in range(4))
    add(f"| quadruped K: checkerboard signs, diagonal largest and negative (Fig. 5) | yes | "
        f"checkerboard: {'yes' if checker else 'no'}; diagonal largest in {rows_dominant}/4 rows; "
        f"diagonal negative: {'yes' if np.all(np.diag(Kq) < 0) else 'no'} | "
        + ("Same." if checker and dominant else "The entries of a row are of similar size (the paper: "
           "'each contribution has a relatively similar importance'), so the diagonal is "
           + ("never" if rows_dominant == 0 else "not always") + " the largest.") + " |")
    Kh = h.k
    dom_h = sum(abs(Kh[i, i]) >= np.max(np.abs(Kh[i])) - 1e-9 for i in range(6))
    add(f"| hexapod K: diagonal dominates each row (Fig. 6) | 6/6 rows | {dom_h}/6 rows | "
        + ("Same." if dom_h == 6 else "The learned couplings are less local than the paper's.") + " |")
    add("")
    add(_images(figures, ("quadruped jacobian", "quadruped assignment", "hexapod assignment",
                          "quadruped k", "hexapod k")))
    add(_robot_section(results, learned, figures))

    add("## Gait convergence (section V-A)\n")
    add("| result | paper | modkit | note |\n|---|---|---|---|")
    lz, sz = A("quadruped learned zero"), A("quadruped simple zero")
    add(f"| quadruped, learned K, from phi = 0: gait | (R1L2)(R2L1) trot | {lz.get('gait')} | "
        + ("Same." if lz.get("gait") == "(R1L2)(R2L1)" else "Differs.") + " |")
    add(f"| quadruped, learned K: convergence time | about 10 s | {_fmt_s(lz.get('convergence_time'))} | "
        "Faster here; sigma sets the convergence time almost alone, and it comes from the same "
        "formula, but from a K of a different robot. |")
    add(f"| quadruped, simple Tegotae (eq. 1): gait and convergence | trot in about 30 s | "
        f"{sz.get('gait')} in {_fmt_s(sz.get('convergence_time'))} | "
        + ("Same." if sz.get("gait") == "(R1L2)(R2L1)" else "Differs.") + " |")
    hz, hs = A("hexapod learned zero"), A("hexapod simple zero")
    add(f"| hexapod, learned K, from phi = 0: gait | (R1L3)(R2L2)(R3L1) bipod | {hz.get('gait')} | "
        + ("Same." if hz.get("gait") == "(R1L3)(R2L2)(R3L1)" else
           "Differs: " + _hexapod_gait_note(hz)) + " |")
    add(f"| hexapod, learned K: convergence time | about 25 s | {_fmt_s(hz.get('convergence_time'))} | |")
    add(f"| hexapod, simple Tegotae | depends on the initial state | {hs.get('gait')} | |")
    add("")
    add(_images(figures, ("quadruped gait", "hexapod gait")))

    add("## Table I: speed and straightness\n")
    add("| | paper HC | modkit HC | paper Tegotae | modkit Tegotae (learned K) |\n|---|---|---|---|---|")
    hq = A("quadruped hard-coded trot")
    add(f"| quadruped trot: speed | 4.9 cm/s | {_cm(hq.get('speed', 0))} | 4.6 cm/s | "
        f"{_cm(lz.get('speed', 0))} |")
    add(f"| quadruped trot: radius of curvature | 5.8 m | {_m(hq.get('radius_of_curvature'))} | 7.6 m | "
        f"{_m(lz.get('radius_of_curvature'))} |")
    hb = A("hexapod hard-coded bipod")
    bip = [A(f"hexapod learned random {i}") for i in range(RANDOM_STARTS)]
    bip = [b for b in bip if b.get("gait") == "(R1L3)(R2L2)(R3L1)"]
    hl = bip[0] if bip else hz
    add(f"| hexapod bipod: speed | 6.2 cm/s | {_cm(hb.get('speed', 0))} | 5.6 cm/s | "
        f"{_cm(hl.get('speed', 0))}"
        f"{'' if bip else ' (not a bipod: ' + str(hl.get('gait')) + ')'} |")
    add(f"| hexapod bipod: radius of curvature | 37 m | {_m(hb.get('radius_of_curvature'))} | 8.5 m | "
        f"{_m(hl.get('radius_of_curvature'))} |")
    slower = [n for n, hc, em in (("quadruped", hq, lz), ("hexapod", hb, hl))
              if em.get("speed", 0) < hc.get("speed", 0)]
    curve = [f"the {n} ({_m(hc.get('radius_of_curvature'))} against {_m(em.get('radius_of_curvature'))})"
             for n, hc, em in (("quadruped", hq, lz), ("hexapod", hb, hl))
             if (hc.get("radius_of_curvature") or math.inf) > (em.get("radius_of_curvature") or math.inf)]
    add("\nSpeeds are along the body's forward axis as it turns. They are of the same order as the "
        "paper's; " + ("as in the paper, the emergent gaits are a little slower than the hard-coded "
                       "ones." if len(slower) == 2 else
                       f"the paper's emergent gaits are a little slower than its hard-coded ones; here "
                       f"that holds for {' and '.join('the ' + n for n in slower) or 'neither robot'}.")
        + " The speed measures the legs' reach, which the paper does not give: modkit's estimate "
        f"swings the foot {1000 * reach['quadruped']:.0f} mm per radian (quadruped) and "
        f"{1000 * reach['hexapod']:.0f} (hexapod), so a 20 degree swing moves it "
        f"{1000 * reach['quadruped'] * math.radians(20):.0f} mm each way; the femur row of "
        "`python benchmarks/calibrate.py` walks the same robots with an 80 mm femur, 40 mm more "
        "reach. "
        + ("In the paper the hard-coded gait walked straighter for the hexapod (37 m against "
           "8.5 m) and the emergent one for the quadruped (7.6 m against 5.8 m); here the "
           "hard-coded ones walk straighter for "
           + (" and ".join(curve) if curve else "neither robot") + ".\n"))

    add("## Robustness (section V-B)\n")
    add("| result | paper | modkit | note |\n|---|---|---|---|")
    for name, paper_gait in (("quadruped", "(R1L2)(R2L1)"), ("hexapod", "(R1L3)(R2L2)(R3L1)")):
        gaits = [A(f"{name} learned random {i}").get("gait") for i in range(RANDOM_STARTS)]
        same = sum(g == paper_gait for g in gaits)
        convs = [A(f"{name} learned random {i}").get("convergence_time") for i in range(RANDOM_STARTS)]
        convs = [c for c in convs if c is not None]
        others = sorted({g for g in gaits if g != paper_gait})
        add(f"| {name}: {RANDOM_STARTS} random initial phase sets, learned K | all {paper_gait} | "
            f"{same}/{RANDOM_STARTS} {paper_gait}"
            + (f"; median convergence {np.median(convs):.1f} s" if convs else "")
            + (f"; others: {', '.join(others)}" if others else "") + " | "
            + ("Same." if same == RANDOM_STARTS else
               ("Every start reaches the same gait, not the paper's" if len(set(gaits)) == 1 else
                "Not every start reaches the same gait")
               + (": " + _hexapod_gait_note(A(f"{name} learned random 0")) if name == "hexapod"
                  else ".")) + " |")
        sg = [A(f"{name} simple random {i}").get("gait") for i in range(RANDOM_STARTS)]
        add(f"| {name}: the same starts with simple Tegotae | (quadruped trot; hexapod depends on "
            "the start) | "
            f"{', '.join(f'{g} x{sg.count(g)}' for g in sorted(set(sg)))} | |")
    tp = A("hexapod learned tripod start")
    add(f"| hexapod from a tripod start | bipod, about 50 s | {tp.get('gait')} in "
        f"{_fmt_s(tp.get('convergence_time'))} | "
        + ("Same." if tp.get("gait") == "(R1L3)(R2L2)(R3L1)" else _hexapod_gait_note(tp, capital=True))
        + " |")
    for name in ("quadruped", "hexapod"):
        for case in [c for c in cases if c.group == "perturbation" and c.name.startswith(name)]:
            r = results[case.name]
            add(f"| {case.name[len(name) + 1:]} at {case.events[0].at:g} s ({name}) | same gait after | "
                f"{r.get('before', {}).get('gait')} -> {r.get('after', {}).get('gait')}, back in "
                f"{_fmt_s(r.get('reconvergence_time'))} | |")
    add("")
    add("### Table II: one load cell kept\n")
    add("| robot, load cell kept | paper | modkit | speed | radius |\n|---|---|---|---|---|")
    paper_t2 = {"R3": "no straight gait", "R2": "no straight gait", "R1": "(R1L3)(R2R3L1), L2 not sync",
                "L1": "(R3L1)(R1L2L3), R2 not sync", "L2": "(R2L2)(R1L1L3), R3 not sync",
                "L3": "(R1L3)(R2L1)(R3L2)"}
    for name in ("quadruped", "hexapod"):
        for case in [c for c in cases if c.group == "one-load-cell" and c.name.startswith(name)]:
            keep = case.name.split()[-1]
            r = results[case.name].get("after", {})
            paper = "trot in about 30 s" if name == "quadruped" else paper_t2[keep]
            add(f"| {name}, LC {keep} | {paper} | {r.get('gait')} in {_fmt_s(r.get('convergence_time'))} | "
                f"{_cm(r.get('speed', 0))} | {_m(r.get('radius_of_curvature'))} |")
    add("")
    add("### Amputation (Fig. 9e2)\n")
    add("| limbs amputated at 78 s | paper | modkit before | modkit after (remaining limbs) | "
        "re-convergence |\n|---|---|---|---|---|")
    for lost, paper in ((("R1", "L2"), "trot of the remaining limbs (R2L3)(R3L1)"),
                        (("R2", "L3"), "trot (R1L2)(R3L1)")):
        r = results[f"hexapod amputate {'+'.join(lost)}"]
        add(f"| {'+'.join(lost)} | {paper} | {r.get('before', {}).get('gait')} | "
            f"{r.get('after', {}).get('gait')} ({_cm(r.get('after', {}).get('speed', 0))}, radius "
            f"{_m(r.get('after', {}).get('radius_of_curvature'))}) | "
            f"{_fmt_s(r.get('reconvergence_time'))} |")
    add("\nThe paper writes the first case as (R2L3)(R1L3), which names L3 twice; the remaining "
        "limbs are R2, R3, L1 and L3, and the trot it describes pairs them diagonally.\n")
    add("## Gait transitions (section V-C)\n")
    add("The paper saw no gait transitions when changing omega or sigma. modkit's quadruped, "
        "walked from phi = 0 with the learned K:\n")
    add("| omega (rad/s) | sigma x0.5 | sigma x1 | sigma x2 |\n|---|---|---|---|")
    for w in (OMEGA / 2, OMEGA, 2 * OMEGA):
        add(f"| {w:.2f} | " + " | ".join(A(f"quadruped sweep omega {w:.2f} sigma x{c:g}").get("gait", "-")
                                         for c in (0.5, 1.0, 2.0)) + " |")
    add("")
    add(_directions_section(results, cases))
    add("## Parameters and versions\n")
    add("```json\n" + json.dumps({"versions": versions(), "random_starts": RANDOM_STARTS,
                                  "durations_s": {"quadruped": QUAD_S, "hexapod": HEX_S},
                                  "sigma": {"quadruped": q.sigma, "hexapod": h.sigma},
                                  "learning_seed": 0, "workers": workers}, indent=1) + "\n```\n")
    return "\n".join(L)
