"""Figures like the paper's, drawn with matplotlib (imported lazily, Agg backend).

Learning: raw and filtered signals of one twitch (Fig. 2a), weight
convergence (Fig. 2b), the Jacobian normalised per sensor group (Fig. 3), the
limb-assignment table (Fig. 4) and the Tegotae matrix before and after
normalisation (Fig. 5/6).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from modkit.controller.filters import moving_average
from modkit.controller.probing import STILL_FRAMES
from modkit.io.outputs import OutputFolder, atomic_path


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    """Write ``fig`` to ``path`` (renamed into place when complete) and close it."""
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120)
    finally:
        _plt().close(fig)
    return path


def _heatmap(ax, M, rows, cols, title, fmt="{:.0f}", vmax=None, cmap="RdBu_r"):
    vmax = vmax or (np.max(np.abs(M)) or 1.0)
    ax.imshow(M, cmap=cmap, vmin=-vmax if cmap == "RdBu_r" else 0, vmax=vmax, aspect="auto")
    ax.set_xticks(range(len(cols)), cols, rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=7)
    for i in range(M.shape[0]):
        for j in range(M.shape[1]):
            ax.text(j, i, fmt.format(M[i, j]), ha="center", va="center", fontsize=6)
    ax.set_title(title, fontsize=9)


def twitch_signals(result, path: Path) -> Path:
    """Fig. 2a: one twitch of the first lift servo, raw and filtered."""
    plt = _plt()
    routine = result.routine
    motor = result.motors.index(result.lift_motors[0])
    rec = next(r for r in routine.recordings if r.motor == motor and r.direction == 1)
    limb = result.structural_limb[motor]
    cell = result.limbs.index(limb) if limb in result.limbs else 0
    t = rec.time - rec.time[STILL_FRAMES - 1]
    signals = [
        ("servo position (deg)", np.degrees(rec.servo_positions[:, motor])),
        (f"load cell {limb} z (N)", rec.load_forces[:, cell, 2]),
        ("gyro roll (rad/s)", rec.gyro[:, 0]),
        ("accelerometer x (m/s²)", rec.accelerometer[:, 0]),
    ]
    fig, axes = plt.subplots(len(signals), 1, figsize=(6, 7), sharex=True)
    for ax, (name, raw) in zip(axes, signals):
        ax.plot(t, raw, ".-", color="0.6", lw=0.8, label="raw")
        ax.plot(t, moving_average(raw[:, None], 5)[:, 0], "-", color="C0", lw=1.5,
                label="moving average (5)")
        ax.axvspan(0, t[-1], color="C0", alpha=0.08)
        ax.set_ylabel(name, fontsize=8)
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"{result.design}: twitch of {result.motors[motor]} (+), learning on the shaded ramp",
                      fontsize=9)
    axes[-1].set_xlabel("time from ramp start (s)")
    return _save(fig, path)


def weight_convergence(result, path: Path) -> Path:
    """Fig. 2b: each motor's weight on its own limb's load cell (up axis), over the updates."""
    plt = _plt()
    hist = result.learning.jacobian.history_positive
    fig, ax = plt.subplots(figsize=(6, 3.5))
    if hist is not None:
        for j, name in enumerate(result.motors):
            limb = result.structural_limb[j]
            if limb is None:
                continue
            row = result.normal_rows[result.limbs.index(limb)]
            series = hist[:, row, j]
            moving = np.flatnonzero(np.diff(series, prepend=0.0) != 0)
            ax.plot(series[moving], lw=1, label=f"{name} -> LC {limb} up")
        ax.set_xlabel("update (ramp samples of that motor, positive twitches)")
        ax.set_ylabel("w (N/rad)")
        ax.legend(fontsize=6, ncol=2)
        ax.set_title(f"{result.design}: weight convergence, eq. (6), eta = {result.eta:.3g}",
                     fontsize=9)
    return _save(fig, path)


def jacobian(result, path: Path) -> Path:
    """Fig. 3: both twitch directions, rescaled to +-100 within each sensor group."""
    plt = _plt()
    W = result.learning.jacobian.interleaved.copy()
    n_lc = len(result.limbs)
    for rows in (slice(0, 3 * n_lc), slice(3 * n_lc, 3 * n_lc + 3), slice(3 * n_lc + 3, None)):
        peak = np.max(np.abs(W[rows])) or 1.0
        W[rows] = 100 * W[rows] / peak
    cols = [f"{m} {d}" for m in result.motors for d in "-+"]
    fig, ax = plt.subplots(figsize=(max(6, 0.35 * len(cols)), max(4, 0.3 * len(result.sensors))))
    _heatmap(ax, W, result.sensors, cols, f"{result.design}: learnt weights, rescaled to ±100 per group")
    return _save(fig, path)


def limb_assignment(result, path: Path) -> Path:
    """Fig. 4: eq. (7) impact per load cell and motor; boxes: the structural limb."""
    plt = _plt()
    impact = 100 * result.impact / (np.max(result.impact) or 1.0)
    fig, ax = plt.subplots(figsize=(max(5, 0.6 * len(result.motors)), 0.5 * len(result.limbs) + 1.5))
    _heatmap(ax, impact, [f"LC {l}" for l in result.limbs], result.motors,
             f"{result.design}: limb assignment, eq. (7); {sum(result.agreement)}/{len(result.motors)} "
             "motors on their own limb", cmap="Greens")
    for j, (own, assigned) in enumerate(zip(result.structural_limb, result.assigned_limb)):
        if own in result.limbs:
            i = result.limbs.index(own)
            ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False,
                                       ec="C2" if own == assigned else "C3", lw=2))
    return _save(fig, path)


def tegotae_matrix(result, path: Path) -> Path:
    """Fig. 5/6: K from eq. (8), before and after normalisation."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    _heatmap(axes[0], result.k_raw, result.limbs, result.limbs, "K, eq. (8)", fmt="{:.2g}")
    _heatmap(axes[1], result.k, result.limbs, result.limbs, "K normalised to [-1, 1]", fmt="{:.2f}",
             vmax=1.0)
    fig.suptitle(f"{result.design}: Tegotae coefficients (rows: limb i, columns: feedback from j); "
                 f"sigma = {result.sigma:.3g}", fontsize=9)
    return _save(fig, path)


