"""Figures of a walk: phases relative to one limb (unwrapped, and on a clock), the gait diagram
(paper Fig. 7/8), the body's path (with what it was commanded to follow, :class:`Course`) and
the feet's loads, each with a caption that says how to read it and, where it is about limbs, a
top view of which limb is where (:func:`modkit.report.figures.limb_map`); laid out in inches
and drawn once, as it is saved, with the drawing kit :mod:`modkit.report.drawing`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modkit import controller
from modkit.controller.gait import label_order
from modkit.report.drawing import (
    EDGE,
    LABEL_PAD,
    TICKS,
    TITLE_SIZE,
    Drawn,
    cell_labels,
    collection_paused,
    figure,
    finish,
    legend_height,
    limb_colours,
    rect,
    save,
    text_size,
    title_space,
    xlabel_space,
    xtick_overhang,
    ylabel_space,
    ytick_width,
)
from modkit.report.figures import limb_map, locations
from modkit.sim.events import first_event_time
from modkit.sim.walking import stance_threshold

GROUP_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666")
LINE_STYLES = (("-", 3.4), ("--", 2.4), ("-.", 1.7), (":", 1.4), ("-", 1.0), ("--", 0.9), (":", 0.8))
BELOW_ZERO = math.radians(22.5)  # an unwrapped relative phase ends in [-22.5, 337.5) degrees


def group_colours(groups, labels) -> dict[str, str]:
    """A colour per limb, the same for the limbs of one gait group (``groups`` as in the
    summary); limbs in no group grey."""
    colours = {label: "0.45" for label in labels}
    for g, members in enumerate(groups):
        for label in members:
            colours[label] = GROUP_COLOURS[g % len(GROUP_COLOURS)]
    return colours


def relative_phases_unwrapped(record) -> np.ndarray:
    """(T, n_limbs) each limb's phase minus the first limb's (rad), followed continuously
    (``np.unwrap``, no jump at +-pi) and shifted by whole cycles so that its mean over the last
    cycle lies in [-22.5, 337.5) degrees: where the summary's relative phase (0-360) is, with a
    phase just below 360 shown near 0."""
    rel = np.unwrap(record.phases - record.phases[:, :1], axis=0)
    last = record.times >= record.times[-1] - record.cycle
    end = rel[last].mean(axis=0)
    target = np.mod(end + BELOW_ZERO, 2 * math.pi) - BELOW_ZERO
    return rel + 2 * math.pi * np.round((target - end) / (2 * math.pi))


def phase_plot(record, summary, path: Path, feet=None) -> Path:
    """Each limb's phase minus the first limb's (degrees, unwrapped) over the walk, with the
    convergence time dashed; the last cycle's phases on a clock; which limb is where."""
    return save(_draw_phase_plot(record, summary, feet), path)


def _draw_phase_plot(record, summary, feet=None) -> Drawn:
    labels, ref = record.limbs, record.limbs[0]
    colours = limb_colours(labels)
    rel = np.degrees(relative_phases_unwrapped(record))
    fig = figure(11, 4.4)
    ax = fig.add_axes((0.1, 0.2, 0.6, 0.7))
    clock = fig.add_axes((0.8, 0.6, 0.15, 0.3), projection="polar")
    ends, placed = _draw_relative_phases(ax, record, summary, rel, colours)
    _draw_phase_clock(clock, labels, ends, colours)
    body = fig.add_axes((0.8, 0.1, 0.15, 0.3))
    limb_map(body, labels, feet, colours=colours, highlight=(ref,))
    _place_phase_plot(ax, clock, body, len(labels), [", ".join(n) for _, n in placed])
    return finish(fig, *_phase_plot_text(record, summary))


