"""Issue 30: the replay plays the run as it happened (each frame's recorded pose), at the chosen
speed, pauses, scrubs, stops at its end and plays again from its start; the Studio's own Pause,
Run and speed steer it. The live view shows a run without changing what it does."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from mujoco.studio import messages, sim

from modkit.view.live import LiveView
from modkit.view.player import ReplayControl, ReplayPlayer, ReplayStatus
from modkit.view.target import open_folder


class FakeHandle:
    """What a player or the live view sends to the viewer, kept."""

    def __init__(self, model=None):
        self.sent, self.synced = [], 0
        self.data = mujoco.MjData(model) if model is not None else None

    def send_to_viewer(self, message):
        self.sent.append(message)

    def is_running(self):
        return True

    def sync(self):
        self.synced += 1


def _player(run_folder, **kw):
    target = open_folder(run_folder)
    player = ReplayPlayer(target.replay, **kw)
    player.handle = FakeHandle()
    return target, player


def test_the_replay_sets_each_frames_recorded_pose(run_folder):
    target, player = _player(run_folder, playing=False)
    data = mujoco.MjData(target.model)
    for i in (0, target.replay.frames // 2, target.replay.frames - 1):
        player._on_control(ReplayControl(seek=float(target.replay.clock[i])))
        player.pose(target.model, data)
        assert np.array_equal(data.qpos, target.replay.qpos[i].astype(float))
        assert np.allclose(data.xpos[target.scene.root_body], target.replay.qpos[i, :3], atol=1e-6)


def test_it_plays_at_its_speed_pauses_and_stops_at_its_end(run_folder):
    _, player = _player(run_folder, speed=2.0)
    start = player.clock
    player._last = 100.0
    player.advance(101.5)  # 1.5 s of wall time at 2x
    assert player.clock == start + 3.0
    player._on_control(ReplayControl(playing=False))
    before = player.clock
    player.advance(player._last + 5.0)
    assert player.clock == before  # paused
    player._on_control(ReplayControl(playing=True, speed=10.0))
    player.advance(player._last + 1e6)
    assert player.clock == player.replay.clock[-1] and not player.playing  # stopped at the end
    player._on_control(ReplayControl(playing=True))
    assert player.clock == player.replay.clock[0] and player.playing  # again from the start


def test_the_studios_pause_run_and_speed_steer_it_and_it_reports_where_it_is(run_folder):
    _, player = _player(run_folder)
    paused = messages.StepControlSnapshot(pause_state=sim.PauseState.NORMAL_PAUSED, speed=25.0)
    player._on_step_control(paused)
    assert not player.playing and player.speed == 0.25
    player._on_pause(messages.RequestPauseEvent(pause_state=sim.PauseState.UNPAUSED))
    assert player.playing
    walk = player.replay.walk_start
    player._on_control(ReplayControl(seek=walk + 1.0))
    player._send_status()
    status = [m for m in player.handle.sent if isinstance(m, ReplayStatus)][-1]
    assert status.caption.startswith("walking 1.0") and status.moment.stance is not None
    assert status.start == player.replay.clock[0] and status.end == player.replay.clock[-1]
    player._on_reset(messages.ResetEvent())
    assert player.clock == player.replay.clock[0]


def test_a_run_shown_live_gives_the_summary_it_gives_unwatched(tmp_path, run_folder):
    """The live view's watcher on a real run (its viewer a stand-in): the summary is the one
    of the same run without it, every number but the wall time."""
    from conftest import compiled

    from modkit.runs.pipeline import execute
    from modkit.runs.request import LearningSettings, RunRequest
    from modkit.shipped import shipped_designs

    robot = compiled("quadruped")
    handle = FakeHandle(robot.model)
    m = robot.limb_map
    live = LiveView(type("Served", (), {"handle": handle})(), tuple(s.name for s in m.servos),
                    tuple(l.label for l in m.limbs), speed=0.0)
    request = RunRequest(shipped_designs()["quadruped"], duration=4.0,
                         learning=LearningSettings(history=True))
    watched = execute(request, robot, watchers=(live,))
    plain = json.loads((run_folder / "summary.json").read_text())
    doc = json.loads(json.dumps(watched.document))
    for d in (doc, plain):
        for key in ("wall_time", "video", "no_video_reason"):
            d.pop(key, None)
    assert doc == plain
    shown = [m for m in handle.sent if isinstance(m, ReplayStatus)]
    assert handle.synced == len(shown) and all(m.live for m in shown)
    assert shown[0].caption.startswith("twitching") and shown[-1].caption.startswith("walking")
    assert any(m.caption.startswith("walking 0.0") for m in shown)  # the walk's first tick


def test_a_looping_replay_from_its_walk_plays_the_walk_again_and_again(run_folder):
    target = open_folder(run_folder)
    walk = target.replay.walk_start
    player = ReplayPlayer(target.replay, speed=1.0, start=walk, loop=True)
    player.handle = FakeHandle()
    end = float(target.replay.clock[-1])
    player._last = 0.0
    player.advance(end - walk + 0.5)  # half a second past the end
    assert player.playing and player.clock == pytest.approx(walk + 0.5)
    player._on_reset(messages.ResetEvent())
    assert player.clock == walk


def test_a_viewer_that_fails_leaves_the_run_to_go_on_unwatched(run_folder):
    class Failing(FakeHandle):
        def sync(self):
            raise RuntimeError("the browser's socket broke")

    from conftest import compiled

    robot = compiled("quadruped")
    served = type("Served", (), {"handle": Failing(robot.model)})()
    live = LiveView(served, ("s",) * 8, ("R2", "R1", "L1", "L2"))
    sim = type("Sim", (), {"time": 0.02, "data": mujoco.MjData(robot.model)})()
    live.learning_tick(sim, None)
    assert live.gone == "the browser's socket broke"
    live.learning_tick(sim, (0, 1))  # nothing more is tried, nothing raised
