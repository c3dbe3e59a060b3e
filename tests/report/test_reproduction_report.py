"""The reproduction's report (``docs/reproduction/reproduction.md``) from small synthetic
inputs: the paper's values beside the numbers modkit measured, "Same." where a gait matches
and a sentence where it differs, every table well formed, and the paper's table as data."""

from __future__ import annotations

import json
import math
import re
from types import SimpleNamespace

import numpy as np
import pytest

from modkit.report.reproduction_report import (
    BIPOD,
    PAPER,
    TROT,
    Reproduction,
    RobotCheck,
    Walk,
    paper_value,
    reproduction_markdown,
)
from modkit.sim.learning import OMEGA

QUADRUPED = ("R2", "R1", "L1", "L2")
HEXAPOD = ("R3", "R2", "R1", "L1", "L2", "L3")
STARTS = 2
HEXAPOD_GAIT = "(R1L3)(R2)(R3L1)(L2)"  # not the paper's bipod: R2 and L2 a quarter cycle apart


def summary(gait: str, groups, phases: dict, speed: float = 0.06, radius: float | None = None,
            convergence: float | None = 3.0, **more) -> dict:
    """A walk's ``after`` summary as ``CaseResult.to_dict()`` writes it."""
    return {"gait": gait, "groups": [list(g) for g in groups], "convergence_time": convergence,
            "speed": speed, "radius_of_curvature": radius, "relative_phases": phases,
            "crab_angle": 0.5, "yaw_rate": 0.1, **more}


TROTTING = dict(gait=TROT, groups=(("R1", "L2"), ("R2", "L1")),
                phases={"R2": 0.0, "R1": math.pi, "L1": 0.0, "L2": math.pi})
NOT_BIPOD = dict(gait=HEXAPOD_GAIT, groups=(("R1", "L3"), ("R2",), ("R3", "L1"), ("L2",)),
                 phases={"R1": 0.0, "L3": 0.0, "R3": math.pi, "L1": math.pi, "R2": 0.0,
                         "L2": math.pi / 2})
BIPODING = dict(gait=BIPOD, groups=(("R1", "L3"), ("R2", "L2"), ("R3", "L1")),
                phases={"R1": 0.0, "L3": 0.0, "R2": 2.1, "L2": 2.1, "R3": 4.2, "L1": 4.2})


def walks() -> list[Walk]:
    """Every walk the report reads, named as ``modkit reproduce`` names them."""
    out = []
    for robot, labels in (("quadruped", QUADRUPED), ("hexapod", HEXAPOD)):
        out += [Walk(f"{robot} {who} zero", g) for who, g in
                (("learned", "convergence"), ("simple", "convergence"), ("robot K", "robot-k"))]
        out += [Walk(f"{robot} {who} random {i}", g) for who, g in
                (("learned", "random"), ("simple", "random-simple"), ("robot K", "robot-k-random"),
                 ("heading 0", "heading-zero")) for i in range(STARTS)]
        gaits = ("trot",) if robot == "quadruped" else ("bipod", "tripod")
        out += [Walk(f"{robot} hard-coded {g}", "hardcoded") for g in gaits]
        out += [Walk(f"{robot} only LC {keep}", "one-load-cell", 0.0) for keep in labels]
        out += [Walk(f"{robot} block {labels[-1]}", "perturbation", 5.0),
                Walk(f"{robot} load +0.2 kg", "perturbation", 5.0)]
        out += [Walk(f"{robot} {c}", "directions") for c in
                ("heading 90", "heading 180", "heading 270", "turn left", "turn right")]
    out += [Walk("hexapod learned tripod start", "tripod"),
            Walk("hexapod amputate R1+L2", "amputation", 7.0),
            Walk("hexapod amputate R2+L3", "amputation", 7.0)]
    out += [Walk(f"quadruped sweep omega {w:.2f} sigma x{c:g}", "sweep")
            for w in (OMEGA / 2, OMEGA, 2 * OMEGA) for c in (0.5, 1.0, 2.0)]
    return out


def results(**changed: dict) -> dict:
    """Each walk's result: the quadruped trots, the hexapod ends in a gait that is not the
    paper's bipod, but for the hard-coded ones and what ``changed`` gives (walk name -> after)."""
    out = {}
    for w in walks():
        after = summary(**TROTTING) if w.name.startswith("quadruped") else summary(**NOT_BIPOD)
        doc = {"name": w.name, "group": w.group, "failure": None, "wall_time": 1.0, "after": after}
        if w.event_at is not None and w.group != "one-load-cell":
            doc |= {"before": after, "reconvergence_time": 1.5}
        if w.group == "directions":
            doc["command"] = {"speed_along_command": 0.03, "heading_error": -2.5, "drift": 0.001}
        out[w.name] = doc
    out["quadruped hard-coded trot"]["after"] = summary(**TROTTING, speed=0.066, radius=295.0)
    out["hexapod hard-coded bipod"]["after"] = summary(**BIPODING, speed=0.074, radius=3.7)
    out["hexapod only LC R1"]["after"] = summary("(R1L3)(R2R3L1L2)", (("R1", "L3"), ("R2", "R3", "L1", "L2")),
                                                 {}, speed=0.066, radius=5.3, convergence=19.6)
    for name, after in changed.items():
        out[name]["after"] = after
    return out


