"""Sensitivity of the learned K to the simulated kit's uncertain physics, against the real robots.

For the shipped quadruped and hexapod, each uncertain parameter is set in turn to the ends of
its documented bounds (the others at the catalogue's values), the robot twitches and learns
(eq. 6-8), and the learned K is compared with the real robot's (modkit.runs.hardware):
correlation over the entries and over their magnitudes, sign agreement, rows whose diagonal is
the largest; eq. (7)'s own-limb assignment; and the gait and speed the learned K walks from
phi = 0 (and, with ``--starts``, from random phases). The robot's own K is walked on the same
model as the walking model's check.

    python benchmarks/calibrate.py                 # the table, markdown, on stdout
    python benchmarks/calibrate.py --json out.json --workers 2 --starts 10

The defaults in the catalogue were chosen from this table for realism (docs/physics.md):
never per design and never to make a gait appear.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import multiprocessing
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from modkit.catalogue.parts import Catalogue, Sourced, load_catalogue  # noqa: E402
from modkit.controller.servo import PAPER_SOFT, TWITCH_SOFT, ComplianceSetting  # noqa: E402
from modkit.export.compiler import compile_design  # noqa: E402
from modkit.runs.hardware import ROBOTS, agreement  # noqa: E402
from modkit.runs.robot_learning import impact_agreement, jacobian_agreement  # noqa: E402
from modkit.shipped import resolve_design  # noqa: E402
from modkit.sim.learning import LEARNING_FLOOR_FRICTION, learn, learning_settings  # noqa: E402
from modkit.sim.runtime import SimulationError  # noqa: E402
from modkit.sim.walking import WalkSettings, summarize, walk  # noqa: E402

DURATION = {"quadruped": 60.0, "hexapod": 90.0}
TABLE_I = {"quadruped": 0.046, "hexapod": 0.056}  # m/s, the paper's Tegotae speeds


@dataclasses.dataclass(frozen=True)
class Variant:
    """One point of the sweep: a parameter, its value, and where its bounds come from."""

    parameter: str
    value: float | str
    bounds: str


# (parameter, low, high, where the bounds come from); the catalogue's value is the baseline
BOUNDS = (
    ("servo frictionloss (N m)", 0.03, 0.1,
     "identified XL-320 (Rhoban/bam) to MX-64/MX-106 (Menagerie dynamixel_2r), either side of the "
     "AX-12A's identified 0.054"),
    ("servo load_friction", 0.0, 0.3, "none (identified) to estimate: BAM model M3's load-dependent term"),
    ("servo damping (N m s/rad)", 0.096, 0.384, "estimate: x0.5 and x2 the identified value"),
    ("servo armature (kg m2)", 0.0035, 0.014, "estimate: x0.5 and x2 the identified value (the horn's "
     "load in the recordings is unknown)"),
    ("foot solref (s)", 0.005, 0.02, "estimate: Shore A50 rubber, stiffer and softer"),
    ("floor friction while twitching", 1.0, 2.0, "estimate: rubber on a hard floor to rubber on rubber mats"),
    ("body mass (x)", 0.8, 1.2, "estimate: the battery and board masses (bioloid-facts.md)"),
)


def _variant_catalogue(parameter: str, value: float) -> Catalogue:
    cat = load_catalogue(None)
    parts = dict(cat.parts)
    ax = parts["ax12a"]
    assert ax.servo is not None
    if parameter.startswith("servo "):
        key = parameter.split()[1]
        parts["ax12a"] = dataclasses.replace(ax, servo=dataclasses.replace(
            ax.servo, **{key: Sourced(float(value), "calibration sweep")}))
    elif parameter.startswith("foot solref"):
        foot = parts["foot"]
        assert foot.contact is not None
        damping = foot.contact.solref.value[1]
        parts["foot"] = dataclasses.replace(foot, contact=dataclasses.replace(
            foot.contact, solref=Sourced((float(value), damping), "calibration sweep")))
    elif parameter.startswith("body mass"):
        for name, part in parts.items():
            if part.kind.value == "body":
                parts[name] = dataclasses.replace(part, bodies=tuple(
                    dataclasses.replace(b, mass=Sourced(b.mass.value * float(value), "calibration sweep"))
                    for b in part.bodies))
    return Catalogue(parts, cat.directory)


# the quadruped's four hips on another kit body: its ports, front left, front right, rear left, rear right
BODY_PORTS = {"spine": ("left_front", "right_front", "left_rear", "right_rear"),
              "spine_long": ("left_front", "right_front", "left_rear", "right_rear"),
              "spine_xl": ("left_1", "right_1", "left_4", "right_4")}


def _on_body(text: str, body: str) -> str:
    """The quadruped's design text with its legs on ``body``'s corner ports instead of the long
    spine's (the footprint: 140, 200 and 300 mm from front feet to rear feet)."""
    text = text.replace("body: spine_long", f"body: {body}")
    for old, new in zip(BODY_PORTS["spine_long"], BODY_PORTS[body]):
        text = text.replace(f"body.{old},", f"body.{new},")
    return text


