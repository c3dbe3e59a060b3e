"""Figures of a walk: phase differences, gait diagram (paper Fig. 7/8), path, forces."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from modkit import controller
from modkit.controller.phase import wrap_difference
from modkit.report.figures import _plt, _save
from modkit.sim.events import first_event_time
from modkit.sim.walking import stance_threshold


def phase_plot(record, summary, path: Path) -> Path:
    """Each limb's phase minus the first limb's (rad, wrapped to (-pi, pi]) over the walk, with
    the convergence time dashed."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ref = record.phases[:, 0]
    for i, label in enumerate(record.limbs[1:], start=1):
        ax.plot(record.times, wrap_difference(record.phases[:, i] - ref), lw=1,
                label=f"{label} - {record.limbs[0]}")
    if summary.convergence_time is not None:
        ax.axvline(summary.convergence_time, color="k", ls="--", lw=1, label="converged")
    ax.set_ylim(-np.pi, np.pi)
    ax.set_yticks([-np.pi, -np.pi / 2, 0, np.pi / 2, np.pi], ["-π", "-π/2", "0", "π/2", "π"])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("phase difference (rad)")
    ax.set_title(f"{record.design}, {record.mode} K: {summary.gait}", fontsize=9)
    ax.legend(fontsize=7, ncol=3, loc="lower right")
    return _save(fig, path)


def _stance_bars(ax, t, N, labels, threshold, a, b, title, event=None) -> None:
    w = (t >= a) & (t <= b)
    stance = controller.stance_mask(N[w], threshold)
    for i in range(len(labels)):
        ax.fill_between(t[w], i - 0.4, i + 0.4, where=stance[:, i], color="k", step="mid", lw=0)
    if event is not None:
        ax.axvline(event, color="C3", lw=1.5)
    ax.set_xlim(a, b)
    ax.set_xlabel("time (s)")
    ax.set_yticks(range(len(labels)), labels)
    ax.set_title(title, fontsize=9)


def gait_diagram(record, summary, path: Path, span: float = 8.0) -> Path:
    """Stance (loaded foot) as black bars, at the start and at the end of the walk (Fig. 7/8)."""
    plt = _plt()
    t, N = record.times, record.normal_forces
    threshold = stance_threshold(N)
    windows = [((t[0], min(t[-1], t[0] + span)), "start"),
               ((max(t[0], t[-1] - span), t[-1]), f"end: {summary.gait}")]
    fig, axes = plt.subplots(1, 2, figsize=(9, 0.35 * len(record.limbs) + 1.2), sharey=True)
    for ax, ((a, b), title) in zip(axes, windows):
        _stance_bars(ax, t, N, record.limbs, threshold, a, b, title)
    fig.suptitle(f"{record.design}: gait diagram (black: foot loaded)", fontsize=9)
    return _save(fig, path)


def path_plot(record, summary, path: Path) -> Path:
    """The body's path on the ground (x, y in m, ground truth), titled with its forward speed and
    radius of curvature."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 5))
    xy = record.body[:, :2]
    ax.plot(xy[:, 0], xy[:, 1], lw=1.2)
    ax.plot(*xy[0], "go", label="start")
    ax.plot(*xy[-1], "rs", label="end")
    ax.set_aspect("equal", "datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    r = summary.radius_of_curvature
    ax.set_title(f"body path: {summary.speed * 100:.1f} cm/s forward, radius of curvature "
                 f"{'inf' if np.isinf(r) else f'{r:.1f} m'}", fontsize=8)
    ax.legend(fontsize=7)
    return _save(fig, path)


def forces_plot(record, path: Path) -> Path:
    """Each limb's load-cell normal force (N) over the last 6 s of the walk."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3))
    w = record.times >= record.times[-1] - 6.0
    for i, label in enumerate(record.limbs):
        ax.plot(record.times[w], record.normal_forces[w, i], lw=1, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("normal force N (N)")
    ax.legend(fontsize=7, ncol=len(record.limbs))
    ax.set_title(f"{record.design}: ground reaction normal forces, last 6 s", fontsize=9)
    return _save(fig, path)


def walk_figures(record, summary, folder, prefix: str = "walk") -> list[Path]:
    """The walk's figures into ``folder`` (a :class:`modkit.io.outputs.OutputFolder`)."""
    return [
        phase_plot(record, summary, folder.path_for(f"{prefix}_phases.png")),
        gait_diagram(record, summary, folder.path_for(f"{prefix}_gait_diagram.png")),
        path_plot(record, summary, folder.path_for(f"{prefix}_path.png")),
        forces_plot(record, folder.path_for(f"{prefix}_forces.png")),
    ]


def experiment_figure(outcome, path: Path, span: float = 8.0) -> Path:
    """Gait diagram of one experiment case around its first event (Fig. 9e2), or its end."""

    plt = _plt()
    t, N = outcome.times, outcome.normal_forces
    at = first_event_time(outcome.case.events)
    a, b = ((max(t[0], at - span), min(t[-1], at + 2 * span)) if at is not None
            else (max(t[0], t[-1] - span), t[-1]))
    threshold = stance_threshold(N)
    fig, ax = plt.subplots(figsize=(9, 0.35 * len(outcome.limbs) + 1.2))
    after = outcome.result.after.gait if outcome.result.after else "?"
    _stance_bars(ax, t, N, outcome.limbs, threshold, a, b,
                 f"{outcome.case.name}: black, foot loaded; red line, the event; after: {after}", at)
    return _save(fig, path)
