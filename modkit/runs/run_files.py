"""The files of a walk or run, written into its output folder as the pipeline goes
(:func:`modkit.runs.pipeline.execute`): the design's picture and ``model/`` first,
``learning.json`` when the twitching is done, and after the walk its figures, the video,
``summary.json`` and last ``report.md``. The figures are drawn by a second process meanwhile
(:class:`modkit.report.background.Drawing`)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from modkit.export.compiler import CompiledRobot
from modkit.io import documents
from modkit.io.outputs import OutputFolder, OutputRefused, Status
from modkit.report.figures import foot_layout
from modkit.report.run_report import write_report
from modkit.runs.request import Command
from modkit.sim.learning import LearningResult
from modkit.sim.walking import WalkRecord
from modkit.sim.watching import StateLog


class RunFiles:
    """The files of one run in ``folder``, the figures drawn by ``drawing``; ``progress``
    shows the video's progress bar."""

    def __init__(self, folder: OutputFolder, drawing, compiled: CompiledRobot, progress: bool = False):
        self.folder, self.drawing, self.compiled, self.progress = folder, drawing, compiled, progress
        self._picture = self._learning_figures = None

    def start(self, model: bool) -> None:
        """The design's picture (drawn meanwhile), and the compiled model when ``model``: its
        meshes, MJCF, URDF (10 ms: :mod:`modkit.export.urdf` imports no mesh library) and maps."""
        self._picture = self.drawing.submit("design picture", dataclasses.replace(self.compiled, spec=None))
        if model:
            self.compiled.write_into(self.folder, "model")

    def write_learning(self, learning: LearningResult) -> None:
        """``learning.json`` now, and the learning's figures drawn meanwhile."""
        self.folder.write_json("learning.json", learning.to_dict(), finite=False)
        self._learning_figures = self.drawing.submit("learning figures", learning, foot_layout(self.compiled))

    def finish(self, outcome, log: StateLog | None = None) -> None:
        """After the walk (a :class:`modkit.runs.pipeline.RunOutcome`): its figures (of a failed
        walk too, up to where it stopped, so that how it failed can be seen without the video),
        the video, ``replay.npz`` from the states of ``log`` (what ``modkit view`` replays),
        ``summary.json`` (with the video's name or why there is none) and
        ``report.md``; the folder finished as complete, or failed if the walk failed."""
        record, doc, navigator = outcome.record, outcome.document, outcome.navigator
        command = outcome.request.command
        walk_figs = (self.drawing.submit("walk figures", record, outcome.summary, foot_layout(self.compiled),
                                         course(command, record, doc, navigator))
                     if len(record.times) >= 2 else None)
        direction_figs = (self.drawing.submit("directions figure",
                                              directions(self.compiled, outcome.learning, command))
                          if command.given and outcome.learning is not None else None)
        video, why = ((None, "--no-video was given") if not outcome.request.frames else
                      make_video(self.compiled, record, self.folder, self.progress, navigator))
        doc["video"] = video.name if video else None
        doc["no_video_reason"] = why or None
        if log is not None:
            self.folder.write_bytes(REPLAY, replay_bytes(self.compiled, record, log, navigator))
        figs = [*(self.drawing.result(walk_figs) if walk_figs else []),
                *(self.drawing.result(direction_figs) if direction_figs else [])]
        learning_figs: list[Path] = (self.drawing.result(self._learning_figures)
                                     if self._learning_figures else [])
        picture = self.drawing.result(self._picture)
        self.folder.write_json("summary.json", doc, finite=False)
        write_report(self.folder, self.compiled, outcome.learning, doc, figs, learning_figs, video, why,
                     picture)
        self.folder.finish(Status.FAILED if outcome.failure else Status.COMPLETE)


REPLAY = "replay.npz"


