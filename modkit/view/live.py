"""``modkit run --view``: the run shown in the browser as it runs, paced to real time (or a
multiple of it) or as fast as it steps. :class:`LiveView` is a watcher of the run
(:mod:`modkit.sim.watching`): it copies the pose of a tick into the viewer's own model and
data, which the run never reads, so the run's results are those of a run not watched.
"""

from __future__ import annotations

import math
import time

import numpy as np

from modkit.view.player import FRAME_PERIOD, ReplayStatus
from modkit.view.replay import STAGES, TWITCHING, WALKING, phase_words, twitch_words
from modkit.view.scene import Moment

EARLY_TICKS = 300  # the walk's first ticks, whose mean load sets the live stance threshold


class LiveView:
    """Shows each tick of a run on the viewer ``served`` (a :class:`~modkit.view.server.Served`)
    at ``speed`` times real time (0: as fast as the run steps), a pose at most every
    :data:`~modkit.view.player.FRAME_PERIOD` of wall time; ``servos`` and ``limbs`` name the
    twitching servo and the phases in the caption."""

    def __init__(self, served, servos: tuple[str, ...], limbs: tuple[str, ...], speed: float = 1.0):
        self.handle, self.servos, self.limbs, self.speed = served.handle, servos, limbs, float(speed)
        self._stage: int | None = None
        self._offset = 0.0  # the clock at the present stage's start
        self._stage_end = 0.0
        self._wall_start = time.monotonic()
        self._last_shown = -math.inf
        self._early: list[float] = []  # the walk's total load over its first ticks (N)
        self.gone: str | None = None  # why the viewer stopped showing the run, once it has

    def learning_tick(self, sim, twitch: tuple[int, int] | None) -> None:
        """Show a twitching tick, its twitching servo named."""
        caption = twitch_words(self.servos, twitch)
        self._show(sim, TWITCHING, caption, Moment(twitch=twitch))

    def walking_tick(self, sim, phases: np.ndarray, normal_forces: np.ndarray) -> None:
        """Show a walking tick, its phases and its feet in stance."""
        n = len(self.limbs)
        own = np.asarray(normal_forces[:n], dtype=float)
        if len(self._early) < EARLY_TICKS:
            self._early.append(float(own.sum()))
        threshold = 0.05 * float(np.mean(self._early)) / n  # as modkit.sim.walking.stance_threshold
        stance = tuple(bool(f > threshold) for f in own)
        self._show(sim, WALKING, phase_words(self.limbs, phases), Moment(stance=stance))

    def _show(self, sim, stage: int, caption: str, moment: Moment) -> None:
        begins = stage != self._stage
        if begins:
            self._stage, self._offset = stage, self._stage_end
        self._stage_end = clock = self._offset + sim.time
        now = time.monotonic()
        if self.speed > 0:
            ahead = self._wall_start + clock / self.speed - now
            if ahead > 0:
                time.sleep(ahead)
                now += ahead
        if now - self._last_shown < FRAME_PERIOD and not begins:  # a stage's first tick is always shown
            return
        self._last_shown = now
        if self.gone is not None:
            return
        handle = self.handle
        try:
            if not handle.is_running():
                raise RuntimeError("the viewer closed")
            handle.data.qpos[:] = sim.data.qpos
            handle.send_to_viewer(ReplayStatus(0, clock, 0.0, clock, True, self.speed,
                                               f"{STAGES[stage]} {sim.time:.2f} s: {caption}", moment,
                                               live=True))
            handle.sync()
        except Exception as exc:  # noqa: BLE001 - the viewer failed or went: the run goes on unwatched
            self.gone = str(exc) or type(exc).__name__