def evaluate(job: tuple[str, str, object, int]) -> dict:
    """Learn and walk ``design`` with one parameter changed; the figures of the table."""
    design, parameter, value, starts = job
    start = time.perf_counter()
    soft: ComplianceSetting = TWITCH_SOFT
    catalogue = load_catalogue(None)
    floor = LEARNING_FLOOR_FRICTION
    if parameter == "soft servos while twitching":
        soft = PAPER_SOFT if value == "paper" else TWITCH_SOFT
    elif parameter.startswith("floor friction"):
        floor = float(value)
    elif parameter != "baseline" and not parameter.startswith(("shin", "body (")):
        catalogue = _variant_catalogue(parameter, float(value))
    if parameter.startswith(("shin", "body (")):  # a dimension of the design: its shin or its body
        with tempfile.TemporaryDirectory() as folder:
            text = resolve_design(design).read_text()
            text = (text.replace("shin: beam_40", f"shin: {value}") if parameter.startswith("shin")
                    else _on_body(text, str(value)))
            path = Path(folder, f"{design}.yaml")
            path.write_text(text)
            compiled = compile_design(path, catalogue)
    else:
        compiled = compile_design(resolve_design(design), catalogue)
    settings = dataclasses.replace(learning_settings(), floor_friction=floor)
    result = learn(compiled, record_history=False, soft=soft, settings=settings)
    robot = ROBOTS[design]
    a = agreement(result.k, robot, result.limbs)
    jacobian, impact = jacobian_agreement(result), impact_agreement(result, robot.design)
    n = len(result.limbs)
    walking = WalkSettings(duration=DURATION[robot.design])
    try:
        walked = summarize(walk(compiled, result.k, result.sigma, np.zeros(n), walking))
        robot_walk = summarize(walk(compiled, robot.k_in(result.limbs), result.sigma, np.zeros(n), walking))
    except SimulationError as e:  # e.g. it falls over: the row says so
        return {"design": design, "parameter": parameter, "value": value, "own_limb": result.found,
                "motors": result.limb_motors, "agreement": a.to_dict(),
                "jacobian": None if jacobian is None else jacobian.to_dict(),
                "impact": None if impact is None else impact.to_dict(), "failed": str(e),
                "k": result.k.tolist(), "wall_time": time.perf_counter() - start}
    random_ok = None
    if starts:
        random_ok = 0
        for i in range(starts):
            phases = np.random.default_rng(i).uniform(0, 2 * math.pi, n)
            s = summarize(walk(compiled, result.k, result.sigma, phases,
                               dataclasses.replace(walking, seed=i)))
            random_ok += robot.walks_its_gait(s.groups)
    return {"design": design, "parameter": parameter, "value": value,
            "own_limb": result.found, "motors": result.limb_motors,
            "agreement": a.to_dict(), "direction_agreement": result.direction_agreement,
            "jacobian": None if jacobian is None else jacobian.to_dict(),
            "impact": None if impact is None else impact.to_dict(),
            "gait": walked.gait, "paper_gait": robot.walks_its_gait(walked.groups), "speed": walked.speed,
            "robot_k_gait": robot_walk.gait, "robot_k_paper_gait": robot.walks_its_gait(robot_walk.groups),
            "robot_k_speed": robot_walk.speed, "random_paper_gait": random_ok, "starts": starts,
            "k": result.k.tolist(), "wall_time": time.perf_counter() - start}


