"""The files of a run (modkit/runs/run_files.py), written into its output folder as the pipeline
goes: a short learned walk at a commanded heading executed into a folder as ``modkit run`` does
it, every file it wrote named in the manifest and linked from report.md, summary.json what the
walk measured; the video made or refused with the reason; the course and the directions the
figures are drawn from."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from conftest import compiled

from modkit.io import documents
from modkit.io.documents import MEASURED_DIGITS, significant
from modkit.io.outputs import OutputFolder, Status
from modkit.report.background import Drawing
from modkit.runs.pipeline import RUN_FILES, execute
from modkit.runs.request import Coefficients, Command, LearningSettings, RunError, RunRequest
from modkit.runs.run_files import course, directions, make_video
from modkit.shipped import shipped_designs
from modkit.sim.steering import axis_direction

QUADRUPED = shipped_designs()["quadruped"]
LEARNING_FIGURES = ["fig2a_twitch.png", "fig2b_convergence.png", "fig3_jacobian.png",
                    "fig4_limb_assignment.png", "fig5_tegotae.png"]
WALK_FIGURES = ["walk_forces.png", "walk_gait_diagram.png", "walk_path.png", "walk_phases.png"]


def executed(path, request: RunRequest, model: bool = False):
    """``request`` executed into the run folder ``path`` as ``modkit run`` and ``walk`` do it."""
    with OutputFolder.claim(path, "run", writes=RUN_FILES) as folder, Drawing(folder) as drawing:
        return execute(request, compiled("quadruped"), folder, drawing=drawing, model=model)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """``modkit run quadruped --heading 90 --duration 3 --no-video``: it learns (once for the
    module) and walks, the model written too."""
    path = tmp_path_factory.mktemp("runs") / "quadruped"
    request = RunRequest(QUADRUPED, duration=3.0, learning=LearningSettings(history=True),
                         command=Command(heading=90.0))
    return executed(path, request, model=True), path


def manifest(path) -> dict:
    return json.loads((path / "modkit-manifest.json").read_text())


def test_the_run_writes_its_model_learning_figures_summary_and_report_and_names_each(run):
    outcome, path = run
    written = sorted(p.relative_to(path).as_posix() for p in path.rglob("*") if p.is_file())
    top = sorted(p for p in written if "/" not in p)
    assert top == sorted(["design.png", "directions.png", *LEARNING_FIGURES, "learning.json",
                          "modkit-manifest.json", "replay.npz", "report.md", "summary.json", *WALK_FIGURES])
    assert {"model/quadruped.xml", "model/quadruped.urdf", "model/maps.json"} <= set(written)
    assert any(p.startswith("model/meshes/") and p.endswith(".stl") for p in written)
    doc = manifest(path)
    assert (doc["kind"], doc["status"]) == ("run", Status.COMPLETE.value)
    assert sorted(f["path"] for f in doc["files"]) == [p for p in written if p != "modkit-manifest.json"]
    for png in [*LEARNING_FIGURES, *WALK_FIGURES, "directions.png", "design.png"]:
        assert (path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    report = (path / "report.md").read_text()
    for png in [*LEARNING_FIGURES, *WALK_FIGURES, "directions.png", "design.png"]:
        assert f"({png})" in report, png  # each figure shown in the report
    assert "No video: --no-video was given" in report


def test_the_models_urdf_is_the_compiled_robots(run):
    """The run writes its model's URDF itself (issue 28: no yourdfpy, no trimesh, 10 ms), the
    compile's own to the byte."""
    _, path = run
    assert (path / "model" / "quadruped.urdf").read_bytes() == compiled("quadruped").urdf_bytes


