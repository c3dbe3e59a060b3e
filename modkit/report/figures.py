"""Figures like the paper's, drawn with matplotlib (imported lazily, Agg backend), each saying
what it shows and how to read it.

Learning: one twitch, commanded and measured (Fig. 2a), the weights' convergence over the
twitch cycles (Fig. 2b), the Jacobian rescaled per sensor group with a colour bar (Fig. 3), the
limb assignment of eq. (7) (Fig. 4) and the Tegotae matrix K with what it means on the body
(Fig. 5/6).

Every figure has a title, a caption under it (also written into the PNG as its
``Description``), colour bars where colour carries a number, legends outside the data, text
coloured by the luminance of what is behind it, and, on per-limb figures, a small top view of
the body (:func:`limb_map`) that says which limb is where: from the feet of the compiled robot
when given (:func:`foot_layout`), else from the labels (R1 front right, ...). Each public
figure function draws through a ``_draw_*`` twin that returns a
:class:`~modkit.report.drawing.Drawn`, which the tests read.

Each is laid out in inches and drawn once, as it is saved, with the drawing kit
:mod:`modkit.report.drawing`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from modkit.controller.filters import moving_average
from modkit.controller.gait import label_order, limb_location, side_labels
from modkit.controller.probing import STILL_FRAMES
from modkit.io.outputs import OutputFolder
from modkit.report.drawing import (
    BAR_PAD,
    BAR_WIDTH,
    EDGE,
    TICKS,
    Drawn,
    cell_labels,
    collection_paused,
    colorbar,
    figure,
    finish,
    grid,
    heatmap,
    legend_height,
    place_heatmap,
    readable_text_colour,
    rect,
    save,
    text_size,
    title_space,
    xlabel_space,
    ylabel_space,
)
from modkit.report.tables import counted

# --- which limb is where -----------------------------------------------------------------------


def limb_layout(labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None
                ) -> dict[str, tuple[float, float]]:
    """Each limb's place in a top view, (forward, left): the given ``feet`` (label ->
    (forward, left), e.g. :func:`foot_layout`), or from the labels alone: R1..Rk and L1..Lk
    in two rows front to back, P1..Pn round a circle counter-clockwise from the forward axis."""
    if feet is not None and all(l in feet for l in labels):
        return {l: (float(feet[l][0]), float(feet[l][1])) for l in labels}
    out = {}
    k = side_labels(labels)
    for n, label in enumerate(labels):
        if k is not None:
            index = int(label[1:])
            out[label] = (-(index - 1.0), 0.8 if label[0] == "L" else -0.8)
        else:
            digits = "".join(c for c in label if c.isdigit())
            i = int(digits) - 1 if digits else n
            a = 2 * math.pi * i / len(labels)
            out[label] = (math.cos(a), math.sin(a))
    return out


def foot_layout(compiled) -> dict[str, tuple[float, float]]:
    """The feet of a :class:`~modkit.export.compiler.CompiledRobot` at its neutral pose, label
    -> (forward, left) in m from the feet's centre, for :func:`limb_layout`."""
    m = compiled.limb_map
    f = np.array(m.forward, dtype=float)
    f = f / (np.linalg.norm(f) or 1.0)
    left = np.cross([0.0, 0.0, 1.0], f)
    feet = np.array([l.foot_position for l in m.limbs], dtype=float)
    centre = feet.mean(axis=0)
    return {l.label: (float((p - centre) @ f), float((p - centre) @ left))
            for l, p in zip(m.limbs, feet)}


def locations(labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None) -> dict[str, str]:
    """Each limb's place on the body in words ("front right", ...; :func:`limb_location`)."""
    layout = limb_layout(labels, feet)
    return {l: limb_location(l, labels, layout[l]) for l in labels}