def _draw_relative_phases(ax, record, summary, rel: np.ndarray, colours
                          ) -> tuple[np.ndarray, list[tuple[float, list[str]]]]:
    """Each limb's phase relative to the first (``rel``, (T, n_limbs) degrees, unwrapped) as a
    line into ``ax``, the limbs named at the right where their lines end (those within 12 degrees
    of one another together), the convergence time dashed and the time from it shaded. Returns
    the last cycle's mean of each line and the names at the right ((degrees, limbs), lowest
    first)."""
    from matplotlib.ticker import MultipleLocator

    labels, ref = record.limbs, record.limbs[0]
    ax.plot(record.times, rel[:, 0], color="0.5", lw=0.8, label=f"{ref} (the reference)")
    for k, i in enumerate(range(1, len(labels))):
        style, width = LINE_STYLES[k % len(LINE_STYLES)]
        ax.plot(record.times, rel[:, i], ls=style, lw=width, color=colours[labels[i]], alpha=0.9,
                label=f"{labels[i]} − {ref}")
    ends = rel[record.times >= record.times[-1] - record.cycle].mean(axis=0)
    placed: list[tuple[float, list[str]]] = []
    for i in np.argsort(ends):
        if placed and abs(ends[i] - placed[-1][0]) < 12.0:
            placed[-1][1].append(labels[i])
        else:
            placed.append((float(ends[i]), [labels[i]]))
    for y, names in placed:
        ax.annotate(", ".join(sorted(names, key=label_order)), (1.0, y), xycoords=ax.get_yaxis_transform(),
                    xytext=(4, 0), textcoords="offset points", va="center", fontsize=7, annotation_clip=False)
    if summary is not None and summary.convergence_time is not None:
        ax.axvline(summary.convergence_time, color="k", ls="--", lw=1,
                   label=f"converged, {summary.convergence_time:.1f} s")
        ax.axvspan(summary.convergence_time, record.times[-1], color="0.5", alpha=0.07, lw=0)
    low, high = float(np.min(rel)), float(np.max(rel))
    step = 90.0 * max(1, math.ceil((high - low) / 900.0))
    ax.yaxis.set_major_locator(MultipleLocator(step))
    ax.set_ylim(min(low, -30.0) - 15, max(high, 210.0) + 15)
    ax.grid(axis="y", color="0.9", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"phase relative to {ref} (deg, unwrapped)")
    ax.set_xlim(record.times[0], record.times[-1])
    return ends, placed


def _draw_phase_clock(clock, labels, ends: np.ndarray, colours) -> None:
    """The last cycle's phases relative to the first limb (``ends``, degrees) on the polar axes
    ``clock``: 0 at the top, counter-clockwise, each limb a spoke of its own length."""
    clock.set_theta_zero_location("N")
    clock.set_theta_direction(1)
    final = np.radians(ends)
    for i, label in enumerate(labels):
        r = 1.0 + 0.15 * i
        clock.plot([final[i], final[i]], [0, r], color=colours[label], lw=1.2)
        clock.plot([final[i]], [r], "o", color=colours[label], ms=6)
        clock.annotate(label, (final[i], r), xytext=(5, 0), textcoords="offset points", fontsize=7,
                       va="center")
    clock.set_rticks([])
    clock.set_ylim(0, 1.3 + 0.15 * len(labels))
    clock.set_xticks(np.radians([0, 90, 180, 270]), ["0°", "90°", "180°", "270°"], fontsize=7)
    clock.set_title(f"last cycle, relative to {labels[0]}", fontsize=7.5)


def _place_phase_plot(ax, clock, body, limbs: int, end_labels: list[str]) -> None:
    """Lay the phase plot out in inches: the phases ``ax`` at the left, the names of their ends
    (``end_labels``) at its right, the legend under it; the ``clock`` over the ``body`` (the top
    view) at the right."""
    fig = ax.figure
    width, height = fig.get_size_inches()
    ncol = min(4, limbs + 1)
    legend_rows = math.ceil(len(ax.get_legend_handles_labels()[1]) / ncol)
    below = xlabel_space() + 0.05
    bottom = EDGE + legend_height(legend_rows, 7) + below
    column = 2.0  # in: the clock and the body
    theta = text_size(["0°"], 7)[1] + 0.05  # a label round the clock and its gap
    clock_top = height - EDGE - title_space(7.5) - theta
    side = 1.25  # in: the clock's box
    right = width - EDGE - column - 0.25 - 4 / 72 - text_size(end_labels, 7)[0]
    left = EDGE + ylabel_space(ax)
    ax.set_position(rect(fig, left, bottom, right - left, clock_top - bottom))
    ax.legend(fontsize=7, ncol=ncol, loc="upper center", frameon=False,
              bbox_to_anchor=(0.5, -below / (clock_top - bottom)))
    clock.set_position(rect(fig, width - EDGE - column, clock_top - side, column, side))
    body_top = clock_top - side - theta - title_space(7) - 0.15
    body.set_position(rect(fig, width - EDGE - column, bottom, column, body_top - bottom))