def test_summary_json_is_the_walk_the_run_measured(run):
    outcome, path = run
    summary = json.loads((path / "summary.json").read_text())
    assert summary == json.loads(documents.dumps(outcome.document, finite=False))
    assert (summary["format"], summary["status"]) == (documents.WALK, "complete")
    assert summary["design"] == "quadruped"
    assert summary["coefficients"] == "learned" and summary["failure"] is None
    assert summary["gait"] == outcome.summary.gait and summary["limbs"] == ["R2", "R1", "L1", "L2"]
    assert np.allclose(summary["k"], outcome.learning.k, atol=1e-5)
    assert summary["sigma"] == pytest.approx(outcome.learning.sigma, rel=1e-5)
    assert summary["initial_phases"] == [0.0] * 4 and summary["settings"]["duration"] == 3.0
    assert summary["simulated_time"] == pytest.approx(3.0)
    assert summary["command"] == {"heading": 90.0, "turn": None}
    assert summary["video"] is None and summary["no_video_reason"] == "--no-video was given"
    learning = json.loads((path / "learning.json").read_text())
    assert np.array_equal(learning["k"], outcome.learning.k) and learning["sigma"] == outcome.learning.sigma


def test_summary_json_holds_the_commanded_walks_speeds_as_it_holds_the_others(run):
    """walk_numbers: measured speeds and lengths to 4 significant digits in summary.json, which
    the report and the tables read; the speed along the command and the drift are speeds too."""
    _, path = run
    summary = json.loads((path / "summary.json").read_text())
    assert summary["speed"] == significant(summary["speed"], MEASURED_DIGITS)
    for key in ("speed_along_command", "drift"):
        assert summary[key] == significant(summary[key], MEASURED_DIGITS), (key, summary[key])