def limb_map(ax, labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None,
             colours: Mapping[str, Any] | None = None, highlight: Sequence[str] = (),
             title: str = "which limb is where") -> dict[str, tuple[float, float]]:
    """Draw a small top view of the body into ``ax``: the body's outline, each foot as a disc
    with its label (coloured by ``colours``, ringed when in ``highlight``) and the forward
    arrow, forward to the right and left upwards as in the design picture. Returns the layout."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import to_rgba
    from matplotlib.patches import FancyArrowPatch, Polygon

    layout = limb_layout(labels, feet)
    xy = np.array([layout[l] for l in labels])
    span = float(np.max(np.ptp(xy, axis=0))) or 1.0
    ax.set_aspect("equal")
    ax.axis("off")
    centre = xy.mean(axis=0)
    if len(xy) >= 3:  # the body: the feet's polygon, drawn in towards the centre
        angles = np.arctan2(xy[:, 1] - centre[1], xy[:, 0] - centre[0])
        hull = centre + 0.55 * (xy[np.argsort(angles)] - centre)
        ax.add_patch(Polygon(hull, closed=True, fc="0.88", ec="0.55", lw=0.8, zorder=1))
    # the legs, the feet and their labels: one artist each for all the limbs
    ax.add_collection(LineCollection([(centre, foot) for foot in xy], colors="0.6", linewidths=1.0,
                                     capstyle="projecting", zorder=2), autolim=False)
    fill = [(colours or {}).get(label, "0.35") for label in labels]
    ax.scatter(xy[:, 0], xy[:, 1], s=230, c=fill, zorder=3, linewidths=2.0,
               edgecolors=["k" if label in highlight else "none" for label in labels])
    cell_labels(ax, labels, xy, [readable_text_colour(to_rgba(c)) for c in fill], 6.5, weight="bold",
                zorder=4)
    front = xy[:, 0].max() + 0.25 * span
    ax.add_patch(FancyArrowPatch((front, centre[1]), (front + 0.3 * span, centre[1]),
                                 arrowstyle="-|>", mutation_scale=9, color="k", lw=1.0))
    ax.text(front + 0.15 * span, centre[1] + 0.08 * span, "front", ha="center", va="bottom", fontsize=6)
    ax.set_xlim(xy[:, 0].min() - 0.3 * span, front + 0.4 * span)
    ax.set_ylim(xy[:, 1].min() - 0.3 * span, xy[:, 1].max() + 0.3 * span)
    ax.set_title(title, fontsize=7, y=1.0)
    return layout


def _map_axes(fig, rect=(0.80, 0.62, 0.19, 0.3)):
    """An axes for :func:`limb_map` at ``rect`` of the figure (left, bottom, width, height)."""
    return fig.add_axes(rect)


def _where(label: str, labels: Sequence[str], feet=None) -> str:
    place = locations(labels, feet).get(label, "")
    return f"{label} ({place})" if place else label


# --- Fig. 2a -----------------------------------------------------------------------------------


def twitch_signals(result, path: Path, feet=None) -> Path:
    """Fig. 2a: one twitch of the first lift servo, raw and filtered, the servo's commanded
    goal beside its measured angle."""
    return save(_draw_twitch_signals(result, feet), path)


def _draw_twitch_signals(result, feet=None) -> Drawn:
    from matplotlib.patches import Rectangle

    routine = result.routine
    protocol = routine.protocol
    motor = result.motors.index(result.lift_motors[0])
    rec = next(r for r in routine.recordings if r.motor == motor and r.direction == 1)
    limb = result.structural_limb[motor]
    cell = result.limbs.index(limb) if limb in result.limbs else 0
    axis = result.normal_rows[cell] - 3 * cell
    t = rec.time - rec.time[STILL_FRAMES - 1]
    measured = np.degrees(rec.servo_positions[:, motor])
    goal = np.zeros(len(t))
    ramp = np.degrees(protocol.ramp(1))
    goal[STILL_FRAMES:STILL_FRAMES + len(ramp)] = ramp[:len(goal) - STILL_FRAMES]
    signals = [
        ("servo angle (deg)", measured),
        (f"load cell {limb}\nup axis ({'xyz'[axis]}) (N)", rec.load_forces[:, cell, axis]),
        ("gyro roll\n(rad/s)", rec.gyro[:, 0]),
        ("accelerometer x\n(m/s²)", rec.accelerometer[:, 0]),
    ]
    fig = figure(6.2, 7)
    axes = fig.subplots(len(signals), 1, sharex=True)
    for ax, (name, raw) in zip(axes, signals):
        ax.axvspan(0, t[-1], color="C0", alpha=0.08, lw=0)
        ax.plot(t, raw, ".-", color="0.55", lw=0.8, label="measured, raw\n(every 25 ms)")
        ax.plot(t, moving_average(raw[:, None], 5)[:, 0], "-", color="C0", lw=1.6,
                label="measured, moving\naverage of 5 (eq. 6)")
        ax.set_ylabel(name, fontsize=8)
    # the goal sent at sample k holds until the next: a step after each sample
    axes[0].step(t, np.concatenate([goal[1:], goal[-1:]]), where="post", color="C1", lw=1.6,
                 label=f"commanded goal\n(ramp to {ramp[-1]:.1f}°)")
    shaded = Rectangle((0, 0), 1, 1, color="C0", alpha=0.15, label="the ramp eq. (6)\nlearns on")
    handles, names = axes[0].get_legend_handles_labels()
    axes[-1].set_xlabel("time from the ramp's start (s)")
    width, height = fig.get_size_inches()  # the panels in the left 70 %, 0.2 in apart
    bottom, right, top = EDGE + xlabel_space(), 0.70 * width - EDGE, height - EDGE
    grid(fig, 1.0, bottom, right, top, rows=len(axes), row_gap=0.2)  # their heights choose the y ticks
    left = EDGE + max(ylabel_space(ax, 10, 8) for ax in axes)
    grid(fig, left, bottom, right, top, rows=len(axes), row_gap=0.2)
    fig.legend(handles + [shaded], names + [shaded.get_label()], loc="upper left",
               bbox_to_anchor=(0.71, 0.93), fontsize=7, frameon=False)
    limb_map(_map_axes(fig, (0.73, 0.42, 0.25, 0.25)), result.limbs, feet, highlight=(limb,),
             title=f"twitching: {limb}")
    at_rest = float(np.mean(measured[:STILL_FRAMES]))
    short = float(ramp[-1] - measured[-1])
    c = result.parameters.get("compliance", {}).get("twitching", {})
    setting = (f" (compliance margin {c['margin']}, slope {c['slope']} position units)"
               if {"margin", "slope"} <= set(c) else "")
    title = (f"{result.design}: one twitch of {result.motors[motor]}, the lift servo of "
             f"{_where(limb, result.limbs, feet)}, + direction, first cycle")
    caption = (f"Orange: the goal sent to the servo every {1000 * protocol.dt:.0f} ms, "
               f"{ramp[-1] / len(ramp):.2f}° a sample up to {ramp[-1]:.1f}°. Grey: what the sensors "
               f"read (the servo's own position, in 0.29° steps); blue: its causal moving average of "
               f"5. The measured angle ends {measured[-1]:.1f}°, {short:.1f}° short of the goal, and "
               f"stood {at_rest:.1f}° off it at rest: a compliant position servo{setting} makes "
               "torque in proportion to its error, so it needs an error to carry the leg's load "
               "and to move it, and trails a moving goal. Eq. (6) learns from the measured rates, "
               "so its weights are per degree actually turned. Shaded: the ramp's samples, the "
               f"only ones eq. (6) learns on. Lower panels: the load on {limb}'s cell as its foot "
               "is lifted, and what the IMU on the body sees.")
    return finish(fig, title, caption)


# --- Fig. 2b -----------------------------------------------------------------------------------


def _per_cycle(result, direction: int) -> tuple[np.ndarray | None, dict[int, list[int]]]:
    """The weight history of one twitch direction and, per motor, the update after each of its
    twitches (one per cycle)."""
    jac = result.learning.jacobian
    hist = jac.history_positive if direction == 1 else jac.history_negative
    ends: dict[int, list[int]] = {}
    n = 0
    for record in result.learning.records:
        if record.direction != direction:
            continue
        n += len(record.mdot)
        ends.setdefault(record.motor, []).append(n - 1)
    return hist, ends


ROLE_ORDER = {"lift": 0, "swing": 1, "other": 2}
SETTLED = 0.1  # a weight that changed less than this fraction in the last twitch cycle has settled


def weight_convergence(result, path: Path, feet=None) -> Path:
    """Fig. 2b: each motor's weight on its own limb's load cell (up axis), after each twitch
    cycle, both directions, one panel per motor."""
    return save(_draw_weight_convergence(result, feet), path)


def _draw_weight_convergence(result, feet=None) -> Drawn:
    limbs = sorted(result.limbs, key=label_order)
    where = locations(result.limbs, feet)
    columns = {l: sorted((j for j, own in enumerate(result.structural_limb) if own == l),
                         key=lambda j: (ROLE_ORDER.get(result.motor_roles[j], 3), result.motors[j]))
               for l in limbs}
    n_rows = max([len(v) for v in columns.values()] + [1])
    fig = figure(1.75 * len(limbs) + 0.6, 1.75 * n_rows + 0.4)
    axes = fig.subplots(n_rows, len(limbs), squeeze=False, sharex=True)
    histories = {d: _per_cycle(result, d) for d in (1, -1)}
    changes = []
    for c, limb in enumerate(limbs):
        for r in range(n_rows):
            ax = axes[r][c]
            if r >= len(columns[limb]):
                ax.axis("off")
                continue
            j = columns[limb][r]
            row = result.normal_rows[result.limbs.index(limb)]
            finals = []
            for d, style, marker in ((1, "-", "o"), (-1, "--", "s")):
                hist, ends = histories[d]
                if hist is None or j not in ends:
                    continue
                values = hist[ends[j], row, j]
                cycles = np.arange(1, len(values) + 1)
                ax.plot(cycles, values, style, marker=marker, ms=3.5, lw=1.2,
                        color="C3" if d == 1 else "C0", label=f"{'+' if d == 1 else '-'} twitches")
                if len(values) >= 2:
                    changes.append((result.motor_roles[j], abs(values[-1] - values[-2]),
                                    abs(values[-1]) or 1.0))
                finals.append(values[-1])
            if finals:
                mean = float(np.mean(finals))
                ax.axhline(mean, color="0.3", lw=0.8, ls=":")
                ax.text(0.97, 0.05, f"learned {mean:+.2g}", transform=ax.transAxes, ha="right",
                        va="bottom", fontsize=6.5, color="0.2")
            ax.set_title(f"{result.motors[j]} ({result.motor_roles[j]})", fontsize=7, y=1.0)
            ax.tick_params(labelsize=6.5)
            ax.margins(y=0.25)
            if c == 0:
                ax.set_ylabel("w (N/rad)", fontsize=7)
            if r == n_rows - 1 or r == len(columns[limb]) - 1:
                ax.set_xlabel("twitch cycle", fontsize=7)
                ax.set_xticks(range(1, result.routine.protocol.cycles + 1))
        axes[0][c].annotate(f"{limb} {where[limb]}".strip(), (0.5, 1.28), xycoords="axes fraction",
                            ha="center", fontsize=8, fontweight="bold")
    handles, names = axes[0][0].get_legend_handles_labels()
    width, height = fig.get_size_inches()  # margins in inches: a grid of equal panels needs no tight layout
    fig.subplots_adjust(left=0.7 / width, right=1 - 0.12 / width, bottom=0.5 / height,
                        top=1 - 0.95 / height, wspace=0.5, hspace=0.65)
    fig.legend(handles, names, loc="center", bbox_to_anchor=(0.5, 1 - 0.2 / height), ncol=2, fontsize=7.5,
               frameon=False)
    skipped = sum(own is None for own in result.structural_limb)
    lift = [d / size for role, d, size in changes if role == "lift"]
    lift_sizes = [size for role, _, size in changes if role == "lift"]
    rest = [(d, size) for role, d, size in changes if role != "lift"]
    settled = ""
    if lift:
        settled = ("settles" if max(lift) <= SETTLED else "has not settled yet") + (
            f": the lift servos' weights, which K of eq. (8) is made of, changed by at most "
            f"{100 * max(lift):.0f} % in the last cycle")
    if rest:
        smaller = " (much smaller on this axis)" if lift_sizes and max(
            size for _, size in rest) < 0.3 * min(lift_sizes) else ""
        settled += (("; " if settled else "") + f"the other servos' weights{smaller} by at most "
                    f"{max(d for d, _ in rest):.2g} N/rad")
    title = (f"{result.design}: how the weights of eq. (6) settle, twitch cycle by twitch cycle "
             f"(eta = {result.eta:.3g})")
    caption = ("Each panel is one motor and the weight eq. (6) has learned for it on the up axis of "
               "its own limb's load cell (\"LC L1 up\": the load cell of limb L1, the axis that "
               "points up at the neutral pose), in N of load per rad of servo angle, read after each "
               "of that motor's twitches: red for the + twitches, blue for the - twitches, which "
               "learn apart; dotted, the mean of their last values, the learned Jacobian's entry. Within a "
               "twitch the weight follows each ramp sample and swings; read after each twitch it "
               f"{settled or 'cannot be judged from one cycle'}. A negative weight: turning the "
               "servo positive unloads the cell." +
               (f" {skipped} motor(s) on no limb are not shown." if skipped else ""))
    return finish(fig, title, caption)


# --- Fig. 3 ------------------------------------------------------------------------------------


def jacobian(result, path: Path) -> Path:
    """Fig. 3: both twitch directions, rescaled to +-100 within each sensor group, with a
    colour bar and the scale of each group."""
    return save(_draw_jacobian(result), path)


def _draw_jacobian(result) -> Drawn:
    W = result.learning.jacobian.interleaved.copy()
    n_lc = len(result.cells)
    groups = [("load cells", slice(0, 3 * n_lc), "N/rad"),
              ("body speed", slice(3 * n_lc, 3 * n_lc + 3), "(m/s)/(rad/s)"),
              ("gyro", slice(3 * n_lc + 3, None), "(rad/s)/(rad/s)")]
    scales = []
    for _, span, unit in groups:
        peak = float(np.max(np.abs(W[span]))) or 1.0
        W[span] = 100 * W[span] / peak
        scales.append(f"{peak:.3g} {unit}")
    cols = [f"{m} {d}" for m in result.motors for d in "-+"]
    names = [s.replace("speed", "body speed") for s in result.sensors]
    fig = figure(max(6.5, 0.36 * len(cols) + 2), max(4.5, 0.3 * len(names) + 1))
    ax = fig.add_subplot()
    bar = colorbar(heatmap(ax, W, names, cols, "", vmax=100), "% of the group's largest |weight|")
    for boundary in (3 * n_lc, 3 * n_lc + 3):
        ax.axhline(boundary - 0.5, color="k", lw=1.2)
    for j in range(1, len(result.motors)):
        ax.axvline(2 * j - 0.5, color="0.5", lw=0.4)
    ax.set_title("100 = " + "; ".join(f"{name}: {scale}" for (name, _, _), scale in zip(groups, scales)),
                 fontsize=8, y=1.0)
    width, height = fig.get_size_inches()
    place_heatmap(ax, bar, EDGE + TICKS + text_size(names, 7)[0], EDGE + TICKS + text_size(cols, 7)[0],
                  width - EDGE, height - EDGE - title_space(8))
    title = f"{result.design}: the learned sensor-motor Jacobian, eq. (6), both twitch directions"
    caption = ("Columns: each motor twitched - and +; rows: the sensor channels. Each entry is how much "
               "that channel changed per radian of the motor's angle (a weight of eq. (6)), in percent "
               "of the largest magnitude within its group of rows, so that groups of different units "
               "read on one colour scale: load cells (x, y, z of each cell, in its own frame), body "
               "speed (x, y, z in the IMU's frame, integrated from the accelerometer, gravity removed "
               "at rest) and gyro (roll, pitch, yaw rates). What 100 is in each group is given above "
               "the matrix. Red: the channel grows as the motor turns positive; blue: it falls.")
    return finish(fig, title, caption)


# --- Fig. 4 ------------------------------------------------------------------------------------


def limb_assignment(result, path: Path, feet=None) -> Path:
    """Fig. 4: eq. (7) impact of each motor on each load cell, per motor in percent of its
    strongest; boxes: the motor's own limb, green when eq. (7) found it, red when not."""
    return save(_draw_limb_assignment(result, feet), path)


