"""Watchers of a simulation as it runs: told of every control tick of the twitching and of the
walk, after the physics has stepped, they read the simulation's state and never change it, so
that a run gives the same result to the last bit whether it is watched or not
(``tests/sim/test_watching.py``).

:class:`StateLog` keeps the body and joint states of every tick, for a run folder's
``replay.npz`` (:func:`modkit.io.documents.replay_bytes`); ``modkit run --view`` shows them live
(:mod:`modkit.view.live`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from modkit.sim.runtime import Simulation

NO_TWITCH = (-1, 0)  # (motor, direction) of a tick between twitches


class Watcher(Protocol):
    """What a watcher hears: each tick of the twitching (with the twitch it belongs to, or None
    while the robot settles) and of the walk (with the limbs' phases and the normal forces the
    controller sensed)."""

    def learning_tick(self, sim: Simulation, twitch: tuple[int, int] | None) -> None:
        """A twitching tick has stepped: ``twitch`` is its (motor, direction), None while settling."""

    def walking_tick(self, sim: Simulation, phases: np.ndarray, normal_forces: np.ndarray) -> None:
        """A walking tick has stepped: the phases after it (eq. 3) and the forces it sensed (N)."""


class StateLog:
    """Every tick's simulated time and ``qpos`` (float32: a tenth of a micrometre on a metre's
    path), the twitch of each twitching tick, and the phases and normal forces of each walking
    tick."""

    def __init__(self) -> None:
        self.learning_time: list[float] = []
        self.learning_qpos: list[np.ndarray] = []
        self.learning_twitch: list[tuple[int, int]] = []
        self.walking_time: list[float] = []
        self.walking_qpos: list[np.ndarray] = []
        self.walking_phases: list[np.ndarray] = []
        self.walking_forces: list[np.ndarray] = []

    def learning_tick(self, sim: Simulation, twitch: tuple[int, int] | None) -> None:
        """Keep the tick's time, pose and twitch."""
        self.learning_time.append(sim.time)
        self.learning_qpos.append(sim.data.qpos.astype(np.float32))
        self.learning_twitch.append(NO_TWITCH if twitch is None else twitch)

    def walking_tick(self, sim: Simulation, phases: np.ndarray, normal_forces: np.ndarray) -> None:
        """Keep the tick's time, pose, phases and normal forces."""
        self.walking_time.append(sim.time)
        self.walking_qpos.append(sim.data.qpos.astype(np.float32))
        self.walking_phases.append(np.asarray(phases, dtype=np.float32))
        self.walking_forces.append(np.array(normal_forces, dtype=float))

    def arrays(self, n_limbs: int, nq: int, stance_threshold: float) -> dict[str, np.ndarray]:
        """The log as a replay's arrays (:data:`modkit.io.documents.REPLAY_ARRAYS`, without the
        robot's names and the waypoints): a foot in stance where its normal force is above
        ``stance_threshold`` (N)."""
        forces = np.array(self.walking_forces) if self.walking_forces else np.zeros((0, n_limbs))
        out = {"walking_time": np.array(self.walking_time, dtype=float),
               "walking_qpos": _rows(self.walking_qpos, nq),
               "walking_phases": np.array(self.walking_phases, dtype=np.float32).reshape(-1, n_limbs),
               "walking_stance": forces[:, :n_limbs] > stance_threshold}
        if self.learning_time:
            out |= {"learning_time": np.array(self.learning_time, dtype=float),
                    "learning_qpos": _rows(self.learning_qpos, nq),
                    "learning_twitch": np.array(self.learning_twitch, dtype=np.int8).reshape(-1, 2)}
        return out


def _rows(rows: list[np.ndarray], nq: int) -> np.ndarray:
    return np.array(rows, dtype=np.float32).reshape(-1, nq)