def learning(limbs, k: np.ndarray, sigma: float, wrong: int | None = None):
    """A learning result as the report reads it: two motors a limb (lift, swing), all found on
    their own limb but motor ``wrong`` (a swing servo), whose own cell reaches 80 % of the highest."""
    motors = tuple(f"{l} {role}" for l in limbs for role in ("lift", "swing"))
    structural = tuple(l for l in limbs for _ in range(2))
    agreement = tuple(i != wrong for i in range(len(motors)))
    return SimpleNamespace(
        limbs=limbs, motors=motors, structural_limb=structural, agreement=agreement,
        motor_roles=tuple(m.split()[1] for m in motors), found=sum(agreement), limb_motors=len(motors),
        own_cell_margin=tuple(0.8 if i == wrong else 1.5 for i in range(len(motors))),
        direction_agreement=0.71, direction_agreement_by_role={"lift": 0.63, "swing": 0.92},
        foot_drift=np.array([0.001, 0.0035]), k=k, sigma=sigma, seed=0)


def checkerboard(n: int = 4) -> np.ndarray:
    """A K of checkerboard signs whose diagonal is never the largest of its row."""
    return np.array([[(-1) ** (i + j + 1) * (0.9 if i == j else 1.0) for j in range(n)] for i in range(n)])


FIGURES = {key: f"figures/{key.replace(' ', '_')}.png" for key in (
    "quadruped jacobian", "quadruped assignment", "hexapod assignment", "quadruped k", "hexapod k",
    "quadruped robot k", "hexapod robot k", "quadruped gait", "hexapod gait", "quadruped robot jacobian",
    "hexapod robot impact")}
# modkit.runs.robot_learning.JacobianAgreement.to_dict() of a stand-in quadruped
JACOBIAN = {"load_z_r": 0.712, "load_z_signs": 60, "gyro_r": 0.654, "gyro_r_unsigned": -0.45,
            "gyro_signs": [-1, -1, 1],
            "hip_roll": [56.0] * 8, "hips_roll_alike": True, "knee_roll_max": 1.2, "pitch_max": 98.0,
            "off_axis_ratio": 1.75}


def reproduction(results_: dict | None = None, quadruped_wrong: int | None = None) -> Reproduction:
    hexapod_k = -np.eye(6) + 0.1 * (1 - np.eye(6))
    learned = {"quadruped": learning(QUADRUPED, checkerboard(), 0.19, quadruped_wrong),
               "hexapod": learning(HEXAPOD, hexapod_k, 0.14)}
    robots = {"quadruped": RobotCheck(np.eye(4), frozenset(
        ["quadruped learned zero", "quadruped robot K zero", "quadruped learned random 0",
         "quadruped learned random 1", "quadruped robot K random 1"]),
        0.99, -0.32, 16, 16, 0, 4, 4, jacobian=JACOBIAN,
        impact={"figure": "Fig. 4a", "r": 0.05, "by_limb_min": -0.3}),
        "hexapod": RobotCheck(np.eye(6), frozenset(["hexapod robot K zero"]), 0.88, 0.70, 31, 36, 6, 6, 6,
                              impact={"figure": "Fig. 4b", "r": 0.61, "by_limb_min": 0.41})}
    return Reproduction(results=results() if results_ is None else results_, learned=learned,
                        walks=walks(), robots=robots, reach={"quadruped": 0.097, "hexapod": 0.097},
                        figures=FIGURES, random_starts=STARTS,
                        durations={"quadruped": 10.0, "hexapod": 10.0},
                        versions={"modkit": "test"}, wall_time=12.3, workers=3)


@pytest.fixture(scope="module")
def report() -> str:
    return reproduction_markdown(reproduction())


def row(report: str, first: str, section: str = "") -> list[str]:
    """The cells of the table row whose first cell is ``first`` (exactly one such row), in the
    section under heading ``section`` if given."""
    if section:
        report = report[report.index(f"\n{section}\n"):]
        report = report[:report.find("\n#", 1)]
    rows = [line for line in report.splitlines() if line.startswith(f"| {first} |")]
    assert len(rows) == 1, (first, rows)
    return [c.strip() for c in rows[0].strip("|").split("|")]


