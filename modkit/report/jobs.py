"""What a drawing process draws for a run (:mod:`modkit.report.background`): the jobs of
:data:`JOBS`, each made of parts that are drawn on their own, one figure each, so that a
drawing process can draw a job's parts on several cores at once (:mod:`modkit.report.drawing_process`)
and here, one after another, they make the same files."""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import Any

from modkit.report.drawing import collection_paused
from modkit.report.figures import LEARNING_FIGURES
from modkit.report.walk_figures import WALK_FIGURES


def _learning_figure(index: int, folder, result, feet) -> list:
    name, figure = LEARNING_FIGURES[index]
    return [figure(result, folder.path_for(name), feet)]


def _walk_figure(index: int, folder, record, summary, feet, course=None) -> list:
    name, figure = WALK_FIGURES[index]
    return [figure(record, summary, folder.path_for(f"walk_{name}.png"), feet, course)]


def _directions_figure(folder, directions) -> list:
    from modkit.report.direction_figures import directions_figure

    return [directions_figure(directions, folder.path_for("directions.png"))]


def _design_picture(folder, compiled) -> list[str]:
    """``design.png`` (:mod:`modkit.report.render`) and its markdown, or a note of why there is none."""
    from modkit.io.outputs import OutputRefused, atomic_path
    from modkit.report.render import NoPicture, render_design

    name = "design.png"
    try:
        target = folder.path_for(name)  # in the drawing process, a temporary file to become it
    except OutputRefused as exc:
        return [f"No picture of the design: {exc.reason}.", ""]
    try:
        picture = render_design(compiled)
    except NoPicture as exc:
        return [f"No picture of the design: {exc}.", ""]
    with atomic_path(target) as tmp:
        tmp.write_bytes(picture.png)
    return [f"![the design at its neutral pose: perspective, top and side views, each limb labelled "
            f"with its name and the paper's index]({name})", ""]


Part = Callable[..., list]  # (folder, *the job's arguments) -> the part's paths or markdown lines

JOBS: dict[str, tuple[Part, ...]] = {
    # (LearningResult, feet) -> [fig2a ... fig5]
    "learning figures": tuple(functools.partial(_learning_figure, i) for i in range(len(LEARNING_FIGURES))),
    # (WalkRecord, WalkSummary, feet, Course or None) -> [walk_phases.png ... walk_forces.png]
    "walk figures": tuple(functools.partial(_walk_figure, i) for i in range(len(WALK_FIGURES))),
    "directions figure": (_directions_figure,),  # (Directions) -> [directions.png]
    "design picture": (_design_picture,),  # (CompiledRobot without its spec) -> markdown lines
}


def parts(job: str) -> int:
    """How many parts ``job`` has (KeyError for no job of :data:`JOBS`)."""
    return len(JOBS[job])


def draw_part(job: str, part: int, folder, args: tuple) -> list:
    """Part ``part`` of ``job`` drawn with ``args`` into ``folder`` (an
    :class:`~modkit.io.outputs.OutputFolder`, or the drawing process's staging of one): its value."""
    return JOBS[job][part](folder, *args)


@collection_paused()
def draw_job(job: str, folder, args: tuple) -> list[Any]:
    """Every part of ``job``, one after another, into ``folder``: their values joined, in order
    (the paths, or the markdown lines, that the job makes)."""
    value: list[Any] = []
    for part in range(parts(job)):
        value += draw_part(job, part, folder, args)
    return value


def staged_names(value: list, staged: dict[str, str]) -> list:
    """``value`` with each staged temporary path (``staged``: output -> temporary file) given as
    the output's name."""
    names = {v: k for k, v in staged.items()}
    return [names.get(str(v), v) if isinstance(v, Path) else v for v in value]