def _draw_limb_assignment(result, feet=None) -> Drawn:
    from matplotlib.patches import Rectangle

    peak = np.max(result.impact, axis=0)
    impact = 100 * result.impact / np.where(peak > 0, peak, 1.0)
    margins = result.own_cell_margin
    cols = [f"{m}\n{own or '-'} {role}" + ("" if math.isnan(margin) else f"\n×{margin:.2f}")
            for m, own, role, margin in zip(result.motors, result.structural_limb, result.motor_roles,
                                            margins)]
    fig = figure(max(6, 0.75 * len(result.motors) + 2.5), 0.5 * len(result.cells) + 2.2)
    ax = fig.add_subplot()
    where = locations(result.limbs, feet)
    rows = [f"LC {c} ({where[c]})" if where.get(c) else f"LC {c}" for c in result.cells]
    image = heatmap(ax, impact, rows, cols, "", cmap="Purples", vmax=100, fontsize=7)
    bar = colorbar(image, "impact, % of the motor's strongest")
    ax.tick_params(axis="x", rotation=0)
    for j, (own, assigned) in enumerate(zip(result.structural_limb, result.assigned_limb)):
        if own in result.limbs:
            i = result.limbs.index(own)
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False,
                                   ec="#1a9641" if own == assigned else "#d7191c", lw=2.5))
        if assigned != own and assigned in result.limbs:
            ax.plot(j, result.limbs.index(assigned) - 0.3, marker="v", color="#d7191c", ms=5)
    agree, n = result.found, result.limb_motors
    width, height = fig.get_size_inches()  # the matrix and its colour bar in the left 82 %
    place_heatmap(ax, bar, EDGE + TICKS + text_size(rows, 7)[0], EDGE + TICKS + text_size(cols, 7)[1],
                  0.82 * width - EDGE, height - EDGE)
    limb_map(_map_axes(fig, (0.82, 0.35, 0.17, 0.5)), result.limbs, feet)
    verdict = ("every motor was found on its own limb: the twitching recovered the body's structure"
               if agree == n else f"{counted(n - agree, 'motor')} {'was' if n - agree == 1 else 'were'} put "
               "on another limb")
    title = f"{result.design}: limb assignment, eq. (7): {agree}/{n} motors on their own limb"
    caption = ("Each column is a motor (its name, its own limb in the compiled robot and its role, and "
               "×: its impact on its own limb's cell over the strongest other cell's, above 1 when it "
               "wins). Each number is the motor's impact on a load cell, eq. (7) (the size of the "
               "weights of the cell's x, y and z), in percent of that motor's strongest, so the 100 "
               "in each column is the cell eq. (7) assigns it to. A box marks the motor's own limb: "
               "green when eq. (7) assigned it there, red when another cell won (marked ▼). "
               f"Here {verdict}. The walk does not depend on it: K (eq. 8) takes each limb's lift "
               "servo from the compiled robot.")
    return finish(fig, title, caption)