def stopped(record) -> str:
    """When a walk that stopped early (its simulation failed) stopped, in words; "" otherwise."""
    if record.failure is None:
        return ""
    at = record.failure_time if record.failure_time is not None else float(record.times[-1])
    return f"stopped at {at:.1f} s"


def _phase_plot_text(record, summary) -> tuple[str, str]:
    """The phase plot's title (the gait and when it locked) and caption."""
    ref = record.limbs[0]
    if summary is None:
        title = f"{record.design}, {record.mode} K: {stopped(record)}, no gait judged"
    else:
        name = controller.gait_name(summary.groups, summary.relative_phases,
                                    record.settings.gait_tolerance, record.ring)
        title = (f"{record.design}, {record.mode} K: {name + ' ' if name else ''}{summary.gait}"
                 + (f", locked after {summary.convergence_time:.1f} s"
                    if summary.convergence_time is not None else ", never locked"))
    caption = (f"Each line is a limb's phase minus {ref}'s, in degrees, unwrapped: followed "
               "continuously through the walk instead of folded into ±180° (where an antiphase pair "
               "would jump between the two ends), then shifted by whole cycles so that it ends at "
               "the phase the summary gives (0-360°, a phase just below 360° near 0). A flat line is "
               f"a locked phase relation: at 0° the limb moves with {ref}, at 180° half a cycle "
               "apart; a line that keeps rising or falling drifts. Lines that lie on one another "
               "are drawn thinner and dashed; the labels at the right name the limbs at each end "
               "value. Dashed vertical: the convergence time, from which every pairwise difference "
               "stays within the tolerance of its final value (shaded: measured from there on). "
               f"Top right: the last cycle's phases on a clock, 0° at the top, counter-clockwise "
               "(the radius only keeps the limbs apart). Bottom right: where each limb is, in the "
               "lines' colours.")
    return title, caption


def _stance_bars(ax, t, N, labels, threshold, a, b, title, event=None, colours=None, order=None) -> None:
    """Stance (foot loaded) of each limb as bars from ``a`` to ``b`` (s), one row per limb in
    ``order`` (top first), coloured by ``colours`` (label -> colour; black without)."""
    w = (t >= a) & (t <= b)
    stance = controller.stance_mask(N[w], threshold)
    rows = list(order or labels)[::-1]
    for row, label in enumerate(rows):
        i = labels.index(label)
        ax.fill_between(t[w], row - 0.4, row + 0.4, where=stance[:, i],
                        color=(colours or {}).get(label, "k"), step="mid", lw=0)
    if event is not None:
        ax.axvline(event, color="C3", lw=1.5)
    ax.set_xlim(a, b)
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.set_xlabel("time (s)")
    ax.set_yticks(range(len(rows)), rows)
    ax.set_title(title, fontsize=9, y=1.0)


def gait_diagram(record, summary, path: Path, span: float = 8.0, feet=None) -> Path:
    """Stance (loaded foot) as bars coloured by the gait's groups, at the start and at the end
    of the walk (Fig. 7/8), with each limb's duty factor and place on the body."""
    return save(_draw_gait_diagram(record, summary, span, feet), path)


