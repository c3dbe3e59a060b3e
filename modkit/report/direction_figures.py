"""The directions figure: for each commanded direction (a heading, or a turn in place), how far
and which way each limb's swing servo swings, drawn on a top view of the feet, beside the one
Tegotae matrix K (eq. 8) that every direction shares; laid out in inches and drawn once, as it is
saved, with the drawing kit :mod:`modkit.report.drawing`.

The shares are those of :mod:`controller.steering`: the smallest signed shares e of eq. (4)'s
amplitude whose pushes, each limb's learned push direction u_i and its lever (p_i x u_i)_z about
the body's centre, add up to the commanded motion of the body (along a heading theta and nothing
across it or round, or a turn in place), scaled so that the largest is 1.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modkit.controller.errors import ControllerError
from modkit.controller.steering import LimbPushes
from modkit.report.drawing import (
    BAR_PAD,
    BAR_WIDTH,
    EDGE,
    LABEL_PAD,
    TICKS,
    Drawn,
    cell_labels,
    collection_paused,
    colorbar,
    figure,
    finish,
    heatmap,
    limb_colours,
    place_heatmap,
    readable_text_colour,
    rect,
    save,
    text_size,
    title_space,
)
from modkit.report.figures import limb_layout

TURN_NAMES = {1: "left", -1: "right"}
PANEL_WIDTH = 2.45  # in: one direction's top view
PANEL_TITLE = 8.0  # pt
COMMANDED = "#e6ab02"  # the frame of the commanded direction's panel


@dataclass(frozen=True, eq=False)
class DirectionPanel:
    """One commanded direction: its ``title`` ("heading 90 deg", "turn left"), the swing servos'
    signed ``shares`` of eq. (4)'s amplitude (n_limbs,) in limb order, in [-1, 1]; ``aim`` the
    heading (rad from the forward axis, counter-clockwise seen from above; None for a turn) and
    ``turn`` +1 for a turn to the left in place, -1 to the right, 0 for a heading."""

    title: str
    shares: np.ndarray
    aim: float | None = None
    turn: int = 0

    def __post_init__(self) -> None:
        shares = np.asarray(self.shares, dtype=float).reshape(-1)
        if not np.all(np.abs(shares) <= 1.0 + 1e-9):
            raise ValueError(f"direction '{self.title}': shares must lie in [-1, 1], not {shares.tolist()}")
        object.__setattr__(self, "shares", shares)
        if self.turn not in (-1, 0, 1):
            raise ValueError(f"direction '{self.title}': turn must be +1 (left), -1 (right) or 0 (a "
                             f"heading), not {self.turn!r}")
        if (self.aim is None) == (self.turn == 0):
            raise ValueError(f"direction '{self.title}': give a heading (aim) or a turn (+1, -1), "
                             "one of the two")


@dataclass(frozen=True, eq=False)
class Directions:
    """What the directions figure shows of a ``design``: its limbs (``labels``, limb order), their
    feet (label -> (forward, left) m, :func:`modkit.report.figures.foot_layout`), each limb's push
    ``force`` ((n_limbs, 2), (forward, left), N per rad of its swing servo), the names of its
    ``swing`` and ``lift`` servos, the Tegotae matrix ``K`` ((n, n), rows and columns in limb
    order) and ``sigma`` that every direction shares, a panel per direction, and the title of the
    one the walk was ``commanded`` to (highlighted), if any."""

    design: str
    labels: tuple[str, ...]
    feet: dict[str, tuple[float, float]]
    force: np.ndarray
    swing: tuple[str, ...]
    lift: tuple[str, ...]
    K: np.ndarray
    sigma: float
    panels: tuple[DirectionPanel, ...]
    commanded: str | None = None
    cells: tuple[str, ...] = ()  # K's columns, where they are not one load cell per limb (labels)

    def __post_init__(self) -> None:
        n = len(self.labels)
        force = np.asarray(self.force, dtype=float)
        K = np.asarray(self.K, dtype=float)
        problems = []
        if force.shape != (n, 2):
            problems.append(f"force is of shape {force.shape}, not ({n}, 2): (forward, left) per limb")
        cells = tuple(self.cells) or self.labels
        if K.shape != (n, len(cells)):
            problems.append(f"K is of shape {K.shape}, not ({n}, {len(cells)}): limbs x load cells")
        for name, servos in (("swing", self.swing), ("lift", self.lift)):
            if len(servos) != n:
                problems.append(f"{name} names {len(servos)} servos, not one per limb ({n})")
        problems += [f"panel '{p.title}' has {len(p.shares)} shares, not one per limb ({n})"
                     for p in self.panels if len(p.shares) != n]
        titles = [p.title for p in self.panels]
        if self.commanded is not None and self.commanded not in titles:
            problems.append(f"commanded '{self.commanded}' is no panel's title; they are: "
                            f"{', '.join(titles)}")
        if not self.panels:
            problems.append("there is no panel: give at least one direction")
        if problems:
            raise ValueError(f"directions of {self.design}: " + "; ".join(problems))
        object.__setattr__(self, "labels", tuple(self.labels))
        object.__setattr__(self, "force", force)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "swing", tuple(self.swing))
        object.__setattr__(self, "lift", tuple(self.lift))
        object.__setattr__(self, "panels", tuple(self.panels))


def direction_panels(pushes: LimbPushes, headings: Sequence[float] = (0.0, 90.0, 180.0, 270.0),
                     turns: Sequence[int] = (1, -1)) -> tuple[DirectionPanel, ...]:
    """A panel for each of ``headings`` (degrees from the forward axis, counter-clockwise seen from
    above) and ``turns`` (+1 left, -1 right), with the shares ``pushes`` gives them
    (:meth:`LimbPushes.heading_drive`, :meth:`LimbPushes.turning_drive`); a direction no limb
    pushes has no panel."""
    panels = []
    for h in headings:
        try:
            panels.append(DirectionPanel(f"heading {h:g} deg", pushes.heading_drive(math.radians(h)),
                                         aim=math.radians(h)))
        except ControllerError:
            continue
    for t in turns:
        try:
            panels.append(DirectionPanel(f"turn {TURN_NAMES[t]}", pushes.turning_drive(t), turn=t))
        except ControllerError:
            continue
    return tuple(panels)


def push_arrows(feet: np.ndarray, force: np.ndarray, shares: np.ndarray, length: float, clear: float = 0.0
                ) -> tuple[np.ndarray, np.ndarray]:
    """Where each limb's arrow starts and ends ((n, 2) each, in the top view's (forward, left)):
    ``clear`` from its foot ``feet[i]`` (off the foot's disc), along the way the limb pushes the
    body as it swings with its share, sign(e_i) f_i / |f_i|, and ``length`` |e_i| long (a limb
    without a push, or without a share, has none: it ends where it starts)."""
    at = np.asarray(feet, dtype=float)
    f = np.asarray(force, dtype=float)
    e = np.asarray(shares, dtype=float)
    size = np.linalg.norm(f, axis=1)
    unit = np.sign(e)[:, None] * np.divide(f, size[:, None], out=np.zeros_like(f), where=size[:, None] > 0)
    start = at + clear * unit
    return start, start + (np.abs(e) * length)[:, None] * unit


def full_share_length(xy: np.ndarray) -> float:
    """How long (in the top view's units) the arrow of a full share is: 0.9 of the median
    distance from a foot to its nearest neighbour, so that neighbours' arrows seldom meet,
    within 0.2 to 0.4 of the feet's largest extent."""
    at = np.asarray(xy, dtype=float)
    span = float(np.max(np.ptp(at, axis=0))) if len(at) > 1 else 0.0
    span = span or 1.0
    if len(at) < 2:
        return 0.4 * span
    gaps = np.linalg.norm(at[:, None] - at[None], axis=2) + np.diag(np.full(len(at), np.inf))
    return float(np.clip(0.9 * np.median(gaps.min(axis=1)), 0.2 * span, 0.4 * span))


def _turn_arc(centre: np.ndarray, radius: float, turn: int, points: int = 60) -> np.ndarray:
    """Points (k, 2) of a circular arc of 300 degrees round ``centre``, centred on the forward
    axis and run counter-clockwise for a turn to the left (``turn`` +1), clockwise to the right."""
    a = np.radians(np.linspace(-150.0, 150.0, points)) * turn
    return np.asarray(centre) + radius * np.column_stack([np.cos(a), np.sin(a)])


def _overlap(a, b) -> bool:
    """Whether the boxes ``a`` and ``b`` ((x0, y0, x1, y1)) overlap."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _least_crowded(candidates: Sequence, obstacles: Sequence, bounds) -> int:
    """The index of the first of ``candidates`` (boxes) that overlaps fewest ``obstacles``
    (boxes) and lies within ``bounds`` (a box; one outside counts as ten overlaps)."""
    def crowding(box) -> int:
        inside = bounds[0] <= box[0] and box[2] <= bounds[2] and bounds[1] <= box[1] and box[3] <= bounds[3]
        return sum(_overlap(box, o) for o in obstacles) + (0 if inside else 10)

    scores = [crowding(box) for box in candidates]
    return scores.index(min(scores))


@collection_paused()
def directions_figure(directions: Directions, path: Path) -> Path:
    """The directions figure of ``directions`` saved to ``path``: a top view per direction with
    each limb's swing share as an arrow from its foot, and the shared K (eq. 8); the garbage
    collector paused meanwhile (:func:`modkit.report.drawing.collection_paused`)."""
    return save(_draw_directions(directions), path)


DISC = 190.0  # pt^2: a foot's disc (scatter's size)
SHARE_SIZE = 6.5  # pt: the shares' numbers


def _turned(u: np.ndarray, degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return np.array([c * u[0] - s * u[1], s * u[0] + c * u[1]])


def _draw_shares(ax, shares: np.ndarray, feet: np.ndarray, starts: np.ndarray, ends: np.ndarray,
                 blocked: list) -> None:
    """Each share's number beside its arrow (past its tip, else beside it, else behind the
    foot), where it overlaps fewest discs, arrows and numbers already placed (``blocked``, boxes
    in inches, which it joins)."""
    fig = ax.figure
    to_in = lambda points: ax.transData.transform(np.atleast_2d(points)) / fig.dpi
    box = ax.get_position().transformed(fig.transFigure)
    bounds = (box.x0 / fig.dpi, box.y0 / fig.dpi, box.x1 / fig.dpi, box.y1 / fig.dpi)
    disc = 0.5 * math.sqrt(DISC) / 72 + 2 / 72  # in: a disc's radius and a gap
    for share, foot, start, end in zip(shares, to_in(feet), to_in(starts), to_in(ends)):
        text = f"{share:+.2f}"
        w, h = text_size([text], SHARE_SIZE)
        step = end - start
        length = float(np.hypot(*step))
        if length > 0.01:
            u = step / length
            around = [(end, _turned(u, a), 3 / 72) for a in (0, 45, -45, 90, -90)]
            around += [(foot, _turned(-u, a), disc) for a in (0, 45, -45, 90, -90)]
        else:  # no arrow to speak of: round the disc, from below
            around = [(foot, _turned(np.array([0.0, -1.0]), a), disc) for a in range(0, 360, 45)]
        centres = [a + u * (reach + 0.5 * (abs(u[0]) * w + abs(u[1]) * h)) for a, u, reach in around]
        candidates = [(c[0] - w / 2, c[1] - h / 2, c[0] + w / 2, c[1] + h / 2) for c in centres]
        k = _least_crowded(candidates, blocked, bounds)
        anchor = around[k][0]
        offset = 72 * (centres[k] - anchor)  # pt
        ax.annotate(text, tuple(ax.transData.inverted().transform(anchor * fig.dpi)), xytext=tuple(offset),
                    textcoords="offset points", ha="center", va="center", fontsize=SHARE_SIZE, color="0.15",
                    zorder=4, annotation_clip=False)
        blocked.append(candidates[k])


def _draw_direction(ax, d: Directions, panel: DirectionPanel, xy: np.ndarray, length: float,
                    colours) -> None:
    """One direction's top view into ``ax`` (placed, its limits set): the commanded direction
    faint at the centre, each foot a disc in its limb's colour, its push arrow (a full share
    ``length`` long) and its share."""
    from matplotlib.colors import to_rgba
    from matplotlib.patches import FancyArrowPatch, Rectangle

    x0, x1 = ax.get_xlim()
    span = float(np.max(np.ptp(xy, axis=0))) or 1.0
    centre = xy.mean(axis=0)
    ax.axis("off")
    # the forward axis through the centre, faint, to the panel's right edge
    ax.add_patch(FancyArrowPatch((x0, centre[1]), (x1, centre[1]), arrowstyle="-|>", mutation_scale=7,
                                 color="0.8", lw=0.7, zorder=0.5, shrinkA=0, shrinkB=0))
    ax.annotate("front", (x1, centre[1]), xytext=(0, 1.5), textcoords="offset points", ha="right",
                va="bottom", fontsize=6, color="0.55")
    fig = ax.figure
    front_w, front_h = text_size(["front"], 6)
    right, axis_y = ax.transData.transform((x1, centre[1])) / fig.dpi
    blocked = [(right - front_w, axis_y, right, axis_y + front_h + 2 / 72)]
    big: dict[str, Any] = dict(color="0.8", zorder=1, shrinkA=0, shrinkB=0)
    if panel.aim is not None:
        tip = centre + 0.3 * span * np.array([math.cos(panel.aim), math.sin(panel.aim)])
        ax.add_patch(FancyArrowPatch(tuple(centre), tuple(tip), arrowstyle="simple,head_length=0.9,"
                                     "head_width=1.2,tail_width=0.45", mutation_scale=22, lw=0, gid="aim",
                                     **big))
    else:  # the arc, and its head on its last few degrees
        arc = _turn_arc(centre, 0.15 * span, panel.turn)
        ax.plot(arc[:-3, 0], arc[:-3, 1], lw=4.0, color="0.8", zorder=1, solid_capstyle="butt", gid="turn")
        ax.add_patch(FancyArrowPatch(tuple(arc[-8]), tuple(arc[-1]), arrowstyle="-|>,head_length=0.7,"
                                     "head_width=0.5", mutation_scale=18, lw=0, gid="turn head", **big))
    disc = 0.5 * math.sqrt(DISC) / 72  # in
    per_inch = float(np.diff(ax.get_xlim())[0]) / (ax.get_position().width * fig.get_size_inches()[0])
    starts, ends = push_arrows(xy, d.force, panel.shares, length, clear=disc * per_inch)
    fill = [colours[label] for label in d.labels]
    for start, end, colour in zip(starts, ends, fill):
        if float(np.hypot(*(end - start))) > 1e-12:
            ax.add_patch(FancyArrowPatch(tuple(start), tuple(end), arrowstyle="-|>", mutation_scale=10,
                                         color=colour, lw=1.8, zorder=2, shrinkA=0, shrinkB=0, gid="push"))
    for foot in ax.transData.transform(xy) / fig.dpi:
        blocked.append((foot[0] - disc, foot[1] - disc, foot[0] + disc, foot[1] + disc))
    for start, end in zip(ax.transData.transform(starts) / fig.dpi, ax.transData.transform(ends) / fig.dpi):
        for t in np.linspace(0.0, 1.0, 9):  # the arrows, as a row of small boxes
            p = start + t * (end - start)
            blocked.append((p[0] - 0.02, p[1] - 0.02, p[0] + 0.02, p[1] + 0.02))
    _draw_shares(ax, panel.shares, xy, starts, ends, blocked)
    ax.scatter(xy[:, 0], xy[:, 1], s=DISC, c=fill, zorder=3, linewidths=0)
    cell_labels(ax, list(d.labels), xy, [readable_text_colour(to_rgba(c)) for c in fill], 6.0,
                weight="bold", zorder=3.5)
    commanded = panel.title == d.commanded
    if commanded:
        ax.add_patch(Rectangle((0.0, 0.0), 1.0, 1.0, transform=ax.transAxes, fc="#fdf5dc", ec=COMMANDED,
                               lw=1.6, zorder=0, clip_on=False, gid="commanded"))
    ax.set_title(f"{panel.title}: commanded" if commanded else panel.title, fontsize=PANEL_TITLE, y=1.0,
                 fontweight="bold" if commanded else "normal")


def _view(xy: np.ndarray, length: float, width: float
          ) -> tuple[tuple[float, float], tuple[float, float], float]:
    """A top view ``width`` in wide of the feet ``xy`` with their full shares' arrows (``length``)
    round them and a share's number beyond: its x and y limits (one scale on both) and its
    height (in), within 0.55 to 1.3 of its width."""
    room = text_size(["+0.00"], SHARE_SIZE)[0] + 5 / 72  # in: a number past an arrow's tip
    low, high = xy.min(axis=0) - length, xy.max(axis=0) + length
    extent = high - low
    height = float(np.clip(extent[1] / extent[0] * (width - 2 * room) + 2 * room, 0.55 * width, 1.3 * width))
    scale = min((width - 2 * room) / extent[0], (height - 2 * room) / max(extent[1], 1e-12))  # in per m
    centre, half = (low + high) / 2, 0.5 * np.array([width, height]) / scale
    return ((float(centre[0] - half[0]), float(centre[0] + half[0])),
            (float(centre[1] - half[1]), float(centre[1] + half[1])), height)


def _columns(panels: int) -> int:
    """Columns of the grid of direction panels: 3, or 2 for four panels (two rows of two)."""
    if panels <= 3:
        return panels
    return 2 if panels == 4 else 3


def _draw_directions(d: Directions) -> Drawn:
    labels, n = list(d.labels), len(d.labels)
    layout = limb_layout(labels, d.feet or None)
    xy = np.array([layout[label] for label in labels])
    colours = limb_colours(labels)
    length = full_share_length(xy)
    xlim, ylim, panel_h = _view(xy, length, PANEL_WIDTH)
    cols = _columns(len(d.panels))
    rows = math.ceil(len(d.panels) / cols)
    gap, row_gap = 0.15, 0.12  # in
    title_h = title_space(PANEL_TITLE)
    # K at the right: its row names, the matrix about square, its colour bar and the bar's labels
    rows_k = [f"lift {label}" for label in labels]
    cols_k = [f"load\n{label}" for label in (d.cells or labels)]
    side = min(3.2, max(1.7, 0.34 * n + 0.5))
    names_w = TICKS + text_size(rows_k, 7)[0]
    names_h = TICKS + text_size(cols_k, 7)[1]
    bar_labels = TICKS + text_size(["−1.0"], 7)[0] + LABEL_PAD + text_size(["k"], 7)[1]
    block = side / (1 - BAR_WIDTH - BAR_PAD) + bar_labels
    grid_w = cols * PANEL_WIDTH + (cols - 1) * gap
    grid_h = rows * (title_h + panel_h) + (rows - 1) * row_gap
    k_title = title_space(9)
    width = EDGE + grid_w + 0.45 + names_w + block + EDGE
    height = EDGE + max(grid_h, k_title + side + names_h) + EDGE
    fig = figure(width, height)
    top = height - EDGE
    for k, panel in enumerate(d.panels):
        r, c = divmod(k, cols)
        ax = fig.add_axes(rect(fig, EDGE + c * (PANEL_WIDTH + gap),
                               top - (r + 1) * (title_h + panel_h) - r * row_gap, PANEL_WIDTH, panel_h))
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", "datalim")
        ax.apply_aspect()  # the limits hold the aspect already: the view as drawn
        _draw_direction(ax, d, panel, xy, length, colours)
    heat = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    vmax = float(np.max(np.abs(d.K))) or 1.0
    image = heatmap(heat, d.K, rows_k, cols_k, "K, eq. (8): the same for every direction", fmt="{:+.2f}",
                    vmax=vmax, fontsize=7.0 if n <= 6 else 6.0)
    heat.tick_params(axis="x", rotation=0)
    bar = colorbar(image, "k_ij (normalised)" if math.isclose(vmax, 1.0) else "k_ij")
    left_k = EDGE + grid_w + 0.45 + names_w
    place_heatmap(heat, bar, left_k, top - k_title - side, width - EDGE, top - k_title)
    return finish(fig, *_directions_text(d, length / (float(np.max(np.ptp(xy, axis=0))) or 1.0)))


def _directions_text(d: Directions, full: float) -> tuple[str, str]:
    """The directions figure's title and caption (``full``: a full share's arrow over the feet's
    largest extent)."""
    roles = "; ".join(f"{label} swings {s}, lifts {l}" for label, s, l in zip(d.labels, d.swing, d.lift))
    commanded = (f" Framed: the direction the walk was commanded to ({d.commanded})."
                 if d.commanded is not None else "")
    title = f"{d.design}: each limb's swing share for each direction, one K for all (sigma = {d.sigma:.3g})"
    caption = (
        "Each panel is the robot seen from above, forward to the right and left up (as the design "
        "picture), for one commanded direction: faint at the centre, the heading (from the forward "
        "axis, counter-clockwise) or, for a turn in place, its sense of rotation. Each disc is a "
        "foot in its limb's colour; its arrow is the way that limb's swing servo pushes the body "
        "in stance as it swings with its share e_i of eq. (4)'s amplitude (its learned push f_i, "
        "the cell's tangential weights of eq. (6) in the body's frame, reversed where e_i < 0), "
        f"as long as |e_i| ({full:.2g} of the feet's extent for a full share), the number "
        "e_i itself. The shares are the smallest whose pushes add up to the commanded motion of "
        "the body, e = A+ b / max |A+ b|, A the pushes' directions u_i = f_i / |f_i| over their "
        "levers (p_i x u_i)_z about the centre (p_i the foot's place), b = (cos theta, sin "
        "theta, 0) for a heading theta (nothing across it, no turn) and (0, 0, +-1) for a turn "
        "left or right: limbs that push along the command swing most; pushes that would turn the "
        f"body or push it across are balanced.{commanded} Right: "
        "K (eq. 8; row i limb i's lift servo, column j limb j's load "
        "cell), learned once and shared, like the lift servos and their amplitude, by every "
        "direction: only the swing servos' shares change with the command. The servos: "
        f"{roles}.")
    return title, caption