# --- Fig. 5/6 ----------------------------------------------------------------------------------


def tegotae_matrix(result, path: Path, feet=None) -> Path:
    """Fig. 5/6: K of eq. (8), normalised (with the raw scale), and what its entries mean on
    the body: which limbs the lifting of a limb unloads, and which take its load."""
    return save(_draw_tegotae_matrix(result, feet), path)


def _near_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray, within: float = 0.15) -> bool:
    """Whether ``p`` lies within ``within`` of the segment's length of the segment a-b, inside it."""
    d = b - a
    length = float(np.linalg.norm(d)) or 1.0
    t = float((p - a) @ d) / length ** 2
    return 0.0 < t < 1.0 and float(np.linalg.norm(a + t * d - p)) < within * length


def _draw_tegotae_matrix(result, feet=None) -> Drawn:
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    K = np.asarray(result.k, dtype=float)
    scale = float(np.max(np.abs(result.k_raw)))
    fig = figure(10, 4.3)
    heat, ax = fig.add_axes((0.0, 0.0, 0.5, 1.0)), fig.add_axes((0.5, 0.0, 0.5, 1.0))
    rows = [f"lift {l}" for l in result.limbs]
    image = heatmap(heat, K, rows, [f"load {c}".replace(" ", "\n") for c in result.cells],
                    "K, eq. (8), normalised",
                    fmt="{:+.2f}", vmax=1.0, fontsize=7.5)
    bar = colorbar(image, "k_ij (1 = " f"{scale:.3g} N/rad)")
    heat.tick_params(axis="x", rotation=0)
    layout = limb_map(ax, result.limbs, feet, title="K on the body (mean of k_ij and k_ji)")
    n = len(result.limbs)
    for i in range(n):
        for j in range(i + 1, n):
            v = 0.5 * (K[i, j] + K[j, i])
            if abs(v) < 0.05:
                continue
            a, b = np.array(layout[result.limbs[i]]), np.array(layout[result.limbs[j]])
            # an edge that would pass over a third limb (a row of feet) is bent round it
            between = [np.array(layout[l]) for k, l in enumerate(result.limbs) if k not in (i, j)]
            bent = any(_near_segment(p, a, b) for p in between)
            ax.add_patch(FancyArrowPatch(tuple(a), tuple(b), arrowstyle="-", gid="coupling",
                                         connectionstyle=f"arc3,rad={0.35 if bent else 0.0}",
                                         color="#2166ac" if v < 0 else "#b2182b", lw=0.6 + 4 * abs(v),
                                         alpha=0.75, zorder=2.5, shrinkA=0, shrinkB=0))
    ax.legend([Line2D([], [], color="#2166ac", lw=3), Line2D([], [], color="#b2182b", lw=3)],
              ["k < 0: lifting one unloads the other too", "k > 0: the other takes up the load"],
              loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=7, frameon=False)
    width, height = fig.get_size_inches()  # matrix and bar, a gap of 0.5 in, the body, 1.15 : 1
    left, gap = EDGE + TICKS + text_size(rows, 7)[0], 0.5
    bottom = EDGE + max(xlabel_space(7, None), 0.02 * (height - 2 * EDGE) + legend_height(2, 7))
    split = left + 1.15 / 2.15 * (width - EDGE - left - gap)
    place_heatmap(heat, bar, left, bottom, split, height - EDGE - title_space(9))
    ax.set_position(rect(fig, split + gap, bottom, width - EDGE - split - gap,
                         height - EDGE - title_space(7) - bottom))
    largest, extra = result.own_largest, K.shape[1] > n
    title = f"{result.design}: Tegotae coefficients K of eq. (8); sigma = {result.sigma:.3g}"
    caption = ("Left: row i is limb i's lift servo, column j limb j's load cell: k_ij is how the load "
               "on j changes as limb i lifts (eq. 8: w[LCz(j), lift(i)], signed so that k_ii < 0), "
               f"divided by the largest |k| ({scale:.3g} N/rad) so that K lies in [-1, 1] and sigma "
               "alone sets the feedback's strength in eq. (3). Right: the same on the body: a blue "
               "line joins limbs that unload together (lifting one unloads the other, as it unloads "
               "itself), a red line limbs where one takes up the load the other sheds; the thicker, "
               f"the stronger. In {largest} of {n} rows the diagonal (own load) is the largest entry."
               + (" Columns beyond the limbs' own cells are the other load cells (a second cell in a "
                  "limb, one in the body); the body view shows the limbs' own cells only." if extra else ""))
    return finish(fig, title, caption)


