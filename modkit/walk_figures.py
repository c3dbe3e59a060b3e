"""Figures of a walk: phase differences, gait diagram (paper Fig. 7/8), path, forces."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from controller.phase import wrap_difference

from .figures import _plt


def phase_plot(record, summary, path: Path) -> Path:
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
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def gait_diagram(record, summary, path: Path, span: float = 8.0) -> Path:
    """Stance (loaded foot) as black bars, at the start and at the end of the walk."""
    plt = _plt()
    t, N = record.times, record.normal_forces
    threshold = 0.05 * np.mean(N[: max(1, len(t) // 10)].sum(axis=1)) / len(record.limbs)
    windows = [(t[0], min(t[-1], t[0] + span)), (max(t[0], t[-1] - span), t[-1])]
    fig, axes = plt.subplots(1, 2, figsize=(9, 0.35 * len(record.limbs) + 1.2), sharey=True)
    for ax, (a, b) in zip(axes, windows):
        w = (t >= a) & (t <= b)
        for i, label in enumerate(record.limbs):
            stance = N[w, i] > threshold
            ax.fill_between(t[w], i - 0.4, i + 0.4, where=stance, color="k", step="mid", lw=0)
        ax.set_xlim(a, b)
        ax.set_xlabel("time (s)")
    axes[0].set_yticks(range(len(record.limbs)), record.limbs)
    axes[0].set_title("start", fontsize=9)
    axes[1].set_title(f"end: {summary.gait}", fontsize=9)
    fig.suptitle(f"{record.design}: gait diagram (black: foot loaded)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def path_plot(record, summary, path: Path) -> Path:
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
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def forces_plot(record, path: Path) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3))
    w = record.times >= record.times[-1] - 6.0
    for i, label in enumerate(record.limbs):
        ax.plot(record.times[w], record.normal_forces[w, i], lw=1, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("normal force N (N)")
    ax.legend(fontsize=7, ncol=len(record.limbs))
    ax.set_title(f"{record.design}: ground reaction normal forces, last 6 s", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def walk_figures(record, summary, folder: Path, prefix: str = "walk") -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    return [
        phase_plot(record, summary, folder / f"{prefix}_phases.png"),
        gait_diagram(record, summary, folder / f"{prefix}_gait_diagram.png"),
        path_plot(record, summary, folder / f"{prefix}_path.png"),
        forces_plot(record, folder / f"{prefix}_forces.png"),
    ]
