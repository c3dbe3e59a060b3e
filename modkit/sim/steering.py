"""Commanded directions for a compiled robot: its limbs' pushes from one twitch session
(:mod:`controller.steering`), with the cells' orientation and the feet at the neutral pose."""

from __future__ import annotations

import math

import numpy as np

from modkit import controller
from modkit.controller.steering import LimbPushes, limb_pushes
from modkit.controller.twitch import SensorLayout
from modkit.export.compiler import CompiledRobot
from modkit.sim.runtime import Simulation
from modkit.sim.walking import WalkRecord, WalkSummary

TURNS = {"left": 1, "right": -1}


def pushes(compiled: CompiledRobot, jacobian: np.ndarray) -> LimbPushes:
    """Each limb's push (its swing servo's, in stance) from the learned ``jacobian``, in the
    body's (forward, left) axes at the neutral pose."""
    sim = Simulation(compiled)
    m = compiled.limb_map
    d, model = sim.data, sim.model
    forward = np.asarray(m.forward, dtype=float)
    up = np.array([0.0, 0.0, 1.0])
    axes = np.array([forward, np.cross(up, forward), up])  # (forward, left, up) in the body's frame
    to_body = axes @ sim.body_rotation.T  # world -> (forward, left, up)
    cells, feet = [], []
    for limb, foot in zip(m.limbs, sim.foot_positions):
        assert limb.load_cell is not None  # Simulation() refuses a limb without one
        site = model.sensor_objid[compiled.index.forces[limb.load_cell.part]]
        cells.append(to_body @ d.site_xmat[site].reshape(3, 3))
        feet.append((to_body @ (foot - sim.body_position))[:2])
    motors = [s.name for s in m.servos]
    swing = [motors.index(limb.swing) for limb in m.limbs if limb.swing is not None]
    return limb_pushes(jacobian, SensorLayout(len(m.limbs)).load_cell_rows, swing, np.array(cells),
                       np.array(feet))


def drive(compiled: CompiledRobot, jacobian: np.ndarray, heading: float | None = None,
          turn: str | None = None) -> np.ndarray:
    """The swing servos' signed shares (limb order) for walking at ``heading`` (degrees from
    the design's forward axis, counter-clockwise seen from above) or turning ``left`` or
    ``right`` in place."""
    p = pushes(compiled, jacobian)
    if turn is not None:
        return p.turning_drive(TURNS[turn])
    return p.heading_drive(math.radians(heading or 0.0))


def crabbing(compiled: CompiledRobot, jacobian: np.ndarray) -> tuple[float, float]:
    """How strongly the limbs push the body across the line they push it along best, against
    along it: (that share, the best heading in degrees from the forward axis, in [0, 360)). A
    robot whose every swing servo moves its foot fore and aft pushes across at a few per cent of
    along, and can walk neither sideways nor at a slant."""
    p = pushes(compiled, jacobian)
    best = p.best_heading()
    along = p.strength(best)
    return (p.strength(best + math.pi / 2) / along if along > 0.0 else 0.0), math.degrees(best)


def axis_direction(record: WalkRecord, time: float = 0.0) -> float:
    """The design's forward axis in the world at ``time`` (s) of the walk (rad from world x)."""
    tick = min(int(np.searchsorted(record.times, time)), len(record.times) - 1)
    return float(record.heading[tick]) + math.atan2(record.forward[1], record.forward[0])


def followed(summary: WalkSummary, heading: float) -> dict:
    """How a walk went against its commanded ``heading`` (degrees from the forward axis), from
    its ``summary`` (where speed is measured, in the body's frame as it turns, so a turn before
    the gait locked is no error): the heading error (the crab angle, the direction of travel,
    minus the command, in (-180, 180]) and the speed along the commanded heading and across it
    (m/s; drift: positive to its left)."""
    aim = math.radians(heading)
    v = np.array([summary.speed, summary.sideways_speed])
    return {"heading_error": math.degrees(controller.wrap_difference(
                math.radians(summary.crab_angle) - aim).item()),
            "speed_along_command": float(v @ np.array([math.cos(aim), math.sin(aim)])),
            "drift": float(v @ np.array([-math.sin(aim), math.cos(aim)]))}


def _yaw(quaternion: np.ndarray) -> float:
    """The yaw (rad) of a world-frame orientation quaternion (w, x, y, z), as the IMU reports it."""
    w, x, y, z = quaternion
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


REACHED = 0.08  # m: a waypoint this close to the body's centre is reached


class Navigator:
    """Follows ``waypoints`` ((forward, left) metres from where the walk starts, in the frame the
    robot starts in) with a heading controller on the IMU's yaw and the body's position: every
    ``every`` ticks it aims the walk at the next waypoint, walking straight at it (in the body's
    frame, any heading) where the limbs push that way at least ``min_share`` as strongly as they
    push in their best direction, and turning towards it in place otherwise. A change of
    direction is blended: the swing shares move towards the new ones no faster than from -1 to
    +1 in ``blend`` seconds (the servos' targets never jump), and the oscillators' phases go on
    through it. A waypoint closer than ``tolerance`` (m) is reached;
    :attr:`reached` keeps when, and how near."""

    def __init__(self, pushes: LimbPushes, forward: np.ndarray, waypoints, tolerance: float = REACHED,
                 every: int = 10, min_share: float = 0.6, blend: float = 1.0):
        self.pushes, self.tolerance, self.every, self.min_share = pushes, tolerance, every, min_share
        self.blend = blend
        self._shares: np.ndarray | None = None  # the swing shares sent last
        self._last = 0.0  # s: when they were sent
        self.waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        self._forward = math.atan2(forward[1], forward[0])  # the forward axis in the body's frame
        self._best = pushes.strength(pushes.best_heading())
        self._targets: np.ndarray | None = None  # the waypoints in the world, once the walk starts
        self._tick = 0
        self.reached: list[tuple[float, float]] = []  # (time s, distance m) per waypoint reached

    @property
    def targets(self) -> np.ndarray | None:
        """The waypoints in the world (x, y, m), once the walk has started, else None."""
        return None if self._targets is None else self._targets.copy()

    @property
    def done(self) -> bool:
        """Whether every waypoint has been reached."""
        return len(self.reached) == len(self.waypoints)

    def update(self, time: float, orientation: np.ndarray, position: np.ndarray) -> np.ndarray | None:
        """New swing shares for this tick, or None to keep the present ones."""
        tick, self._tick = self._tick, self._tick + 1
        heading = _yaw(orientation) + self._forward  # the forward axis in the world
        if self._targets is None:
            c, s = math.cos(heading), math.sin(heading)
            self._targets = position[:2] + self.waypoints @ np.array([[c, s], [-s, c]])
        if self.done or tick % self.every:
            return None
        offset = self._targets[len(self.reached)] - position[:2]
        if float(np.hypot(*offset)) < self.tolerance:
            self.reached.append((time, float(np.hypot(*offset))))
            return None
        bearing = math.remainder(math.atan2(offset[1], offset[0]) - heading, 2 * math.pi)
        if self.pushes.strength(bearing) >= self.min_share * self._best:
            aim = self.pushes.heading_drive(bearing)
        else:
            aim = self.pushes.turning_drive(1 if bearing > 0 else -1)
        if self._shares is None:  # the walk's first direction, from standing
            self._shares = aim
        else:
            most = 2.0 * (time - self._last) / self.blend if self.blend > 0 else 2.0
            self._shares = self._shares + np.clip(aim - self._shares, -most, most)
        self._last = time
        return self._shares