def _draw_gait_diagram(record, summary, span: float = 8.0, feet=None) -> Drawn:
    t, N = record.times, record.normal_forces
    threshold = stance_threshold(N)
    labels = list(record.limbs)
    order = sorted(labels, key=label_order)
    where = locations(labels, feet)
    if summary is None:  # stopped early: no gait to colour by, the duty factors of the whole record
        colours = limb_colours(labels)
        end = f"the last {min(span, t[-1] - t[0]):.0f} s, until it {stopped(record)}"
        duty_of = dict(zip(labels, controller.duty_factors(N, threshold)))
    else:
        colours = group_colours(summary.groups, labels)
        name = controller.gait_name(summary.groups, summary.relative_phases,
                                    record.settings.gait_tolerance, record.ring)
        end = f"end: {name + ' ' if name else ''}{summary.gait}"
        duty_of = summary.duty_factors
    windows = [((t[0], min(t[-1], t[0] + span)), "start of the walk"),
               ((max(t[0], t[-1] - span), t[-1]), end)]
    fig = figure(11.5, 0.38 * len(labels) + 1.6)
    axes = [fig.add_axes((k / 3, 0.1, 0.3, 0.8)) for k in range(3)]
    for ax, ((a, b), title) in zip(axes[:2], windows):
        _stance_bars(ax, t, N, labels, threshold, a, b, title, colours=colours, order=order)
    names = [f"{l} {where[l]}".strip() for l in order[::-1]]
    axes[0].set_yticks(range(len(order)), names, fontsize=7.5)
    duty = [f"{100 * duty_of.get(l, math.nan):.0f} %" for l in order[::-1]]
    axes[1].set_yticks(range(len(order)), duty, fontsize=7.5)
    axes[1].yaxis.tick_right()
    axes[1].set_ylabel("duty factor", fontsize=7.5)
    axes[1].yaxis.set_label_position("right")
    limb_map(axes[2], labels, feet, colours=colours,
             title="groups on the body" if summary is not None else "which limb is where")
    # start and end 1 : 1, the body 0.42, the duty factors between end and body
    width, height = fig.get_size_inches()
    left, bottom, top = EDGE + TICKS + text_size(names, 7.5)[0], EDGE + xlabel_space(), height - EDGE
    duty_space = TICKS + text_size(duty, 7.5)[0] + LABEL_PAD + text_size(["duty factor"], 7.5)[1]
    gap, map_gap = 0.4, 0.3
    panel = (width - EDGE - left - gap - duty_space - map_gap) / 2.42
    for k, ax in enumerate(axes[:2]):
        ax.set_position(rect(fig, left + k * (panel + gap), bottom, panel, top - title_space(9) - bottom))
    axes[2].set_position(rect(fig, width - EDGE - 0.42 * panel, bottom, 0.42 * panel,
                              top - title_space(7) - bottom))
    title = f"{record.design}: gait diagram, {record.mode} K" + (
        f", {stopped(record)}" if summary is None else "")
    grouped = ("Bars of one colour belong to one gait group, limbs in phase (the colours on the body "
               "at the right)." if summary is not None else
               f"The walk {stopped(record)} ({record.failure}), so no gait was judged: one colour a "
               "limb (the body at the right).")
    caption = (f"Each row is a limb; a bar where its foot is loaded (stance: its load cell's normal "
               f"force above {threshold:.2g} N, 5 % of an equal share of the weight), a gap where it "
               f"is in the air (swing). {grouped} Left: the first seconds, from the initial "
               "phases; middle: the last. Duty factor, at the right: the fraction of the time each "
               "foot is in stance, "
               + ("from convergence on" if summary is not None else "over the whole record")
               + " (above 50 %: more feet on the ground than in the air, on average).")
    return finish(fig, title, caption)


@dataclass(frozen=True, eq=False)
class Course:
    """What a walk was commanded to do, in the world (x, y as the body's path has them):
    ``label`` says it ("heading 90 deg", "turn left", "4 waypoints"); ``waypoints`` ((n, 2) m,
    in the order walked to) for a path, ``heading`` (rad, counter-clockwise from world +x) for a
    direction of travel, neither for a turn in place; ``along`` the speed along the commanded
    heading (m/s) when it was measured."""

    label: str
    waypoints: np.ndarray | None = None
    heading: float | None = None
    along: float | None = None

    def __post_init__(self) -> None:
        if self.waypoints is not None:
            points = np.asarray(self.waypoints, dtype=float)
            if points.ndim != 2 or points.shape[1] != 2 or len(points) == 0:
                raise ValueError(f"course '{self.label}': waypoints must be (n, 2) world x, y in m, "
                                 f"n >= 1, not of shape {points.shape}")
            object.__setattr__(self, "waypoints", points)
        if self.waypoints is not None and self.heading is not None:
            raise ValueError(f"course '{self.label}': give waypoints or a heading, not both")


WAYPOINT_TOLERANCE = 0.08  # m: a waypoint counts as reached this near (modkit.sim.steering.Navigator)
MIN_RAY = 0.2  # m: the shortest commanded heading drawn


def commanded_line(course: Course, start, xy: np.ndarray) -> np.ndarray | None:
    """The commanded path as a polyline ((k, 2) world x, y, m) from ``start``: through the
    waypoints in order, or along the heading as far as the walked path ``xy`` ((T, 2)) reaches
    from the start (at least :data:`MIN_RAY`); None for a turn in place."""
    origin = np.asarray(start, dtype=float)[:2]
    if course.waypoints is not None:
        return np.vstack([origin, course.waypoints])
    if course.heading is None:
        return None
    reach = max(MIN_RAY, float(np.max(np.hypot(*(np.asarray(xy)[:, :2] - origin).T), initial=0.0)))
    aim = np.array([math.cos(course.heading), math.sin(course.heading)])
    return np.vstack([origin, origin + reach * aim])