def replay_bytes(compiled: CompiledRobot, record: WalkRecord, log: StateLog, navigator=None) -> bytes:
    """The bytes of a run's ``replay.npz`` (:data:`modkit.io.documents.REPLAY_ARRAYS`): the
    states of ``log``, a foot in stance where the walk's video and gait diagram say so
    (:func:`modkit.sim.walking.stance_threshold`), and the ``navigator``'s waypoints."""
    import numpy as np

    from modkit.sim.walking import stance_threshold

    m = compiled.limb_map
    threshold = stance_threshold(record.normal_forces) if len(record.normal_forces) else 0.0
    targets = getattr(navigator, "targets", None)
    arrays = log.arrays(len(m.limbs), compiled.model.nq, threshold) | {
        "design": np.array(compiled.name), "limbs": np.array([l.label for l in m.limbs]),
        "servos": np.array([s.name for s in m.servos]),
        "waypoints": (np.asarray(targets, dtype=float).reshape(-1, 2) if targets is not None
                      else np.zeros((0, 2)))}
    return documents.replay_bytes(arrays)


def make_video(compiled: CompiledRobot, record: WalkRecord, folder: OutputFolder,
               progress: bool = False, navigator=None) -> tuple[Path | None, str]:
    """Render ``walk.mp4`` into ``folder`` (time, gait, phases and the feet in stance drawn on
    it, and the ``navigator``'s waypoints on the floor: :mod:`modkit.report.video`), with a
    progress bar when ``progress``: (its path, ""), or (None, why not) when no frames were
    recorded, a file of the user's has that name or no video could be made."""
    from modkit.report.video import NoVideo, render_walk

    if record.qpos is None or len(record.qpos) < 2:
        return None, "no frames were recorded"
    try:
        target = folder.path_for("walk.mp4")
    except OutputRefused as exc:  # a file of the user's by that name: kept, no video
        return None, exc.reason
    try:
        marks = None
        if navigator is not None and navigator.targets is not None:
            times = [t for t, _ in navigator.reached]
            marks = (navigator.targets, tuple(times[i] if i < len(times) else None
                                              for i in range(len(navigator.targets))))
        return render_walk(compiled, record, target, progress=progress, waypoints=marks), ""
    except NoVideo as exc:
        return None, str(exc)


def course(command: Command, record: WalkRecord, doc: dict, navigator=None):
    """The :class:`modkit.report.walk_figures.Course` of a commanded walk for its path plot (in
    the world, as the body's path is), from its summary ``doc``; None without a command."""
    from modkit.report.walk_figures import Course
    from modkit.sim.steering import axis_direction

    if not command.given:
        return None
    if command.waypoints is not None:
        targets = navigator.targets if navigator is not None else None
        n = len(command.waypoints)
        return Course(f"{n} waypoint{'s' if n != 1 else ''}", waypoints=targets)
    if command.turn is not None:
        return Course(f"turn {command.turn}")
    return Course(f"heading {command.heading:g} deg",
                  heading=axis_direction(record, doc.get("measured_from", 0.0))
                  + math.radians(command.heading or 0.0),
                  along=doc.get("speed_along_command"))


def directions(compiled: CompiledRobot, learning: LearningResult, command: Command = Command()):
    """The :class:`modkit.report.direction_figures.Directions` of a learned robot: the headings
    0, 90, 180 and 270 degrees, the commanded one if it is another, and both turns; the
    commanded direction's panel highlighted."""
    from modkit.report.direction_figures import Directions, direction_panels
    from modkit.report.figures import foot_layout
    from modkit.sim.steering import pushes

    p = pushes(compiled, learning.jacobian)
    headings = [0.0, 90.0, 180.0, 270.0]
    heading = None if command.heading is None else command.heading % 360
    if heading is not None and heading not in headings:
        headings.append(heading)
    panels = direction_panels(p, headings)
    commanded = (f"heading {heading:g} deg" if heading is not None
                 else f"turn {command.turn}" if command.turn is not None else None)
    titles = {panel.title for panel in panels}
    limbs = compiled.limb_map.limbs
    return Directions(compiled.name, tuple(l.label for l in limbs), foot_layout(compiled), p.force,
                      tuple(l.swing or "-" for l in limbs), tuple(l.lift or "-" for l in limbs),
                      learning.k, learning.sigma, panels, commanded if commanded in titles else None,
                      learning.cells if len(learning.cells) > len(limbs) else ())