def jobs(starts: int) -> list[tuple[str, str, object, int]]:
    """Every (design, parameter, value, random starts) of the sweep, the baseline first."""
    points: list[tuple[str, object]] = [("baseline", "catalogue")]
    for parameter, low, high, _ in BOUNDS:
        points += [(parameter, low), (parameter, high)]
    points.append(("soft servos while twitching", "paper"))
    points.append(("shin (shipped: beam_40, 40 mm)", "beam_80"))
    runs = [(d, p, v, starts if p == "baseline" else 0) for p, v in points for d in ("quadruped", "hexapod")]
    runs += [("quadruped", "body (shipped: spine_long)", b, 0) for b in ("spine", "spine_xl")]
    return runs + [(d, "baseline", "catalogue", 0) for d in ("quadruped_yaw_hip", "hexapod_yaw_hip")]


def table(rows: list[dict]) -> str:
    """The sweep as a markdown table, one line per design and parameter value."""
    head = ("| robot | parameter | value | own limb (eq. 7) | Fig. 3 r: LC z / gyro | Fig. 4 r | "
            "K r entries | K r magnitudes | signs | diagonal largest | gait from phi = 0 | speed (cm/s) | "
            "robot's K walks |")
    lines = [head, "|" + "---|" * 13]
    for r in rows:
        a, j, i = r["agreement"], r["jacobian"], r["impact"]
        fig3 = "-" if j is None else f"{j['load_z_r']:.2f} / {j['gyro_r']:.2f}"
        walked = (f"{r['gait']}{' (paper)' if r['paper_gait'] else ''} | {100 * r['speed']:.1f} | "
                  f"{r['robot_k_gait']}{' (paper)' if r['robot_k_paper_gait'] else ''}, "
                  f"{100 * r['robot_k_speed']:.1f} cm/s") if "failed" not in r else f"{r['failed']} | - | -"
        lines.append(
            f"| {r['design']} | {r['parameter']} | {r['value']} | {r['own_limb']}/{r['motors']} | {fig3} | "
            f"{'-' if i is None else format(i['r'], '.2f')} | "
            f"{a['entries_r']:.2f} | {a['magnitudes_r']:.2f} | {a['signs']}/{a['n_entries']} | "
            f"{a['diagonal_largest']}/{a['rows']} | {walked} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Run the sweep and print its table (and write it as JSON with ``--json``)."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--starts", type=int, default=10, help="random starts walked for the baseline")
    p.add_argument("--json", type=Path, help="write every figure and K here")
    args = p.parse_args(argv)
    todo = jobs(args.starts)
    start = time.perf_counter()
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        rows = pool.map(evaluate, todo, chunksize=1)
    print(table(rows))
    base = {r["design"]: r for r in rows if r["parameter"] == "baseline" and r["starts"]}
    for design, r in base.items():
        print(f"\n{design}, catalogue values: paper gait from {r['random_paper_gait']}/{r['starts']} random "
              f"starts; Tegotae speed {100 * r['speed']:.1f} cm/s against the paper's "
              f"{100 * TABLE_I[design]:.1f} ({100 * (r['speed'] / TABLE_I[design] - 1):+.0f} %)")
    print(f"\n{len(rows)} learnings in {time.perf_counter() - start:.0f} s")
    if args.json:
        args.json.write_text(json.dumps({"bounds": [dict(zip(("parameter", "low", "high", "source"), b))
                                                     for b in BOUNDS], "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