def test_the_report_keeps_its_title_and_sections(report):
    assert report.startswith("# Reproduction of the paper's results with modkit\n")
    headings = [line for line in report.splitlines() if line.startswith("#")]
    assert headings == ["# Reproduction of the paper's results with modkit",
                        "## Learning (section III-B)", "### The learned K against the real robots' K",
                        "### The learned Jacobian against the real robots' (Fig. 3, Fig. 4)",
                        "## Gait convergence (section V-A)", "## Table I: speed and straightness",
                        "## Robustness (section V-B)", "### Table II: one load cell kept",
                        "### Amputation (Fig. 9e2)", "## Gait transitions (section V-C)",
                        "## Directions (beyond the paper)", "## Parameters and versions"]
    assert f"{len(walks())} walks, 12 s of wall time" in report


def test_every_table_is_well_formed(report):
    """Each table's rule and rows have as many cells as its header."""
    tables, current = [], []
    for line in [*report.splitlines(), ""]:
        if line.startswith("|"):
            current.append(line)
        elif current:
            tables.append(current)
            current = []
    assert len(tables) == 13
    for table in tables:
        width = table[0].count("|")
        assert table[1] == "|---" * (width - 1) + "|"
        assert all(line.count("|") == width for line in table), table


def test_every_paper_value_is_a_row_beside_what_modkit_measured(report):
    m = reproduction()
    for v in PAPER:
        if v.table == "Table I":
            continue  # two of the paper's columns a row: below
        cells = row(report, v.result.format(starts=STARTS))
        assert cells == [v.result.format(starts=STARTS), v.paper, *(c.strip() for c in v.modkit(m))]


def test_modkits_values_are_the_measured_numbers(report):
    assert row(report, "quadruped, learned K: convergence time")[2] == "3.0 s"
    assert row(report, "quadruped trot: speed") == ["quadruped trot: speed", "4.9 cm/s", "6.6 cm/s",
                                                     "4.6 cm/s", "6.0 cm/s"]
    assert row(report, "quadruped trot: radius of curvature")[1:] == ["5.8 m", "295 m (straight)",
                                                                       "7.6 m", "straight"]
    # no random start reached the bipod: the walk from phi = 0 stands in, and says so
    assert row(report, "hexapod bipod: speed")[4] == f"6.0 cm/s (not a bipod: {HEXAPOD_GAIT})"
    assert row(report, "hexapod, LC R1") == ["hexapod, LC R1", "(R1L3)(R2R3L1), L2 not sync",
                                              "(R1L3)(R2R3L1L2) in 19.6 s", "6.6 cm/s", "5.3 m"]
    assert row(report, "block L2 at 5 s (quadruped)") == [
        "block L2 at 5 s (quadruped)", "same gait after", f"{TROT} -> {TROT}, back in 1.5 s", ""]
    assert row(report, "limbs amputated at 7 s")[0] == "limbs amputated at 7 s"
    assert row(report, "R2+L3")[1] == "trot (R1L2)(R3L1)"
    robots = "### The learned K against the real robots' K"
    assert row(report, "quadruped", robots)[1:] == ["8/8", "0.99", "-0.32", "16/16", "0/4 / 4/4",
                                            f"yes ({TROT}) / yes ({TROT})", "2/2 / 1/2"]
    assert row(report, "hexapod", robots)[6:] == [f"no ({HEXAPOD_GAIT}) / yes ({HEXAPOD_GAIT})", "0/2 / 0/2"]
    assert row(report, "quadruped heading 90")[2:5] == ["3.0 cm/s", "-2.5 deg", "0.1 cm/s"]
    jacobians = "### The learned Jacobian against the real robots' (Fig. 3, Fig. 4)"
    assert row(report, "quadruped", jacobians)[1:] == ["+0.71, 60/64 signs", "+0.65 (-0.45)", "yes", "1.75",
                                                       "Fig. 4a: +0.05", "-0.30"]
    assert row(report, "hexapod", jacobians)[1:] == ["-", "-", "-", "-", "Fig. 4b: +0.61", "+0.41"]
    assert "![quadruped robot jacobian](figures/quadruped_robot_jacobian.png)" in report
    assert "quadruped robot impact" not in report  # a figure not made is not linked
    assert row(report, "3.14") == ["3.14", TROT, TROT, TROT]


