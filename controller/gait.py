"""Gait analysis of recorded runs: convergence, gait type, straightness, speed, stance (section V).

Phase records are arrays (T samples x n_limbs) in radians; positions are (T x 2) or (T x 3)
with z up, so the ground plane is x, y. Limb labels follow the paper: R or L, then the
segment number from the front (R1 and L1 are the front limbs).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from .errors import ControllerError, checked_array
from .phase import TWO_PI, circular_mean, wrap_difference, wrap_phase


def limb_pairs(n_limbs: int) -> tuple[tuple[int, int], ...]:
    """The (i, j) pairs, i < j, in the column order of :func:`phase_differences`."""
    return tuple(combinations(range(n_limbs), 2))


def phase_differences(phases: np.ndarray) -> np.ndarray:
    """phi_i - phi_j wrapped to (-pi, pi] for every pair of :func:`limb_pairs`, along the last axis."""
    phi = np.asarray(phases, dtype=float)
    pairs = limb_pairs(phi.shape[-1])
    i, j = (np.array([p[k] for p in pairs], dtype=int) for k in (0, 1))
    return wrap_difference(phi[..., i] - phi[..., j])


def convergence_time(times: np.ndarray, phases: np.ndarray, *, omega: float = math.pi, tolerance: float = 0.3,
                     hold_cycles: float = 3.0) -> float | None:
    """The time from which the phase relation between the limbs stays fixed, or ``None``.

    Definition: let T = 2 pi / omega be one cycle. The final value of each pairwise phase
    difference is its circular mean over the last cycle of the record (times >= t_end - T).
    The result is the earliest sample time t_k such that, for every sample from k to the end
    and every pair, the circular distance between the difference and its final value is at
    most ``tolerance`` (rad), and the record from t_k on lasts at least ``hold_cycles`` * T.
    ``None`` if no sample satisfies both.
    """
    t = checked_array("times", times, (None,))
    phi = checked_array("phases", phases, (len(t), None))
    if phi.shape[1] < 2:
        raise ControllerError("phases", "needs at least two limbs to have a phase relation", value=phi.shape)
    if np.any(np.diff(t) <= 0.0):
        raise ControllerError("times", "must increase strictly")
    if not omega > 0.0:
        raise ControllerError("omega", "the descending drive must be positive to define a cycle", value=omega)
    period = TWO_PI / omega
    if t[-1] - t[0] < period:
        raise ControllerError("times", "the record is shorter than one cycle", value=float(t[-1] - t[0]),
                              expected=f"at least 2 pi / omega = {period:.3g} s")
    delta = phase_differences(phi)
    final = circular_mean(delta[t >= t[-1] - period], axis=0)
    error = np.max(np.abs(wrap_difference(delta - final)), axis=1)
    outside = np.flatnonzero(error > tolerance)
    k = 0 if len(outside) == 0 else outside[-1] + 1
    if k == len(t) or t[-1] - t[k] < hold_cycles * period:
        return None
    return float(t[k])


def label_order(label: str) -> tuple[int, int, str]:
    """Sort key for limb labels: R before L, then by segment number; other labels last."""
    match = re.fullmatch(r"([RL])(\d+)", label)
    if match is None:
        return (2, 0, label)
    return (0 if match[1] == "R" else 1, int(match[2]), label)


@dataclass(frozen=True)
class Gait:
    """Limbs grouped by phase, in the paper's notation, e.g. ``(R1L2)(R2L1)``.

    Attributes:
        groups: the limb labels moving together, each sorted by :func:`label_order`.
        notation: the groups written one after the other, in brackets.
        group_phases: circular mean phase of each group, rad in [0, 2 pi).
        lags: (group_phases[g] - group_phases[g + 1]) mod 2 pi: how far each group trails the
            previous one (pi for a trot, 2 pi / 3 or 4 pi / 3 between the pairs of a bipod).
    """

    groups: tuple[tuple[str, ...], ...]
    notation: str
    group_phases: tuple[float, ...]
    lags: tuple[float, ...]

    @property
    def unsynchronized(self) -> tuple[str, ...]:
        """Limbs in phase with no other limb (the paper's "not sync")."""
        return tuple(group[0] for group in self.groups if len(group) == 1)


def classify_gait(final_phases: Sequence[float] | np.ndarray, labels: Sequence[str],
                  tolerance: float = 0.5) -> Gait:
    """Group the limbs that move in phase and name the gait.

    Limbs are sorted round the circle and neighbours closer than ``tolerance`` (rad) are
    joined: single-linkage clustering on the circle, so grouping is transitive (a chain of
    close limbs is one group). Groups are sorted by their lowest label (:func:`label_order`),
    which puts the group of R1 first when there is one; a limb in phase with no other limb
    is a group of its own.
    """
    phi = wrap_phase(checked_array("final_phases", final_phases, (len(labels),)))
    if len(set(labels)) != len(labels) or len(labels) == 0:
        raise ControllerError("labels", "need one distinct label per limb", value=list(labels))
    n = len(phi)
    order = np.argsort(phi)
    gaps = np.diff(np.append(phi[order], phi[order[0]] + TWO_PI))  # gaps[k]: order[k] to the next limb
    wide = np.flatnonzero(gaps >= tolerance)
    start = 0 if len(wide) == 0 else wide[0] + 1  # begin after a wide gap: no group straddles 2 pi
    clusters: list[list[int]] = []
    for step in range(n):
        k = (start + step) % n
        if step == 0 or gaps[(k - 1) % n] >= tolerance:
            clusters.append([])
        clusters[-1].append(int(order[k]))
    members = [(sorted((labels[i] for i in c), key=label_order), c) for c in clusters]
    members.sort(key=lambda item: label_order(item[0][0]))
    groups = tuple(tuple(names) for names, _ in members)
    group_phases = tuple(float(circular_mean(phi[c])) for _, c in members)
    lags = tuple(float(wrap_phase(a - b)) for a, b in zip(group_phases, group_phases[1:]))
    return Gait(groups, "".join("(" + "".join(g) + ")" for g in groups), group_phases, lags)


@dataclass(frozen=True)
class Circle:
    """A circle in the plane; a straight line is ``radius = inf`` with centre (nan, nan)."""

    centre: tuple[float, float]
    radius: float


def fit_circle(xy: np.ndarray) -> Circle:
    """Algebraic (Kasa) least-squares circle through (N x 2) points.

    Solves x**2 + y**2 + D x + E y + F = 0 for D, E, F in the least-squares sense (on points
    centred at their mean, for conditioning); centre (-D/2, -E/2), radius
    sqrt(D**2/4 + E**2/4 - F). Collinear points (the smaller singular value of the centred
    points below 1e-12 of the larger) give an infinite radius.
    """
    points = checked_array("xy", xy, (None, 2))
    if len(points) < 3:
        raise ControllerError("xy", "a circle needs at least 3 points", value=len(points))
    mean = points.mean(axis=0)
    u = points - mean
    spread = np.linalg.svd(u, compute_uv=False)
    if spread[0] == 0.0:
        raise ControllerError("xy", "all points coincide, so no path shape can be fitted")
    if spread[1] <= 1e-12 * spread[0]:
        return Circle((math.nan, math.nan), math.inf)
    design = np.column_stack([u, np.ones(len(u))])
    (d, e, f), *_ = np.linalg.lstsq(design, -np.sum(u * u, axis=1), rcond=None)
    centre = mean + (-0.5 * d, -0.5 * e)
    return Circle((float(centre[0]), float(centre[1])), float(math.sqrt(0.25 * (d * d + e * e) - f)))


def path_curvature_radius(positions: np.ndarray, stride_samples: int = 1) -> float:
    """Radius of curvature of a body path (Table I): the :func:`fit_circle` radius of its x, y,
    averaged first over ``stride_samples`` consecutive samples (one stride).

    A gait sways the body from side to side once a stride; fitted raw, that sway bends even a
    straight path into a circle of a metre or so. The average over a whole stride removes it
    (and its harmonics) and keeps the path's own curve.
    """
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ControllerError("positions", "must be (T, 2) or (T, 3)", value=p.shape)
    if stride_samples < 1:
        raise ControllerError("stride_samples", "must be at least 1", value=stride_samples)
    xy = p[:, :2]
    if len(xy) - stride_samples + 1 >= 3:
        c = np.cumsum(np.vstack([np.zeros(2), xy]), axis=0)
        xy = (c[stride_samples:] - c[:-stride_samples]) / stride_samples
    return fit_circle(xy).radius


def speed_along(positions: np.ndarray, times: np.ndarray, forward: Sequence[float] | np.ndarray,
                heading: np.ndarray | None = None) -> float:
    """Mean speed along the robot's forward axis, m/s.

    Without ``heading``: along the fixed unit vector u of ``forward``,
    (p_end - p_0) . u / (t_end - t_0). With ``heading``, u turns with the body: ``heading``
    is the body's yaw per sample (rad), counted from a pose in which ``forward`` was the
    robot's forward direction, and each step's displacement is projected on ``forward``
    rotated about z by the yaw at the step's midpoint. A robot walking a circle then gets its
    walking speed, not the shrinking progress along its first direction.
    """
    t = checked_array("times", times, (None,))
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] not in (2, 3) or len(p) != len(t) or len(t) < 2:
        raise ControllerError("positions", "must be (T, 2) or (T, 3) with T = len(times) >= 2",
                              value=p.shape, expected=f"T = {len(t)}")
    u = checked_array("forward", forward, (p.shape[1],))
    if np.linalg.norm(u) == 0.0 or t[-1] <= t[0]:
        raise ControllerError("forward, times",
                              "need a non-zero forward vector and a record of positive length")
    u = u / np.linalg.norm(u)
    if heading is None:
        return float((p[-1] - p[0]) @ u / (t[-1] - t[0]))
    yaw = np.unwrap(checked_array("heading", heading, (len(t),)))
    turn = 0.5 * (yaw[1:] + yaw[:-1])
    c, s_ = np.cos(turn), np.sin(turn)
    step = np.diff(p, axis=0)
    along = step[:, 0] * (c * u[0] - s_ * u[1]) + step[:, 1] * (s_ * u[0] + c * u[1])
    if p.shape[1] == 3:
        along = along + step[:, 2] * u[2]
    return float(along.sum() / (t[-1] - t[0]))


def stance_mask(normal_forces: np.ndarray, threshold: float) -> np.ndarray:
    """(T, n_limbs) booleans: True where a foot carries more than ``threshold`` newtons (gait diagrams)."""
    return checked_array("normal_forces", normal_forces, (None, None)) > threshold


def duty_factors(normal_forces: np.ndarray, threshold: float) -> np.ndarray:
    """The fraction of samples each limb spends in stance, per :func:`stance_mask`."""
    return np.mean(stance_mask(normal_forces, threshold), axis=0)
