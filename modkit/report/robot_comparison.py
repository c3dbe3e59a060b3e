"""What modkit learns beside what the paper's robots learned: two matrices in the paper's layout,
on one colour scale, with what agrees said in the title (:mod:`modkit.runs.robot_learning`
computes both and the agreement; this module only draws)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from modkit.report.drawing import (
    BAR_PAD,
    BAR_WIDTH,
    EDGE,
    TICKS,
    Drawn,
    colorbar,
    figure,
    finish,
    heatmap,
    place_heatmap,
    rect,
    save,
    text_size,
    title_space,
)


def side_by_side(ours: np.ndarray, robot: np.ndarray, rows: Sequence[str], cols: Sequence[str],
                 path: Path, title: str, caption: str, bar_label: str, signed: bool = True) -> Path:
    """``ours`` beside ``robot`` (the same shape, rows and columns) on one colour scale, to the
    larger magnitude of the two: blue to red about 0 when ``signed``, else white to red from 0;
    written to ``path``."""
    return save(_draw_side_by_side(ours, robot, rows, cols, title, caption, bar_label, signed), path)


def _draw_side_by_side(ours, robot, rows, cols, title: str, caption: str, bar_label: str,
                       signed: bool = True) -> Drawn:
    ours, robot = np.asarray(ours, dtype=float), np.asarray(robot, dtype=float)
    vmax = float(max(np.abs(ours).max(), np.abs(robot).max(), 1.0))
    box_w, box_h = 0.34 * len(cols) + 0.4, 0.26 * len(rows) + 0.4
    names, col_names = TICKS + text_size(rows, 7)[0], TICKS + text_size(cols, 7)[0]
    bar_room = 0.9  # in: the colour bar, its ticks and label
    width = 2 * EDGE + 2 * (names + box_w) + 0.3 + bar_room
    height = 2 * EDGE + col_names + box_h + title_space(9)
    fig = figure(width, height)
    left_ax, right_ax = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    cmap = "RdBu_r" if signed else "Reds"
    heatmap(left_ax, ours, rows, cols, "learned in modkit", vmax=vmax, cmap=cmap)
    bar = colorbar(heatmap(right_ax, robot, rows, cols, "learned by the real robot (the paper)", vmax=vmax,
                           cmap=cmap), bar_label)
    bottom, top = EDGE + col_names, height - EDGE - title_space(9)
    left_ax.set_position(rect(fig, EDGE + names, bottom, box_w, top - bottom))
    x = EDGE + names + box_w + 0.3 + names
    place_heatmap(right_ax, bar, x, bottom, x + box_w / (1 - BAR_WIDTH - BAR_PAD), top)
    return finish(fig, title, caption)
