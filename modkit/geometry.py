"""Rigid-body geometry: rotations and homogeneous transforms (pure numpy).

All transforms are 4x4 homogeneous matrices mapping child coordinates to parent
coordinates. Angles are radians unless a name says ``_deg``.
"""

from __future__ import annotations

import math

import numpy as np

Vector = np.ndarray
Transform = np.ndarray


def unit(v) -> Vector:
    """``v`` scaled to length 1."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if n == 0.0:
        raise ValueError("zero-length vector has no direction")
    return v / n


def axis_angle(axis, angle: float) -> np.ndarray:
    """Rotation matrix of ``angle`` about ``axis`` (Rodrigues' formula)."""
    x, y, z = unit(axis)
    c, s = math.cos(angle), math.sin(angle)
    C = 1.0 - c
    return np.array(
        [
            [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
        ]
    )


def frame_from_normal_ref(normal, ref) -> np.ndarray:
    """Rotation whose columns are (ref, normal x ref, normal): x = ref, z = normal."""
    z = unit(normal)
    x = unit(ref)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def transform(rotation=None, translation=None) -> Transform:
    """Homogeneous transform from a rotation matrix and a translation."""
    T = np.eye(4)
    if rotation is not None:
        T[:3, :3] = rotation
    if translation is not None:
        T[:3, 3] = translation
    return T


def translation(p) -> Transform:
    """Homogeneous transform that moves by ``p`` without rotating."""
    return transform(translation=p)


def invert(T: Transform) -> Transform:
    """Inverse of the rigid transform ``T``."""
    R = T[:3, :3]
    return transform(R.T, -R.T @ T[:3, 3])


def apply(T: Transform, points) -> np.ndarray:
    """Transform points (shape (3,) or (n, 3))."""
    p = np.asarray(points, dtype=float)
    return p @ T[:3, :3].T + T[:3, 3]


def quat_from_matrix(R) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    unit = np.array(q)
    unit /= np.linalg.norm(unit)
    return unit if unit[0] >= 0 else -unit


def rotate_inertia(I, R) -> np.ndarray:
    """Inertia tensor expressed in a frame rotated by ``R``: R I R^T."""
    return R @ I @ R.T


def parallel_axis(I_com, mass: float, offset) -> np.ndarray:
    """Inertia about a point displaced by ``offset`` from the centre of mass."""
    d = np.asarray(offset, dtype=float)
    return I_com + mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
