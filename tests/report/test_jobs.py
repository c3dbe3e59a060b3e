"""A drawing job is its figures, one part each: drawn one after another here, they make the
files, in the order, that the figures' own functions make; each part on its own makes its one."""

from __future__ import annotations

from pathlib import Path

import pytest

from modkit.io.outputs import OutputFolder
from modkit.report import jobs
from modkit.report import walk_figures as WF
from modkit.report.figures import LEARNING_FIGURES


def test_a_job_has_a_part_for_each_figure_of_its_kind():
    assert jobs.parts("learning figures") == len(LEARNING_FIGURES) == 5
    assert jobs.parts("walk figures") == len(WF.WALK_FIGURES) == 4
    assert jobs.parts("design picture") == jobs.parts("directions figure") == 1
    with pytest.raises(KeyError):
        jobs.parts("a figure of nothing")


def test_the_parts_one_after_another_make_the_walk_figures_files(tmp_path, short_walk):
    record, summary, feet = short_walk
    with OutputFolder.claim(tmp_path / "job", "run") as folder:
        drawn = jobs.draw_job("walk figures", folder, (record, summary, feet, None))
    with OutputFolder.claim(tmp_path / "whole", "run") as folder:
        whole = WF.walk_figures(record, summary, folder, feet=feet)
    assert [p.name for p in drawn] == [p.name for p in whole] == [
        "walk_phases.png", "walk_gait_diagram.png", "walk_path.png", "walk_forces.png"]
    for a, b in zip(drawn, whole):
        assert a.read_bytes() == b.read_bytes()


def test_each_part_alone_makes_its_own_figure(tmp_path, short_walk):
    record, summary, feet = short_walk
    with OutputFolder.claim(tmp_path / "parts", "run") as folder:
        made = [jobs.draw_part("walk figures", i, folder, (record, summary, feet, None))
                for i in range(jobs.parts("walk figures"))]
    assert [[p.name for p in m] for m in made] == [[f"walk_{name}.png"] for name, _ in WF.WALK_FIGURES]


def test_staged_paths_are_given_as_the_outputs_they_stand_for():
    staged = {"walk_path.png": "/run/.modkit-tmp-1.png"}
    value = [Path("/run/.modkit-tmp-1.png"), "a line of markdown", Path("/elsewhere.png")]
    assert jobs.staged_names(value, staged) == ["walk_path.png", "a line of markdown", Path("/elsewhere.png")]