def path_plot(record, summary, path: Path, course: Course | None = None) -> Path:
    """The body's path on the ground (x, y in m, ground truth), titled with its forward speed and
    radius of curvature; with a ``course``, the commanded path over it (the waypoints or the
    heading) and the speed along the command."""
    return save(_draw_path_plot(record, summary, course), path)


def _draw_commanded(ax, course: Course, xy: np.ndarray) -> None:
    """The commanded path of ``course`` into ``ax``: a dashed grey line from the start, and the
    numbered waypoints, each ringed by the distance at which it counts as reached."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    line = commanded_line(course, xy[0], xy)
    if line is None:
        return
    if course.waypoints is None:
        ax.plot(line[:, 0], line[:, 1], ls="--", lw=1.3, color="0.45", zorder=1.5,
                label=f"commanded heading, {math.degrees(course.heading or 0.0) % 360:.0f}° from x")
        return
    ax.plot(line[:, 0], line[:, 1], ls="--", lw=1.3, color="0.45", zorder=1.5, label="commanded path")
    points = course.waypoints
    ax.add_collection(PatchCollection([Circle(tuple(p), WAYPOINT_TOLERANCE) for p in points],
                                      facecolors="0.5", edgecolors="0.35", alpha=0.12, linewidths=0.8,
                                      zorder=1.4, gid="waypoint tolerance"), autolim=False)
    for p in points:  # the rings' extents into the data limits (a collection of patches adds none)
        ax.update_datalim([p - WAYPOINT_TOLERANCE, p + WAYPOINT_TOLERANCE])
    ax.scatter(points[:, 0], points[:, 1], s=110, c="white", edgecolors="0.35", linewidths=1.0, zorder=3.5,
               label=f"waypoint, reached within its {100 * WAYPOINT_TOLERANCE:.0f} cm ring")
    cell_labels(ax, [str(k + 1) for k in range(len(points))], points, ["0.15"] * len(points), 6.5,
                weight="bold", zorder=3.6)


def _draw_path_plot(record, summary, course: Course | None = None) -> Drawn:
    fig = figure(5.5, 5)
    ax = fig.add_axes((0.15, 0.2, 0.8, 0.75))
    xy = record.body[:, :2]
    if summary is None:  # stopped early: nothing was measured
        ax.plot(xy[:, 0], xy[:, 1], lw=1.2, color="C0", label="body centre")
    else:
        measured = record.times >= summary.measured_from
        before = record.times <= summary.measured_from
        ax.plot(xy[before, 0], xy[before, 1], lw=1.2, color="0.55", ls=":",
                label=f"before {summary.measured_from:.1f} s (not measured)")
        ax.plot(xy[measured, 0], xy[measured, 1], lw=2.0, color="C0",
                label=f"measured, from {summary.measured_from:.1f} s")
    ax.plot(*xy[0], "o", color="#1a9641", label="start")
    ax.plot(*xy[-1], "s", color="#d7191c", label=stopped(record) or "end")
    if course is not None:
        _draw_commanded(ax, course, xy)
    ax.set_aspect("equal", "datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(color="0.92", lw=0.6)
    # the path over the legend; its y ticks as they are once the limits hold the aspect
    width, height = fig.get_size_inches()
    below = xlabel_space() + 0.05
    entries = len(ax.get_legend_handles_labels()[1])
    bottom = EDGE + legend_height(math.ceil(entries / 2), 7) + below
    top = height - EDGE - 0.5 * text_size(["0"], 10)[1]  # the top tick label reaches above the axes
    ax.set_position(rect(fig, 0.8, bottom, width - 0.8 - EDGE, top - bottom))  # a first guess
    ax.apply_aspect()
    left = EDGE + ylabel_space(ax)
    ax.set_position(rect(fig, left, bottom, width - EDGE - xtick_overhang(ax) - left, top - bottom))
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -below / (top - bottom)), ncol=2,
              frameon=False)
    if summary is None:
        title = f"{record.design}: body path until it {stopped(record)}"
        caption = (f"The body's centre seen from above (ground truth the controller never sees), the "
                   f"robot starting at the green dot; the walk {stopped(record)} ({record.failure}) "
                   "at the red square, so no speed or curvature was measured.")
        return finish(fig, title, caption)
    r = summary.radius_of_curvature
    radius = "a straight line" if math.isinf(r) else f"a radius of curvature of {r:.3g} m"
    curvature = "straight" if math.isinf(r) else f"radius {r:.3g} m"
    if course is None:
        title = f"{record.design}: body path, {summary.speed * 100:.1f} cm/s forward, {curvature}"
        caption = (f"The body's centre seen from above (ground truth the controller never sees), the "
                   f"robot starting at the green dot. Speed is measured along the body's forward axis as "
                   f"it turns, over the solid part (from convergence on; dotted grey before it); the "
                   f"path there, averaged over each stride, fits {radius} (a straight walk gives "
                   "hundreds of metres, a tight circle a few).")
        return finish(fig, title, caption)
    titles, caption = _commanded_text(record, summary, course, radius, curvature)
    fits = [t for t in titles if text_size([t], TITLE_SIZE)[0] <= 0.98 * width]
    return finish(fig, fits[0] if fits else titles[-1], caption)


def _commanded_text(record, summary, course: Course, radius: str, curvature: str
                    ) -> tuple[list[str], str]:
    """The titles (the longest first, to choose one that fits) and the caption of the path of a
    walk commanded by ``course``."""
    v = course.along if course.along is not None else summary.speed
    speeds = ([f"{v * 100:.1f} cm/s along the command", f"{v * 100:.1f} cm/s along it"]
              if course.along is not None else [f"{v * 100:.1f} cm/s forward"])
    seen = ("The body's centre seen from above (ground truth the controller never sees), the robot "
            "starting at the green dot. ")
    how = ("Speed along the command: the body's mean velocity over the solid part (from convergence "
           "on; dotted grey before it) projected on the commanded direction. "
           if course.along is not None else
           "Speed is measured along the body's forward axis as it turns, over the solid part (from "
           "convergence on; dotted grey before it). ")
    if course.waypoints is not None:
        n = len(course.waypoints)
        points = f"{n} waypoint{'s' if n != 1 else ''}"
        titles = [f"{record.design}: body path, {points}, {speed}" for speed in speeds]
        told = (f"Commanded: {course.label}. Dashed grey: the commanded path, from the start through "
                "the waypoints in the order given (numbered); the shaded ring round each, "
                f"{100 * WAYPOINT_TOLERANCE:.0f} cm, is how near the body's centre must come for the "
                "waypoint to count as reached, when the walk heads for the next, ending at the last. "
                "Between waypoints the controller walks straight at the next where the limbs push "
                "that way, and turns towards it in place where they do not. ")
        return titles, seen + told + how
    titles = [f"{record.design}: body path, {course.label}, {speed}{tail}" for tail in (f", {curvature}", "")
              for speed in speeds]
    if course.heading is not None:
        told = (f"Commanded: {course.label}. Dashed grey: the commanded direction of travel, "
                f"{math.degrees(course.heading) % 360:.0f}° counter-clockwise from the world's x axis (the "
                "heading given from the design's forward axis, turned by where the robot faced at "
                "the start), drawn from the start as far as the path reaches; a walk that follows "
                "it stays on the line. ")
    else:
        told = (f"Commanded: {course.label}, in place: no path is commanded, so none is drawn; a good "
                "turn stays near the start and circles tightly. ")
    fit = (f"The path over the solid part, averaged over each stride, fits {radius} (a straight walk "
           "gives hundreds of metres, a tight circle a few).")
    return titles, seen + told + how + fit


def forces_plot(record, path: Path, feet=None) -> Path:
    """Each limb's load-cell normal force (N) over the last 6 s of the walk, one row per limb."""
    return save(_draw_forces_plot(record, feet), path)


