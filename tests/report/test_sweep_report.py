"""The report of a sweep (modkit/report/sweep_report.py): its runs sorted by the chosen metric
with those that did not walk last, each combination's mean over its seeds, the figures written
into the sweep's folder and named in ``sweep.md``, and the commands it gives for a run's folder,
which make that run again as the sweep ran it."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest
from test_tables import gfm_cells

from modkit.catalogue.parts import load_catalogue
from modkit.cli import main
from modkit.io.options import TWITCH_CYCLES
from modkit.io.outputs import OutputFolder
from modkit.report.sweep_report import (
    FIGURES,
    METRICS,
    gait_label,
    run_commands,
    sorted_rows,
    sweep_markdown,
    value,
    write_sweep_report,
)
from modkit.runs.pipeline import execute
from modkit.runs.sweep import RunSettings, Sweep, plan
from modkit.shipped import shipped_designs


def row(legs, seed, speed, gait="(1,3)(2,4)", name="trot", failure=None, fell=False, radius=None,
        crab=0.0, convergence=5.0):
    return {"legs": legs, "seed": seed, "key": f"k{legs}{seed}", "gait": gait, "gait_name": name,
            "convergence_time": convergence, "forward_speed": speed, "sideways_speed": 0.0,
            "crab_angle": crab, "yaw_rate": 0.0, "radius": radius, "distance": 1.0, "failure": failure,
            "fell": fell}


ROWS = [row(4, 0, 0.05, crab=-3.0, convergence=9.0), row(4, 1, 0.07, radius=2.5, crab=1.0),
        row(6, 0, None, gait=None, name=None, failure="the robot fell over", fell=True),
        row(6, 1, 0.02, gait="(1,4)(2,5)(3,6)", name=None, crab=12.0, convergence=3.0)]
DOC = {"family": "designs/families/legged family.yaml", "grid": {"legs": ["4", "6"]}, "seeds": 2,
       "settings": {"kind": "run", "cycles": TWITCH_CYCLES, "duration": 20.0}, "runs": 4}


def keys(rows) -> list[str]:
    return [r["key"] for r in rows]


def test_the_runs_are_sorted_best_first_by_what_the_metric_calls_best_and_those_that_did_not_walk_last():
    assert keys(sorted_rows(ROWS, "forward_speed")) == ["k41", "k40", "k61", "k60"]  # highest first
    assert keys(sorted_rows(ROWS, "crab_angle")) == ["k41", "k40", "k61", "k60"]  # smallest magnitude
    assert keys(sorted_rows(ROWS, "convergence_time")) == ["k61", "k41", "k40", "k60"]  # lowest first
    assert keys(sorted_rows(ROWS, "radius")) == ["k40", "k61", "k41", "k60"]  # straight (None) is infinite
    failed = [row(4, 2, None, gait=None, failure="x"), row(4, 3, 0.9, failure="stopped")]
    assert keys(sorted_rows(failed + ROWS, "forward_speed"))[-3:] == ["k42", "k43", "k60"]  # table order
    assert value(ROWS[0], "forward_speed") == pytest.approx(5.0) and METRICS["forward_speed"].unit == "cm/s"
    assert value(ROWS[2], "forward_speed") is None


def test_what_a_run_ended_in_is_its_gait_named_or_why_it_did_not_walk():
    assert [gait_label(r) for r in ROWS] == ["trot (1,3)(2,4)", "trot (1,3)(2,4)", "fell", "(1,4)(2,5)(3,6)"]
    assert gait_label(row(4, 0, None, gait=None, failure="no foot lifted")) == "failed"


@pytest.fixture(scope="module")
def markdown() -> str:
    return sweep_markdown(DOC, ["legs"], ROWS, "forward_speed", {"k40": "runs/k40.json"},
                          {"metric": Path("/anywhere/sweep_forward_speed.png")})


def section(text: str, title: str) -> list[str]:
    lines = text.splitlines()
    start = lines.index(title)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    return lines[start + 1:end]


def test_sweep_md_has_every_run_sorted_with_its_record_linked(markdown):
    assert markdown.startswith("# modkit sweep: legged family\n")
    table = [gfm_cells(line) for line in section(markdown, "## Runs by forward speed (highest first)")
             if line.startswith("|")]
    assert all(len(cells) == len(table[0]) for cells in table)
    assert table[0] == ["legs", "seed", "gait", "converged s", "forward cm/s", "sideways cm/s",
                        "crab deg", "yaw deg/s", "radius m", "failure", "run"]
    rows = table[2:]
    assert [r[:2] for r in rows] == [["4", "1"], ["4", "0"], ["6", "1"], ["6", "0"]]
    assert rows[0][2:5] == ["trot (1,3)(2,4)", "5.0", "7.00"] and rows[0][8] == "2.5"
    assert rows[1][8] == "inf" and rows[1][10] == "[record](runs/k40.json)"
    assert rows[3][2] == "-" and rows[3][4] == "-" and rows[3][8] == "-"
    assert rows[3][9] == "fell: the robot fell over"


def test_sweep_md_gives_each_combinations_mean_over_the_seeds_that_walked(markdown):
    lines = section(markdown, "## By settings, over the seeds")
    table = [gfm_cells(line) for line in lines if line.startswith("|")]
    assert table[2:] == [["legs=4", "2/2", "trot (1,3)(2,4) x2", "6.00 +- 1.00"],
                         ["legs=6", "1/2", "fell x1, (1,4)(2,5)(3,6) x1", "2.00"]]


def test_sweep_md_says_what_was_swept_and_names_its_figures_beside_it(markdown):
    assert ("Family `designs/families/legged family.yaml`, settings: legs = 4, 6; seeds 0 to 1. Every run "
            f"learns by twitching ({TWITCH_CYCLES} cycles per direction, seeded) and walks 20 s from "
            "phases 0 with the learned K: 4 runs.") in markdown
    assert section(markdown, "## Figures") == ["", "![metric](sweep_forward_speed.png)", ""]
    commands = [line for line in section(markdown, "## A run's folder") if line.startswith("modkit ")]
    assert commands == ["modkit run 'designs/families/legged family.yaml' --set legs=4 --seed 1 "
                        "--duration 20 -o 'runs/legged family_legs-4_seed-1'"]  # the top run, quoted


def test_a_run_of_modkit_runs_settings_is_one_modkit_run_any_other_is_learn_then_walk():
    one = run_commands(DOC, ROWS[1], ["legs"])
    assert [shlex.split(c)[:2] for c in one] == [["modkit", "run"]]
    doc = {**DOC, "settings": {"kind": "run", "cycles": TWITCH_CYCLES + 1, "duration": 20.0}}
    learn, walk = (shlex.split(c) for c in run_commands(doc, ROWS[1], ["legs"]))
    folder = "runs/legged family_legs-4_seed-1"
    assert learn == ["modkit", "learn", DOC["family"], "--set", "legs=4", "--seed", "1", "--cycles",
                     str(TWITCH_CYCLES + 1), "-o", f"{folder}_learning"]
    assert walk == ["modkit", "walk", DOC["family"], "--set", "legs=4", "--seed", "1", "--duration", "20",
                    "--init", "zero", "--coefficients", f"{folder}_learning/learning.json", "-o", folder]
    doc = {**DOC, "settings": {"kind": "random", "cycles": TWITCH_CYCLES, "duration": 20.0}}
    assert "--init random" in run_commands(doc, ROWS[1], ["legs"])[1]


def test_the_walks_length_is_given_as_the_sweep_walked_it():
    doc = {**DOC, "settings": {"kind": "run", "cycles": TWITCH_CYCLES, "duration": 1234.5678}}
    [command] = run_commands(doc, ROWS[1], ["legs"])
    assert "--duration 1234.5678 " in command, command


def sweep_run_and_its_commands(design: str, tmp_path, monkeypatch, *walk_options: str):
    """A one-run sweep of ``design`` from random phases (learn then walk: not `modkit run`'s start),
    the run executed as the sweep executes it, and the commands its report gives run in
    ``tmp_path``: (the run's outcome, each command's exit code, the run folder)."""
    family = shipped_designs()[design]
    sweep = Sweep(family, (), 1, RunSettings(duration=3.0, kind="random", cycles=1))
    [run] = plan(sweep, load_catalogue())
    outcome = execute(run.request)
    monkeypatch.chdir(tmp_path)
    commands = [shlex.split(c) for c in run_commands(sweep.to_dict(), {"seed": 0}, [])]
    assert [c[1] for c in commands] == ["learn", "walk"]
    extra = {"learn": ["-q"], "walk": ["-q", "--no-video", *walk_options]}
    codes = [main([*c[1:], *extra[c[1]]]) for c in commands]
    return outcome, codes, tmp_path / commands[-1][-1]


def steady(doc: dict) -> dict:
    """A summary.json without what differs between two runs of one walk, or between how it
    was given its coefficients."""
    varying = ("wall_time", "video", "no_video_reason", "coefficients")
    return {k: v for k, v in doc.items() if k not in varying}


def test_the_commands_for_a_runs_folder_run_as_given_and_walk_as_the_sweep_did(tmp_path, monkeypatch, capsys):
    outcome, codes, folder = sweep_run_and_its_commands("quadruped", tmp_path, monkeypatch)
    assert codes == [0, 0], capsys.readouterr().err
    written = json.loads((folder / "summary.json").read_text())
    assert steady(written) == steady(json.loads(json.dumps(outcome.document)))
    assert (folder.parent / f"{folder.name}_learning" / "learning.json").is_file()
    assert (folder / "report.md").is_file()


def test_a_run_with_body_servos_walks_them_from_its_learning_json_as_the_sweep_did(tmp_path, monkeypatch):
    """The spine's body servos, driven from the limbs' phases with the coupling the twitching
    learned: the walk from learning.json must drive them as the sweep's run did."""
    outcome, codes, folder = sweep_run_and_its_commands("spine_quadruped", tmp_path, monkeypatch)
    assert codes == [0, 0]
    written = json.loads((folder / "summary.json").read_text())
    expected = json.loads(json.dumps(outcome.document))
    assert expected["body_coupling"] is not None
    assert written["body_coupling"] == expected["body_coupling"]
    assert steady(written) == steady(expected)


def test_the_report_and_its_figures_are_written_into_the_sweeps_folder(tmp_path):
    with OutputFolder.claim(tmp_path / "sweep", "sweep") as folder:
        files = write_sweep_report(folder, DOC, ["legs"], ROWS, "crab_angle", {})
    assert sorted(files) == ["figure gait map", "figure metric", "report"]
    assert files["figure metric"] == folder.path / FIGURES["metric"].format(metric="crab_angle")
    assert files["figure gait map"] == folder.path / FIGURES["gait map"]
    for key in ("figure metric", "figure gait map"):
        assert files[key].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and files[key].stat().st_size > 5_000
    text = files["report"].read_text()
    assert "![metric](sweep_crab_angle.png)" in text and "![gait map](sweep_gait_map.png)" in text
    assert "## Runs by crab angle (smallest magnitude first)" in text
    listed = {f["path"] for f in json.loads((folder.path / "modkit-manifest.json").read_text())["files"]}
    assert listed == {"sweep.md", "sweep_crab_angle.png", "sweep_gait_map.png"}
    with OutputFolder.claim(tmp_path / "empty", "sweep") as folder:  # no runs: no figures to draw
        files = write_sweep_report(folder, {**DOC, "runs": 0}, ["legs"], [], "forward_speed", {})
    assert list(files) == ["report"]