def matrix_comparison(result, robot_k: np.ndarray, path: Path, note: str = "") -> Path:
    """The learned K beside the real robot's (both in the learned K's limb order), with their
    difference: where the simulated kit learns otherwise than the robot did."""
    fig = figure(13, 4)
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    labels = result.limbs
    heatmap(axes[0], result.k, labels, labels, "learned in modkit", fmt="{:.2f}", vmax=1.0)
    heatmap(axes[1], robot_k, labels, labels, "learned by the real robot", fmt="{:.2f}", vmax=1.0)
    bar = colorbar(heatmap(axes[2], result.k - robot_k, labels, labels, "modkit minus robot", fmt="{:.2f}",
                           vmax=1.0), "k_ij (normalised)")
    width, height = fig.get_size_inches()  # three boxes alike, the last holding the colour bar too
    names = TICKS + text_size(labels, 7)[0]
    bottom, top, gap = EDGE + names, height - EDGE - title_space(9), names + 0.3
    box = (width - 2 * EDGE - names - 2 * gap) / 3
    x = [EDGE + names + k * (box + gap) for k in range(3)]
    for ax, left in zip(axes[:2], x):
        ax.set_position(rect(fig, left, bottom, (1 - BAR_WIDTH - BAR_PAD) * box, top - bottom))
    place_heatmap(axes[2], bar, x[2], bottom, x[2] + box, top)
    title = (f"{result.design}: normalised Tegotae matrix K (rows: limb i, columns: load cell j)"
             + (f"; {note}" if note else ""))
    caption = ("Each matrix on the same colour scale, -1 (blue) to 1 (red); row i is limb i's lift "
               "servo, column j the load cell of limb j (eq. 8).")
    return save(finish(fig, title, caption), path)


