"""Shared fixtures: the catalogue and every shipped design, compiled once per session."""

from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco: offscreen rendering

import pytest

import modkit
from modkit.shipped import shipped_designs

REPO = Path(__file__).resolve().parent.parent
DESIGNS = sorted(shipped_designs())


@cache
def compiled(name: str) -> modkit.CompiledRobot:
    return modkit.compile_design(shipped_designs()[name])


@pytest.fixture(scope="session")
def catalogue() -> modkit.Catalogue:
    return modkit.load_catalogue()


@pytest.fixture(params=DESIGNS)
def design_name(request) -> str:
    return request.param


@pytest.fixture(scope="session")
def short_walk():
    """A 6 s walk of the quadruped on the simple Tegotae K from phases 0, once per session:
    (its record, its summary, the feet's layout), what the walk's figures are drawn from."""
    import numpy as np

    from modkit import controller
    from modkit.report.figures import foot_layout
    from modkit.sim.walking import WalkSettings, summarize, walk

    robot = compiled("quadruped")
    k = controller.simple_tegotae(4)
    record = walk(robot, k, controller.sigma_from_k(k, np.pi, robot.limb_map.weight), np.zeros(4),
                  WalkSettings(duration=6.0))
    return record, summarize(record), foot_layout(robot)


@pytest.fixture(scope="session")
def run_folder(tmp_path_factory) -> Path:
    """``modkit run quadruped --duration 4 --no-video`` into a folder of its own, once per session
    (the view's tests replay it)."""
    import contextlib
    import io

    from modkit.cli.commands import main

    folder = tmp_path_factory.mktemp("view") / "quadruped"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert main(["run", "quadruped", "--duration", "4", "--no-video", "-q", "-o", str(folder)]) == 0
    return folder


# A one-legged probe design and its two-legged variant, for the tests of messages, outputs,
# stability and hostile input.
LEG = """\
name: probe
root: body
parts:
  body: spine
  hip: ax12a
  knee: ax12a
  hub: hub
  femur: beam_80
  ankle: hub
  cell: load_cell
  foot: foot
connections:
  - {from: body.left_mid, to: hip.bottom, turn: 180}
  - {from: hip.horn, to: knee.left, turn: 90}
  - {from: knee.horn, to: hub.nx}
  - {from: hub.pz, to: femur.end_a}
  - {from: femur.end_b, to: ankle.ny}
  - {from: ankle.px, to: cell.top}
  - {from: cell.bottom, to: foot.mount}
"""


def with_second_leg(femur: str = "beam_80", hip_turn: int = 180, knee_port: str = "right",
                    knee_turn: int = 90, ankle_port: str = "nx") -> str:
    """LEG with a second leg on the body's right side (instances named like the first, with 2)."""
    types = {"hip": "ax12a", "knee": "ax12a", "hub": "hub", "femur": femur, "ankle": "hub",
             "cell": "load_cell", "foot": "foot"}
    parts = "".join(f"  {name}2: {kind}\n" for name, kind in types.items())
    return LEG.replace("  foot: foot\n", "  foot: foot\n" + parts) + f"""\
  - {{from: body.right_mid, to: hip2.bottom, turn: {hip_turn}}}
  - {{from: hip2.horn, to: knee2.{knee_port}, turn: {knee_turn}}}
  - {{from: knee2.horn, to: hub2.nx}}
  - {{from: hub2.pz, to: femur2.end_a}}
  - {{from: femur2.end_b, to: ankle2.ny}}
  - {{from: ankle2.{ankle_port}, to: cell2.top}}
  - {{from: cell2.bottom, to: foot2.mount}}
"""


def assert_check_urdf_accepts(urdf: Path) -> None:
    """ROS's ``check_urdf`` (Debian liburdfdom-tools) parses ``urdf``; skipped where it is not
    installed, and a failure under CI (``.ci/run`` installs it)."""
    tool = shutil.which("check_urdf")
    if tool is None:
        if os.environ.get("CI"):
            pytest.fail("check_urdf (Debian liburdfdom-tools) is not installed")
        pytest.skip("check_urdf (Debian liburdfdom-tools) is not installed")
    result = subprocess.run([tool, str(urdf)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Successfully Parsed XML" in result.stdout


@dataclass(frozen=True)
class PrintedNumbers:
    """The printed bodies' numbers (parts/printed.yaml) that the tests of printed parts check
    against: PLA's density (kg/m^3), the fill, the plate's thickness and a bar's width (m), the
    electronics' and their battery's mass (kg), the smallest ring's radius and the hips' pitch
    round a ring (m)."""

    density: float
    fill: float
    thickness: float
    bar_width: float
    electronics: float
    battery: float
    min_ring_radius: float
    hip_pitch: float


@cache
def printed_bodies() -> dict:
    """The printed bodies' numbers (parts/printed.yaml) as the file has them, each with its source."""
    import yaml

    return yaml.safe_load((REPO / "parts" / "printed.yaml").read_text())["printed_bodies"]


def _printed_numbers() -> PrintedNumbers:
    data = printed_bodies()
    value = lambda section, key: data[section][key]["value"]
    return PrintedNumbers(value("material", "density"), value("material", "fill"),
                          value("plate", "thickness"), value("plate", "bar_width"),
                          value("electronics", "mass"), value("electronics", "battery")[0],
                          value("plate", "min_ring_radius"),
                          value("hips", "width") + value("hips", "clearance"))


PRINTED = _printed_numbers()


# The emulated robot of tests/robot, on the tiny plant of robot_plant.py
@pytest.fixture
def plant():
    from robot_plant import FirstOrderPlant
    return FirstOrderPlant([0.0, 0.1, -0.1, 0.2, -0.2, 0.05, -0.05, 0.0])


@pytest.fixture
def robot(plant):
    from robot_plant import SERVO_IDS

    from modkit.robot.emulator import EmulatedRobot
    return EmulatedRobot(plant, SERVO_IDS, cells=4)


@pytest.fixture
def port(robot):
    from modkit.robot.emulator import EmulatedPort
    p = EmulatedPort(robot, latency_ms=1.0)
    assert p.openPort()
    return p
