"""``modkit reproduce``: the paper's experiments (sections V-A and V-B) on the shipped
quadruped and hexapod, side by side with the paper's numbers, in ``docs/reproduction/reproduction.md``.

Every walk is an independent :class:`~modkit.runs.experiments.Case` run on an executor (a
process pool, or Ray: :mod:`modkit.runs.executor`), each fixed by its seed; the report records
seeds, parameters and versions.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from modkit import controller
from modkit.export.compiler import compile_design
from modkit.io.outputs import OutputFolder
from modkit.io.schema import name_error, quote
from modkit.report.reproduction_report import Reproduction, RobotCheck, Walk, reproduction_markdown
from modkit.runs import pipeline
from modkit.runs.executor import Executor
from modkit.runs.experiments import Case, case_document, run_cases
from modkit.runs.hardware import ROBOTS, agreement
from modkit.runs.inputs import fixed_offsets
from modkit.runs.request import Coefficients, Command, HardCodedGait, RunError, RunRequest, random_phases
from modkit.runs.robot_learning import comparison_figures, impact_agreement, jacobian_agreement
from modkit.shipped import shipped_designs
from modkit.sim import events as ev
from modkit.sim.learning import OMEGA, versions

RANDOM_STARTS = 10
QUAD_S, HEX_S = 60.0, 90.0
AMPUTATION_AT = 78.0  # s, as in the paper's Fig. 9e2
FIGURES = "figures"  # beside the report


def random_start(seed: int, n: int) -> tuple[float, ...]:
    """The initial phases of random start ``seed`` of ``n`` limbs (rad), the same in every
    experiment that compares walks from random starts."""
    return tuple(random_phases(seed, n))


def _cases(name: str, compiled, learning, duration: float) -> list[Case]:
    """The paper's walks of robot ``name``: from phi = 0 and random starts with the learned K,
    simple Tegotae and the real robot's K; the hard-coded gaits; and :func:`_perturbed`'s."""
    labels = tuple(l.label for l in compiled.limb_map.limbs)
    n = len(labels)
    simple = controller.simple_tegotae(n)
    base = RunRequest(compiled.robot.design, compiled.robot.catalogue, duration=duration)
    learned = dataclasses.replace(base, coefficients=Coefficients.learned(learning))
    plain = dataclasses.replace(base, coefficients=Coefficients(
        simple, controller.sigma_from_k(simple, OMEGA, learning.weight), "simple"))
    from_random = lambda request, seed: dataclasses.replace(request, seed=seed, start=random_start(seed, n))
    cases = [Case(f"{name} learned zero", learned, "convergence"),
             Case(f"{name} simple zero", plain, "convergence")]
    cases += [Case(f"{name} learned random {i}", from_random(learned, i), "random")
              for i in range(RANDOM_STARTS)]
    cases += [Case(f"{name} simple random {i}", from_random(plain, i), "random-simple")
              for i in range(RANDOM_STARTS)]
    robot = ROBOTS.get(name)
    if robot is not None:  # the real robot's K on the simulated robot: the walking model's check
        rk = robot.k_in(labels)
        robot_k = dataclasses.replace(base, coefficients=Coefficients(
            rk, controller.sigma_from_k(rk, OMEGA, learning.weight), "robot"))
        cases.append(Case(f"{name} robot K zero", robot_k, "robot-k"))
        cases += [Case(f"{name} robot K random {i}", from_random(robot_k, i), "robot-k-random")
                  for i in range(RANDOM_STARTS)]
    for g in ("trot",) if n == 4 else ("bipod", "tripod"):
        cases.append(Case(f"{name} hard-coded {g}", dataclasses.replace(
            base, gait=HardCodedGait(tuple(fixed_offsets(g, labels)))), "hardcoded"))
    return cases + _perturbed(name, labels, learned)


def _perturbed(name: str, labels: tuple[str, ...], learned: RunRequest) -> list[Case]:
    """The learned K's walks that an event perturbs, or that start or drive otherwise: one load
    cell kept, a block and a load half-way; the hexapod's tripod start and amputations (Fig. 9e2);
    the quadruped's omega and sigma sweep (section V-C)."""
    n, change = len(labels), dataclasses.replace
    cases = [Case(f"{name} only LC {keep}", change(learned, events=(
        ev.SensorLoss(0.0, tuple(l for l in labels if l != keep)),)), "one-load-cell") for keep in labels]
    at = learned.duration / 2  # after convergence, with half the walk left to re-converge
    cases.append(Case(f"{name} block {labels[-1]}", change(learned, events=(
        ev.BlockLimb(at, 3.0, (labels[-1],)),)), "perturbation"))
    cases.append(Case(f"{name} load +0.2 kg", change(learned, events=(ev.ExtraLoad(at, 0.2),)),
                      "perturbation"))
    if n == 6:
        cases.append(Case(f"{name} learned tripod start",
                          change(learned, start=tuple(fixed_offsets("tripod", labels))), "tripod"))
        for lost in (("R1", "L2"), ("R2", "L3")):
            cases.append(Case(f"{name} amputate {'+'.join(lost)}", change(
                learned, seed=1, start=random_start(1, n), duration=AMPUTATION_AT + 60.0,
                events=(ev.Amputation(AMPUTATION_AT, lost),)), "amputation"))
    if n == 4:
        k = learned.coefficients
        assert k is not None
        for w in (OMEGA / 2, OMEGA, 2 * OMEGA):
            for c in (0.5, 1.0, 2.0):
                cases.append(Case(f"{name} sweep omega {w:.2f} sigma x{c:g}", change(
                    learned, omega=w, coefficients=dataclasses.replace(k, sigma=k.sigma * c)), "sweep"))
    return cases