def test_a_gait_that_matches_says_same_and_one_that_differs_says_how(report):
    assert row(report, "quadruped, learned K, from phi = 0: gait")[2:] == [TROT, "Same."]
    assert row(report, f"quadruped: {STARTS} random initial phase sets, learned K")[3] == "Same."
    hexapod = row(report, "hexapod, learned K, from phi = 0: gait")
    assert hexapod[2] == HEXAPOD_GAIT
    assert hexapod[3].startswith("Differs: the paper's bipod pairs R1 with L3")
    assert hexapod[3].endswith("R1+L3 0, R3+L1 0, R2+L2 90.")
    starts = row(report, f"hexapod: {STARTS} random initial phase sets, learned K")
    assert starts[2] == f"0/{STARTS} {BIPOD}; median convergence 3.0 s; others: {HEXAPOD_GAIT}"
    assert starts[3].startswith("Every start reaches the same gait, not the paper's: the paper's bipod")

    pacing = summary("(R1R2)(L1L2)", (("R1", "R2"), ("L1", "L2")), {})
    other = reproduction_markdown(reproduction(results(**{"quadruped learned zero": pacing})))
    assert row(other, "quadruped, learned K, from phi = 0: gait")[2:] == ["(R1R2)(L1L2)", "Differs."]


def test_a_bipod_from_a_random_start_stands_for_the_hexapods_emergent_gait():
    text = reproduction_markdown(reproduction(results(**{"hexapod learned random 1": summary(
        **BIPODING, speed=0.072, radius=80.0)})))
    assert row(text, "hexapod bipod: speed")[4] == "7.2 cm/s"
    assert row(text, "hexapod bipod: radius of curvature")[4] == "80.0 m"
    assert row(text, f"hexapod: {STARTS} random initial phase sets, learned K")[3].startswith(
        "Not every start reaches the same gait")


def test_the_learning_rows_say_where_the_learned_k_differs(report):
    assert row(report, "quadruped: motors assigned to their own limb, eq. (7)")[2:] == ["8/8", "Same."]
    k = row(report, "quadruped K: checkerboard signs, diagonal largest and negative (Fig. 5)")
    assert k[2] == "checkerboard: yes; diagonal largest in 0/4 rows; diagonal negative: yes"
    assert k[3].endswith("so the diagonal is never the largest.")
    assert row(report, "hexapod K: diagonal dominates each row (Fig. 6)")[2:] == ["6/6 rows", "Same."]
    wrong = reproduction_markdown(reproduction(quadruped_wrong=1))  # R2's swing servo
    assigned = row(wrong, "quadruped: motors assigned to their own limb, eq. (7)")
    assert assigned[2:] == ["7/8", "Differs: R2 swing (swing servos) go to another limb; their own cell "
                                   "reaches 80 % of the highest."]


def test_the_figures_and_parameters_are_those_given(report):
    images = re.findall(r"^!\[(.+)\]\((.+)\)$", report, re.M)
    assert dict(images) == FIGURES
    doc = json.loads(report[report.index("```json\n") + 8:report.rindex("```")])
    assert doc == {"versions": {"modkit": "test"}, "random_starts": STARTS,
                   "durations_s": {"quadruped": 10.0, "hexapod": 10.0},
                   "sigma": {"quadruped": 0.19, "hexapod": 0.14}, "learning_seed": 0, "workers": 3}


def test_a_walk_that_stopped_says_why():
    broken = results()
    broken["hexapod turn left"]["failure"] = "the body fell over at 3.2 s"
    text = reproduction_markdown(reproduction(broken))
    line = next(line for line in text.splitlines() if line.startswith("| hexapod turn left"))
    assert line.startswith("| hexapod turn left (stopped: the body fell over at 3.2 s) |")
    assert line.count("|") == 7  # the reason inside the row's first cell: a reader drops no cell
    broken["hexapod amputate R2+L3"]["failure"] = "the robot fell over"
    amputated = row(reproduction_markdown(reproduction(broken)), "R2+L3")
    assert amputated[3].endswith("; stopped: the robot fell over)") and len(amputated) == 5


def test_the_papers_table_is_data():
    """Each result is once in its table; Table I's in both of the paper's columns; the lookup
    finds the paper's value."""
    keys = [(v.table, v.result, v.column) for v in PAPER]
    assert len(keys) == len(set(keys))
    assert {v.table for v in PAPER} == {"Learning", "Gait convergence", "Table I", "Robustness",
                                        "Table II", "Amputation"}
    table_i = [(v.result, v.column) for v in PAPER if v.table == "Table I"]
    for result in {r for r, _ in table_i}:
        assert sorted(c for r, c in table_i if r == result) == ["Tegotae", "hard-coded"]
    assert all(v.column == "" for v in PAPER if v.table != "Table I")
    assert paper_value("Table I", "hexapod bipod: radius of curvature", "hard-coded") == "37 m"
    assert paper_value("Table II", "hexapod, LC L3") == "(R1L3)(R2L1)(R3L2)"
