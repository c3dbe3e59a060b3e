"""One run pipeline (issue 25): learning and walking are called in one module only, and the same
request walks alike to the last bit whether ``modkit run``, a sweep or an experiment asks for it,
for a design with body servos (a spine) too."""

from __future__ import annotations

import ast
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO, compiled

from modkit.cli import main
from modkit.runs.experiments import Case, run_case
from modkit.runs.pipeline import execute, record_digest
from modkit.runs.request import Coefficients, Command, HardCodedGait, RunError, RunRequest
from modkit.runs.worker import Worker
from modkit.shipped import shipped_designs

SPINE = shipped_designs()["spine_quadruped"]
SECONDS = 6.0
STAGES = {"modkit.sim.learning": "learn", "modkit.sim.walking": "walk"}


def _importers(module: str, name: str) -> list[str]:
    """The source files of modkit/ and controller/ that import ``name`` from ``module``."""
    found = []
    for path in sorted([*(REPO / "modkit").rglob("*.py"), *(REPO / "controller").rglob("*.py")]):
        if "modkit/controller" in path.as_posix():
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == module \
                    and any(a.name == name for a in node.names):
                found.append(path.relative_to(REPO).as_posix())
            if isinstance(node, ast.Attribute) and node.attr == name and isinstance(node.value, ast.Name) \
                    and node.value.id in ("learning", "walking") and path.name != "pipeline.py":
                found.append(path.relative_to(REPO).as_posix())
    return found


@pytest.mark.parametrize("module", STAGES)
def test_only_the_pipeline_learns_and_walks(module):
    assert _importers(module, STAGES[module]) == ["modkit/runs/pipeline.py"]


@pytest.fixture(scope="module")
def spine_run():
    """``modkit run spine_quadruped``'s outcome, executed directly."""
    return execute(RunRequest(SPINE, duration=SECONDS))


def test_a_run_drives_the_body_servos_it_learned(spine_run):
    assert spine_run.learning.body_motors and spine_run.record.body_coupling is not None
    held = execute(dataclasses.replace(spine_run.request, hold_body=True,
                                       coefficients=spine_run.coefficients))
    assert held.record.body_coupling is None and held.record_digest != spine_run.record_digest


def test_a_sweep_run_and_an_experiment_case_walk_as_the_run_does(spine_run):
    swept = Worker().run(spine_run.request)  # what every sweep run executes
    assert swept.record_digest == spine_run.record_digest
    assert np.array_equal(swept.k, spine_run.coefficients.k) and swept.sigma == spine_run.coefficients.sigma
    assert swept.summary == spine_run.summary.to_dict()
    case = Case("the run", dataclasses.replace(spine_run.request, coefficients=spine_run.coefficients))
    assert record_digest(run_case(case).record) == spine_run.record_digest


def test_modkit_run_and_modkit_sweep_write_what_the_pipeline_measured(spine_run, tmp_path, capsys):
    assert main(["run", str(SPINE), "--duration", str(SECONDS), "--no-video", "-q",
                 "-o", str(tmp_path / "run")]) == 0
    written = json.loads((tmp_path / "run" / "summary.json").read_text())
    steady = lambda doc: {k: v for k, v in doc.items() if k not in ("wall_time", "video", "no_video_reason")}
    assert steady(written) == steady(json.loads(json.dumps(spine_run.document)))
    assert main(["sweep", str(SPINE), "--duration", str(SECONDS), "-q", "--workers", "1",
                 "-o", str(tmp_path / "sweep")]) == 0
    row = json.loads((tmp_path / "sweep" / "sweep.jsonl").read_text().splitlines()[0])
    summary = spine_run.summary
    assert (row["gait"], row["convergence_time"], row["forward_speed"]) == \
        (summary.gait, summary.convergence_time, summary.speed)


def test_a_hard_coded_gait_walks_without_learning():
    labels = tuple(l.label for l in compiled("quadruped").limb_map.limbs)
    outcome = execute(RunRequest(shipped_designs()["quadruped"], duration=3.0,
                                 gait=HardCodedGait((0.0, np.pi, 0.0, np.pi), "hard-coded trot")),
                      compiled("quadruped"))
    assert outcome.learning is None and outcome.coefficients is None
    assert outcome.document["coefficients"] == "hard-coded trot" and outcome.record.limbs == labels


def test_a_request_refuses_what_cannot_be_run():
    with pytest.raises(ValueError, match="start 'sideways'"):
        RunRequest(SPINE, start="sideways")
    k = Coefficients(np.zeros((4, 4)), 1.0, "given")
    with pytest.raises(ValueError, match="without coefficients"):
        RunRequest(SPINE, coefficients=k, gait=HardCodedGait((0.0,) * 4))
    with pytest.raises(ValueError, match="cannot be steered"):
        RunRequest(SPINE, gait=HardCodedGait((0.0,) * 4), command=Command(turn="left"))
    with pytest.raises(RunError, match="has 4 limbs, but the walk starts from 3 phases"):
        execute(RunRequest(SPINE, duration=1.0, coefficients=k, start=(0.0, 1.0, 2.0)), compiled("quadruped"))
    with pytest.raises(RunError, match="needs coefficients learned by twitching"):
        execute(RunRequest(Path(shipped_designs()["quadruped"]), duration=1.0, coefficients=k,
                           command=Command(heading=90.0)), compiled("quadruped"))