def test_a_run_that_fails_while_walking_leaves_a_summary_that_says_so(run, tmp_path):
    outcome, _ = run
    given = dataclasses.replace(outcome.coefficients, jacobian=None)  # nothing to steer with
    request = RunRequest(QUADRUPED, duration=3.0, coefficients=given, command=Command(heading=90.0))
    with pytest.raises(RunError, match="quadruped: walking failed: a commanded direction needs coefficients"):
        executed(tmp_path / "failed", request)
    summary = json.loads((tmp_path / "failed" / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["design"] == "quadruped"
    assert summary["failure"]["reason"].startswith("failed while walking: a commanded direction needs")
    assert manifest(tmp_path / "failed")["status"] == "failed"
    assert not (tmp_path / "failed" / "report.md").exists()


def test_a_walk_with_given_coefficients_writes_no_learning(run, tmp_path):
    outcome, _ = run
    request = RunRequest(QUADRUPED, duration=2.0, coefficients=Coefficients.learned(outcome.learning))
    again = executed(tmp_path / "walk", request)
    assert again.learning is None
    files = sorted(p.name for p in (tmp_path / "walk").iterdir())
    assert files == sorted(["design.png", "modkit-manifest.json", "replay.npz", "report.md", "summary.json",
                            *WALK_FIGURES])  # no learning.json, no learning figures, no directions
    assert np.allclose(json.loads((tmp_path / "walk" / "summary.json").read_text())["k"],
                       outcome.learning.k, atol=1e-5)


@pytest.fixture(scope="module")
def filmed(run):
    """A 1 s walk that kept every frame, with the run's coefficients."""
    outcome, _ = run
    request = RunRequest(QUADRUPED, duration=1.0, coefficients=outcome.coefficients, frames=True)
    return execute(request, compiled("quadruped")).record


def test_the_video_is_rendered_from_the_frames_into_the_folder(filmed, tmp_path):
    with OutputFolder.claim(tmp_path / "v", "walk") as folder:
        video, why = make_video(compiled("quadruped"), filmed, folder)
    assert why == "" and video == folder.path / "walk.mp4"
    assert video.read_bytes()[4:8] == b"ftyp" and video.stat().st_size > 10_000  # an MP4 file
    assert [f["path"] for f in manifest(folder.path)["files"]] == ["walk.mp4"]


def test_no_frames_or_a_users_file_in_the_way_is_no_video_and_the_reason(run, filmed, tmp_path):
    outcome, _ = run
    with OutputFolder.claim(tmp_path / "none", "walk") as folder:
        assert make_video(compiled("quadruped"), outcome.record, folder) == (None, "no frames were recorded")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "walk.mp4").write_bytes(b"my own film")
    with OutputFolder.claim(mine, "walk", force=True) as folder:
        video, why = make_video(compiled("quadruped"), filmed, folder)
    assert video is None and "'walk.mp4' is there already and modkit did not write it" in why
    assert (mine / "walk.mp4").read_bytes() == b"my own film"


def test_the_course_drawn_on_the_path_is_what_was_commanded(run):
    outcome, _ = run
    record, doc = outcome.record, outcome.document
    assert course(Command(), record, doc) is None
    assert course(Command(turn="left"), record, doc).label == "turn left"
    heading = course(Command(heading=90.0), record, doc)
    assert heading.label == "heading 90 deg" and heading.along == doc["speed_along_command"]
    # drawn in the world: the design's forward axis where the measuring began, turned by 90 deg
    axis = axis_direction(record, doc["measured_from"])
    assert heading.heading == pytest.approx(axis + math.pi / 2)
    assert course(Command(heading=-30.0), record, doc).heading == pytest.approx(axis - math.pi / 6)
    points = course(Command(waypoints=((1.0, 0.0), (1.0, 1.0))), record, doc)
    assert points.label == "2 waypoints" and points.waypoints is None  # no navigator: no targets
    assert course(Command(waypoints=((1.0, 0.0),)), record, doc).label == "1 waypoint"


def test_the_directions_figure_shows_the_four_headings_both_turns_and_the_commanded_one(run):
    outcome, _ = run
    robot = compiled("quadruped")
    base = ["heading 0 deg", "heading 90 deg", "heading 180 deg", "heading 270 deg", "turn left",
            "turn right"]
    plain = directions(robot, outcome.learning)
    assert [p.title for p in plain.panels] == base and plain.commanded is None
    assert plain.labels == ("R2", "R1", "L1", "L2") and np.array_equal(plain.K, outcome.learning.k)
    assert plain.swing == tuple(l.swing for l in robot.limb_map.limbs)
    assert directions(robot, outcome.learning, Command(heading=450.0)).commanded == "heading 90 deg"
    odd = directions(robot, outcome.learning, Command(heading=-45.0))
    assert [p.title for p in odd.panels] == [*base[:4], "heading 315 deg", *base[4:]]
    assert odd.commanded == "heading 315 deg"
    assert directions(robot, outcome.learning, Command(turn="right")).commanded == "turn right"


def test_a_walk_that_fell_still_has_its_walk_figures_in_the_report(run, tmp_path):
    """Issue 27, item 7: a failed walk had no phases, forces or path, so with --no-video nobody
    could see how it fell."""
    from modkit.runs.pipeline import walk_document
    from modkit.runs.run_files import RunFiles

    outcome, _ = run
    keep = outcome.record.times <= 2.0
    r = outcome.record
    fell = dataclasses.replace(r, times=r.times[keep], phases=r.phases[keep],
                               normal_forces=r.normal_forces[keep], body=r.body[keep],
                               heading=r.heading[keep], tilt=r.tilt[keep],
                               failure="the body touched the floor at 2.0 s", failure_time=2.0)
    failed = dataclasses.replace(outcome, record=fell, summary=None, failure=fell.failure,
                                 document=walk_document(fell, None, "learned", fell.failure),
                                 request=dataclasses.replace(outcome.request, command=Command()))
    with OutputFolder.claim(tmp_path / "fell", "run", writes=RUN_FILES) as folder, Drawing(folder) as drawing:
        files = RunFiles(folder, drawing, compiled("quadruped"))
        files.start(model=False)
        files.finish(failed)
    written = sorted(p.name for p in (tmp_path / "fell").iterdir())
    assert set(WALK_FIGURES) <= set(written), written
    report = (tmp_path / "fell" / "report.md").read_text()
    assert "## The walk failed" in report and all(f"({png})" in report for png in WALK_FIGURES)
    assert manifest(tmp_path / "fell")["status"] == Status.FAILED.value