def write_learning(result, folder: OutputFolder, figures: bool = True, feet=None) -> list[Path]:
    """``learning.json`` (and the figures) of a :class:`~modkit.sim.learning.LearningResult`
    into ``folder``; returns the paths. ``feet`` (:func:`foot_layout`) places the limbs in the
    figures' top views."""
    paths = [folder.write_json("learning.json", result.to_dict(), finite=False)]
    return paths + (learning_figures(result, folder, feet) if figures else [])


# A learning's figures, (file name, figure(result, path, feet) -> path): each drawn on its own, so
# that a drawing process can draw them on several cores (modkit.report.jobs)
LEARNING_FIGURES: tuple[tuple[str, Any], ...] = (
    ("fig2a_twitch.png", lambda result, path, feet: twitch_signals(result, path, feet)),
    ("fig2b_convergence.png", lambda result, path, feet: weight_convergence(result, path, feet)),
    ("fig3_jacobian.png", lambda result, path, feet: jacobian(result, path)),
    ("fig4_limb_assignment.png", lambda result, path, feet: limb_assignment(result, path, feet)),
    ("fig5_tegotae.png", lambda result, path, feet: tegotae_matrix(result, path, feet)),
)


@collection_paused()
def learning_figures(result, folder: OutputFolder, feet=None) -> list[Path]:
    """Fig. 2a, 2b, 3, 4 and 5/6 of a :class:`~modkit.sim.learning.LearningResult`
    (:data:`LEARNING_FIGURES`), as PNGs into ``folder`` (the garbage collector paused meanwhile:
    :func:`collection_paused`); returns their paths."""
    return [figure(result, folder.path_for(name), feet) for name, figure in LEARNING_FIGURES]
