"""What the robot's sensors report at one control tick: the controller's only input."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class SensorFrame:
    """One 50 Hz sample of every sensor, as the real robot would read them.

    ``load_forces``: per load cell, the 3-axis force in the cell's own frame,
    tared so that a foot in the air reads about 0 and a loaded foot reads
    positive along the cell's up axis; ``normal_forces``: the ground reaction
    normal force N_j under each limb (the Tegotae feedback). ``gyro`` is in the
    IMU frame (roll, pitch, yaw rates), ``accelerometer`` too (gravity
    included), ``orientation`` a world-frame quaternion (w, x, y, z).
    ``servo_positions`` are the angles the servos report (quantised).
    """

    time: float
    servo_positions: np.ndarray  # (n_motors,) rad
    load_forces: np.ndarray  # (n_load_cells, 3) N
    normal_forces: np.ndarray  # (n_load_cells,) N
    gyro: np.ndarray  # (3,) rad/s
    accelerometer: np.ndarray  # (3,) m/s^2
    orientation: np.ndarray  # (4,)