def _draw_forces_plot(record, feet=None) -> Drawn:
    labels = list(record.limbs)
    order = sorted(labels, key=label_order)
    where = locations(labels, feet)
    colours = limb_colours(labels)
    threshold = stance_threshold(record.normal_forces)
    w = record.times >= record.times[-1] - 6.0
    top = float(np.max(record.normal_forces[w])) if w.any() else 1.0
    fig = figure(8, 0.75 * len(order) + 1.2)
    axes = fig.subplots(len(order), 1, sharex=True, squeeze=False)
    for ax, label in zip(axes[:, 0], order):
        i = labels.index(label)
        ax.plot(record.times[w], record.normal_forces[w, i], lw=1, color=colours[label])
        ax.axhline(threshold, color="0.4", lw=0.7, ls=":")
        ax.set_ylim(-0.05 * top, 1.1 * top)
        ax.set_ylabel(f"{label}\n{where[label]}".strip(), fontsize=7, rotation=0, ha="right", va="center")
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("time (s)")
    # one row a limb, 0.2 in apart; the limbs' names, unturned, left of their tick labels
    width, height = fig.get_size_inches()
    low, high, gap = EDGE + xlabel_space(7), height - EDGE, 0.2  # in
    row = (high - low - gap * (len(order) - 1)) / len(order)
    for k, ax in enumerate(axes[:, 0]):  # the rows' heights set their y ticks
        ax.set_position(rect(fig, 1.0, high - row - k * (row + gap), width - 1.0 - EDGE, row))
    left = EDGE + max(TICKS + ytick_width(ax, 7) + LABEL_PAD + text_size([ax.get_ylabel()], 7)[0]
                      for ax in axes[:, 0])
    right = width - EDGE - xtick_overhang(axes[-1, 0], 7)
    for k, ax in enumerate(axes[:, 0]):
        ax.set_position(rect(fig, left, high - row - k * (row + gap), right - left, row))
    title = f"{record.design}: each foot's load (normal force, N), the last 6 s"
    caption = (f"One row per limb, all on the same scale (0 to {1.1 * top:.2g} N). The normal force "
               "N is the force along the load cell's up axis (tared in the air at the neutral pose): "
               "a foot carrying weight reads several newtons, a foot in the air about 0; dotted, the "
               f"stance threshold ({threshold:.2g} N) of the gait diagram. Short spikes are feet "
               "touching down.")
    return finish(fig, title, caption)


