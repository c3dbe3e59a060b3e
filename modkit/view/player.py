"""The simulation side of ``modkit view``: the replay of a run, played at a chosen speed, paused,
scrubbed; the messages it and the browser's panel exchange; and the guard that keeps the
viewer on the one model it was given (no other file is loaded, whatever the page asks).

A replay sets the pose of each recorded frame (MuJoCo's ``qpos``) and computes its kinematics:
nothing is simulated again, so what the browser shows is what the run did.
"""

from __future__ import annotations

import dataclasses
import time

import mujoco
from mujoco.studio import messages, plugin, sim

from modkit.view.replay import Replay
from modkit.view.scene import Moment

FRAME_PERIOD = 1 / 60  # s of wall time between the poses the replay sets (the viewer draws at 60 Hz)
SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0)  # the panel's choices of replay speed


@dataclasses.dataclass(frozen=True)
class ReplayStatus(messages.Snapshot):
    """Where the replay is (sim to viewer): its frame and clock (s), the clock of its first and
    last frames, whether it plays and how fast, the frame in words, what its marks show, and
    whether it is a run as it runs rather than a replay."""

    frame: int = 0
    clock: float = 0.0
    start: float = 0.0
    end: float = 0.0
    playing: bool = False
    speed: float = 1.0
    caption: str = ""
    moment: Moment = Moment()
    live: bool = False  # a run shown as it runs (modkit run --view): no timeline to steer


@dataclasses.dataclass(frozen=True)
class ReplayControl(messages.Snapshot):
    """What the panel asks (viewer to sim): play or pause, a speed, a clock (s) to jump to;
    None leaves each as it is."""

    playing: bool | None = None
    speed: float | None = None
    seek: float | None = None


class ReplayPlayer(plugin.SimPlugin):
    """Plays ``replay`` at ``speed`` times real time (``playing`` or paused) from the clock
    ``start`` (s; its first frame's by default) to its end, where it stops, or with ``loop``
    plays again from ``start``; the panel's :class:`ReplayControl`, and the Studio's own Pause
    and Run buttons and its speed, steer it."""

    def __init__(self, replay: Replay, speed: float = 1.0, playing: bool = True, start: float | None = None,
                 loop: bool = False):
        self.replay, self.speed, self.playing, self.loop = replay, float(speed), bool(playing), loop
        self.start = float(replay.clock[0]) if start is None else float(start)
        self.clock = self.start
        self._last = time.monotonic()
        self._sent: ReplayStatus | None = None

    def status(self) -> ReplayStatus:
        """The replay's present :class:`ReplayStatus`."""
        i = self.replay.frame_at(self.clock)
        return ReplayStatus(i, self.clock, float(self.replay.clock[0]), float(self.replay.clock[-1]),
                            self.playing, self.speed,
                            self.replay.caption(i), self.replay.moment(i))

    def advance(self, now: float) -> None:
        """Move the clock on by the wall time since the last call (``now``, s), times the speed."""
        elapsed, self._last = now - self._last, now
        if self.playing:
            self.clock += elapsed * self.speed
            end = float(self.replay.clock[-1])
            if self.clock >= end and self.loop:
                self.clock = self.start + (self.clock - end) % max(end - self.start, 1e-9)
            elif self.clock >= end:
                self.clock, self.playing = end, False

    def pose(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Set ``data`` to the pose of the frame at the clock, its kinematics computed."""
        data.qpos[:] = self.replay.qpos[self.replay.frame_at(self.clock)]
        data.qvel[:] = 0.0
        mujoco.mj_kinematics(model, data)

    @messages.handler
    def _on_step(self, event: messages.StepEvent) -> None:
        self.advance(time.monotonic())
        self.pose(event.model, event.data)
        self._send_status()
        time.sleep(FRAME_PERIOD)  # pacing: sync() itself never sleeps

    def _send_status(self) -> None:
        status = self.status()
        if status != self._sent:
            self._sent = status
            self.handle.send_to_viewer(status)
            pause = sim.PauseState.UNPAUSED if self.playing else sim.PauseState.NORMAL_PAUSED
            self.handle.send_to_viewer(messages.StepControlSnapshot(pause_state=pause,
                                                                    speed=100.0 * self.speed))

    @messages.handler
    def _on_control(self, event: ReplayControl) -> bool:
        if event.seek is not None:
            first, last = float(self.replay.clock[0]), float(self.replay.clock[-1])
            self.clock = min(max(float(event.seek), first), last)
        if event.speed is not None and event.speed > 0:
            self.speed = float(event.speed)
        if event.playing is not None:
            if event.playing and self.clock >= float(self.replay.clock[-1]):
                self.clock = self.start  # play again from the start
            self.playing = bool(event.playing)
        self._last = time.monotonic()
        return True

    @messages.handler(priority=messages.Priority.LIBRARY)
    def _on_step_control(self, event: messages.StepControlSnapshot) -> bool:
        """The Studio's Pause and Run buttons and speed (percent of real time) steer the replay."""
        self._on_control(ReplayControl(playing=event.pause_state == sim.PauseState.UNPAUSED,
                                       speed=event.speed / 100.0 if event.speed > 0 else None))
        return True

    @messages.handler(priority=messages.Priority.LIBRARY)
    def _on_pause(self, event: messages.RequestPauseEvent) -> bool:
        self._on_control(ReplayControl(playing=event.pause_state == sim.PauseState.UNPAUSED))
        return True

    @messages.handler
    def _on_reset(self, _: messages.ResetEvent) -> None:
        self._on_control(ReplayControl(seek=self.start))


class OneModel(plugin.SimPlugin):
    """Refuses every request to load a model (a path typed or a file dropped on the page): the
    viewer shows the one model it was given."""

    @messages.handler(priority=messages.Priority.CRITICAL)
    def _on_load_model(self, _: messages.LoadModelEvent) -> bool:
        return True