def matrix_comparison(result, robot_k: np.ndarray, path: Path, note: str = "") -> Path:
    """The learned K beside the real robot's (both in the learned K's limb order), with their
    difference: where the simulated kit learns otherwise than the robot did."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    _heatmap(axes[0], result.k, result.limbs, result.limbs, "learned in modkit", fmt="{:.2f}", vmax=1.0)
    _heatmap(axes[1], robot_k, result.limbs, result.limbs, "learned by the real robot", fmt="{:.2f}",
             vmax=1.0)
    _heatmap(axes[2], result.k - robot_k, result.limbs, result.limbs, "modkit minus robot", fmt="{:.2f}",
             vmax=1.0)
    fig.suptitle(f"{result.design}: normalised Tegotae matrix K (rows: limb i, columns: load cell j)"
                 + (f"; {note}" if note else ""), fontsize=9)
    return _save(fig, path)


def write_learning(result, folder: OutputFolder, figures: bool = True) -> list[Path]:
    """``learning.json`` (and the figures) of a :class:`~modkit.sim.learning.LearningResult`
    into ``folder``; returns the paths."""
    import json

    paths = [folder.write_text("learning.json", json.dumps(result.to_dict(), indent=1) + "\n")]
    return paths + (learning_figures(result, folder) if figures else [])


def learning_figures(result, folder: OutputFolder) -> list[Path]:
    """Fig. 2a, 2b, 3, 4 and 5/6 of a :class:`~modkit.sim.learning.LearningResult`, as PNGs
    into ``folder``; returns their paths."""
    return [
        twitch_signals(result, folder.path_for("fig2a_twitch.png")),
        weight_convergence(result, folder.path_for("fig2b_convergence.png")),
        jacobian(result, folder.path_for("fig3_jacobian.png")),
        limb_assignment(result, folder.path_for("fig4_limb_assignment.png")),
        tegotae_matrix(result, folder.path_for("fig5_tegotae.png")),
    ]
