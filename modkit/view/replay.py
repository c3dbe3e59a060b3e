"""A run as ``modkit view`` replays it: the states of its ``replay.npz``
(:data:`modkit.io.documents.REPLAY_ARRAYS`) on one timeline, the twitching first (when the run
learned) and the walk after it, each frame with its stage, its time within the stage, the
twitch or the limbs' phases and stance, and the waypoints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from modkit.view.scene import Moment

TWITCHING, WALKING = 0, 1  # a frame's stage
STAGES = ("twitching", "walking")


def twitch_words(servos: tuple[str, ...], twitch: tuple[int, int] | None) -> str:
    """The twitching servo and its direction (``leg_fl.hip -``), or "settling" for none."""
    if twitch is None or twitch[0] < 0:
        return "settling"
    return f"{servos[twitch[0]]} {'+' if twitch[1] > 0 else '-'}"


def phase_words(limbs: tuple[str, ...], phases) -> str:
    """Each limb's phase from the first limb's, in degrees (``R2 0  R1 174 ...``)."""
    return "  ".join(f"{l} {round(math.degrees(float(p - phases[0]))) % 360}" for l, p in zip(limbs, phases))


@dataclass(frozen=True, eq=False)
class Replay:
    """F frames of one run: ``clock`` (s from the replay's start: the twitching's simulated
    time, then the walk's after it), ``qpos`` (F, nq), the ``stage`` of each, its ``time``
    within its stage (s), the ``twitch`` (motor, direction; -1, 0 for none), the walk's
    ``phases`` (rad, NaN while twitching) and ``stance``, and the ``waypoints`` (x, y, m)."""

    robot: str
    limbs: tuple[str, ...]
    servos: tuple[str, ...]
    clock: np.ndarray
    qpos: np.ndarray
    stage: np.ndarray
    time: np.ndarray
    twitch: np.ndarray
    phases: np.ndarray
    stance: np.ndarray
    waypoints: np.ndarray

    @classmethod
    def of(cls, a: dict) -> Replay:
        """The replay of a ``replay.npz``'s arrays, as :func:`modkit.io.documents.read_replay`
        returns them (checked there)."""
        n = len(a["limbs"])
        walk_t = np.asarray(a["walking_time"], dtype=float)
        learn_t = np.asarray(a.get("learning_time", np.zeros(0)), dtype=float)
        nq = a["walking_qpos"].shape[1]
        learn_q = a.get("learning_qpos", np.zeros((0, nq), np.float32))
        offset = float(learn_t[-1]) if len(learn_t) else 0.0
        clock = np.concatenate([learn_t, walk_t + offset])
        stage = np.concatenate([np.full(len(learn_t), TWITCHING, np.int8),
                                np.full(len(walk_t), WALKING, np.int8)])
        twitch = np.concatenate([a.get("learning_twitch", np.zeros((0, 2), np.int8)),
                                 np.tile(np.array([-1, 0], np.int8), (len(walk_t), 1))])
        phases = np.concatenate([np.full((len(learn_t), n), np.nan, np.float32), a["walking_phases"]])
        stance = np.concatenate([np.zeros((len(learn_t), n), bool), a["walking_stance"]])
        return cls(str(a["design"]) if "design" in a else "", tuple(str(x) for x in a["limbs"]),
                   tuple(str(x) for x in a["servos"]), clock, np.concatenate([learn_q, a["walking_qpos"]]),
                   stage, np.concatenate([learn_t, walk_t]), twitch, phases, stance,
                   np.asarray(a.get("waypoints", np.zeros((0, 2))), dtype=float).reshape(-1, 2))

    @property
    def frames(self) -> int:
        """How many frames the replay holds."""
        return len(self.clock)

    @property
    def duration(self) -> float:
        """Seconds from the first frame to the last."""
        return float(self.clock[-1] - self.clock[0]) if self.frames else 0.0

    @property
    def walk_start(self) -> float | None:
        """The clock (s) at the walk's first frame, None when the replay has no walk."""
        walking = np.flatnonzero(self.stage == WALKING)
        return float(self.clock[walking[0]]) if len(walking) else None

    def frame_at(self, clock: float) -> int:
        """The last frame at or before ``clock`` (the first before the first)."""
        return max(0, int(np.searchsorted(self.clock, clock, side="right")) - 1)

    def moment(self, i: int, reached: int = 0) -> Moment:
        """What frame ``i`` shows besides the pose (:class:`~modkit.view.scene.Moment`)."""
        walking = self.stage[i] == WALKING
        twitch = tuple(int(x) for x in self.twitch[i])
        return Moment(stance=tuple(bool(x) for x in self.stance[i]) if walking else None,
                      twitch=None if twitch[0] < 0 else (twitch[0], twitch[1]),
                      waypoints=tuple((float(x), float(y)) for x, y in self.waypoints), reached=reached)

    def caption(self, i: int) -> str:
        """Frame ``i`` in words: its stage and time, the twitching servo, or the limbs' phases
        from the first limb's (degrees) and which feet are in stance."""
        stage = int(self.stage[i])
        head = f"{STAGES[stage]} {self.time[i]:.2f} s"
        if stage == TWITCHING:
            motor, direction = (int(x) for x in self.twitch[i])
            return f"{head}: {twitch_words(self.servos, (motor, direction))}"
        down = " ".join(l for l, s in zip(self.limbs, self.stance[i]) if s) or "none"
        return f"{head}: {phase_words(self.limbs, self.phases[i])}; stance {down}"

    def body_path(self, root_qpos: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The body's position (m) at the walk's first and last frames (its free joint's
        ``qpos`` from ``root_qpos``)."""
        walking = np.flatnonzero(self.stage == WALKING)
        if not len(walking):
            raise ValueError("the replay has no walk")
        q = self.qpos[:, root_qpos:root_qpos + 3].astype(float)
        return q[walking[0]], q[walking[-1]]
