"""Issue 30: a watched run is the run unwatched, to the last bit: the watchers
(modkit.sim.watching) read the simulation and change nothing; the state log keeps every tick."""

from __future__ import annotations

import numpy as np
from conftest import compiled

from modkit.controller.twitch import TwitchProtocol
from modkit.runs.pipeline import record_digest
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, walk
from modkit.sim.watching import NO_TWITCH, StateLog


def test_a_watched_walk_is_the_walk_unwatched_and_its_log_is_every_tick():
    robot = compiled("quadruped")
    k = np.full((4, 4), 0.1)
    settings = WalkSettings(duration=3.0)
    alone = walk(robot, k, 0.5, np.zeros(4), settings, keep_qpos=True)
    log = StateLog()
    watched = walk(robot, k, 0.5, np.zeros(4), settings, watchers=(log,))
    assert record_digest(watched) == record_digest(alone)
    arrays = log.arrays(4, robot.model.nq, 1.0)
    assert np.array_equal(arrays["walking_time"], alone.times)
    assert np.allclose(arrays["walking_qpos"], alone.qpos, atol=1e-6)  # float32
    assert np.array_equal(arrays["walking_phases"], alone.phases.astype(np.float32))
    assert np.array_equal(arrays["walking_stance"], alone.normal_forces > 1.0)
    assert "learning_time" not in arrays


def test_a_watched_twitching_learns_what_it_learns_unwatched_and_logs_each_twitch():
    robot = compiled("quadruped")
    protocol = TwitchProtocol(cycles=1)
    alone = learn(robot, protocol=protocol, record_history=False)
    log = StateLog()
    watched = learn(robot, protocol=protocol, record_history=False, watchers=(log,))
    assert np.array_equal(watched.jacobian, alone.jacobian) and np.array_equal(watched.k, alone.k)
    arrays = log.arrays(4, robot.model.nq, 1.0)
    assert len(arrays["learning_time"]) == len(arrays["learning_qpos"]) == len(arrays["learning_twitch"])
    assert arrays["learning_time"][-1] == watched.simulated_time
    twitches = arrays["learning_twitch"]
    assert tuple(twitches[0]) == NO_TWITCH  # settling first
    seen = [tuple(t) for t in twitches if tuple(t) != NO_TWITCH]
    order = list(dict.fromkeys(seen))  # each twitch in the order it came
    assert order == list(protocol.schedule(8))
