"""Commanded directions for a compiled robot: its limbs' pushes from one twitch session
(:mod:`controller.steering`), with the cells' orientation and the feet at the neutral pose."""

from __future__ import annotations

import math

import numpy as np

from modkit.controller.steering import LimbPushes, limb_pushes
from modkit.controller.twitch import SensorLayout
from modkit.export.compiler import CompiledRobot
from modkit.sim.runtime import Simulation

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