DIRECTIONS = {"quadruped": ((90.0, None), (180.0, None), (270.0, None), (None, "left"), (None, "right")),
              "hexapod": ((90.0, None), (180.0, None), (270.0, None), (None, "left"), (None, "right"))}


def _direction_cases(name: str, compiled, learning, duration: float) -> list[Case]:
    """Beyond the paper (issue 13): the robot sent in other directions from phi = 0, and sent
    along heading 0 from the random starts of the learned K's cases (the forward walk unchanged?)."""
    n = len(compiled.limb_map.limbs)
    learned = RunRequest(compiled.robot.design, compiled.robot.catalogue, duration=duration,
                         coefficients=Coefficients.learned(learning))
    cases = [Case(f"{name} " + (f"heading {heading:g}" if turn is None else f"turn {turn}"),
                  dataclasses.replace(learned, command=Command(heading, turn)), "directions")
             for heading, turn in DIRECTIONS[name]]
    ahead = dataclasses.replace(learned, command=Command(0.0))
    return cases + [Case(f"{name} heading 0 random {i}",
                         dataclasses.replace(ahead, seed=i, start=random_start(i, n)), "heading-zero")
                    for i in range(RANDOM_STARTS)]


def _figures(learned: dict, outcomes: dict, folder: OutputFolder) -> dict:
    """The paper's figures for both robots into ``folder``: the quadruped's Jacobian (Fig. 3),
    the limb assignments (Fig. 4), K (Fig. 5, 6) and the gait diagrams (Fig. 7, 8) of the walks
    from phi = 0 with the learned K (their cases' records); K, the Jacobian and eq. (7) beside the
    real robots' (:mod:`modkit.runs.robot_learning`)."""
    from modkit.report import figures as lf
    from modkit.report.walk_figures import gait_diagram
    from modkit.sim.walking import summarize

    out = {}
    at = lambda name: folder.path_for(f"{FIGURES}/{name}")
    for name, k_fig, gait_fig in (("quadruped", "fig5", "fig7"), ("hexapod", "fig6", "fig8")):
        lr = learned[name]
        if name == "quadruped":
            out[f"{name} jacobian"] = lf.jacobian(lr, at(f"{name}_fig3_jacobian.png"))
        out[f"{name} assignment"] = lf.limb_assignment(lr, at(f"{name}_fig4_limb_assignment.png"))
        out[f"{name} k"] = lf.tegotae_matrix(lr, at(f"{name}_{k_fig}_tegotae.png"))
        out[f"{name} robot k"] = lf.matrix_comparison(lr, ROBOTS[name].k_in(lr.limbs),
                                                      at(f"{name}_k_against_robot.png"),
                                                      ROBOTS[name].source.split(";")[0])
        for key, path in comparison_figures(lr, name, at).items():  # the robot's Fig. 3, 4a, 4b beside
            out[f"{name} robot {key}"] = path
        record = outcomes[f"{name} learned zero"].record
        out[f"{name} gait"] = gait_diagram(record, summarize(record),
                                           at(f"{name}_{gait_fig}_gait_diagram.png"))
    return out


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
    learned, reach = {}, {}
    cases = []
    for name, duration in (("quadruped", QUAD_S), ("hexapod", HEX_S)):
        compiled = compile_design(shipped_designs()[name])
        reach[name] = float(np.mean([abs(s.foot_velocity[1]) for s in compiled.limb_map.servos
                                     if s.role.value == "swing"]))
        learning = pipeline.learned(RunRequest(compiled.robot.design, compiled.robot.catalogue),
                                    compiled, progress)
        learned[name] = learning
        cases += _cases(name, compiled, learning, duration)
        cases += _direction_cases(name, compiled, learning, duration)
    outcomes = {o.case.name: o for o in run_cases(cases, workers, executor, progress=progress)}
    results = {name: o.result.to_dict() for name, o in outcomes.items()}
    with OutputFolder.claim(path.parent, "reproduce", force=force, writes=writes) as folder:
        figures = _figures(learned, outcomes, folder)
        wall = time.perf_counter() - start
        raw = {"cases": [{"case": case_document(c), **results[c.name]} for c in cases],
               "versions": versions(), "wall_time": wall}
        folder.write_json(f"{path.stem}.json", raw, finite=False)
        return folder.write_text(path.name, _report(results, learned, cases, wall, workers, figures,
                                                    reach))


def _report(results, learned, cases, wall, workers, figures: dict, reach: dict) -> str:
    """The report's markdown (:func:`~modkit.report.reproduction_report.reproduction_markdown`)
    from the walks' results, each robot's learning, the cases run, the wall time (s), the workers
    asked for, the figures written and each robot's reach (m of foot travel per radian of its
    swing servos); the learned K's agreement with the real robots' is measured here."""
    robots = {}
    for name, lr in learned.items():
        robot = ROBOTS[name]
        in_gait = frozenset(n for n, r in results.items() if n.startswith(f"{name} ")
                            and robot.walks_its_gait(r.get("after", {}).get("groups") or []))
        jacobian, impact = jacobian_agreement(lr), impact_agreement(lr, name)
        robots[name] = RobotCheck(robot.k_in(lr.limbs), in_gait, **agreement(lr.k, robot, lr.limbs).to_dict(),
                                  jacobian=None if jacobian is None else jacobian.to_dict(),
                                  impact=None if impact is None else impact.to_dict())
    walks = [Walk(c.name, c.group, c.events[0].at if c.events else None) for c in cases]
    return reproduction_markdown(Reproduction(
        results=results, learned=learned, walks=walks, robots=robots, reach=reach,
        figures={key: f"{FIGURES}/{f.name}" for key, f in figures.items()}, random_starts=RANDOM_STARTS,
        durations={"quadruped": QUAD_S, "hexapod": HEX_S}, versions=versions(), wall_time=wall,
        workers=workers))