# A walk's figures, (name, figure(record, summary, path, feet, course) -> path): each drawn on its
# own, so that a drawing process can draw them on several cores (modkit.report.jobs)
WALK_FIGURES: tuple[tuple[str, Any], ...] = (
    ("phases", lambda record, summary, path, feet, course: phase_plot(record, summary, path, feet)),
    ("gait_diagram", lambda record, summary, path, feet, course: gait_diagram(record, summary, path,
                                                                               feet=feet)),
    ("path", lambda record, summary, path, feet, course: path_plot(record, summary, path, course)),
    ("forces", lambda record, summary, path, feet, course: forces_plot(record, path, feet)),
)


@collection_paused()
def walk_figures(record, summary, folder, prefix: str = "walk", feet=None,
                 course: Course | None = None) -> list[Path]:
    """The walk's figures (:data:`WALK_FIGURES`) into ``folder`` (a
    :class:`modkit.io.outputs.OutputFolder`; the garbage collector paused meanwhile:
    :func:`modkit.report.drawing.collection_paused`), as ``<prefix>_<name>.png``; ``feet``
    (:func:`modkit.report.figures.foot_layout`) places the limbs in the top views; a ``course``
    (:class:`Course`) is drawn on the path as what the walk was commanded to do."""
    return [figure(record, summary, folder.path_for(f"{prefix}_{name}.png"), feet, course)
            for name, figure in WALK_FIGURES]


def experiment_figure(outcome, path: Path, span: float = 8.0) -> Path:
    """Gait diagram of one experiment case around its first event (Fig. 9e2), or its end."""
    t, N = outcome.times, outcome.normal_forces
    at = first_event_time(outcome.case.events)
    a, b = ((max(t[0], at - span), min(t[-1], at + 2 * span)) if at is not None
            else (max(t[0], t[-1] - span), t[-1]))
    threshold = stance_threshold(N)
    labels = list(outcome.limbs)
    fig = figure(9, 0.35 * len(labels) + 1.2)
    ax = fig.add_subplot()
    after = outcome.result.after.gait if outcome.result.after else "?"
    _stance_bars(ax, t, N, labels, threshold, a, b, f"{outcome.case.name}: after the event, {after}", at,
                 order=sorted(labels, key=label_order))
    width, height = fig.get_size_inches()
    left, bottom = EDGE + TICKS + ytick_width(ax), EDGE + xlabel_space()
    top, right = height - EDGE - title_space(9), width - EDGE - xtick_overhang(ax)
    ax.set_position(rect(fig, left, bottom, right - left, top - bottom))
    caption = (f"Black: the foot loaded (normal force above {threshold:.2g} N); white: in the air. "
               + ("Red line: the event." if at is not None else "The last seconds of the walk."))
    return save(finish(fig, f"{outcome.case.name}: gait diagram", caption), path)
