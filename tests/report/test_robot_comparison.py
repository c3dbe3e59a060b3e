"""Two matrices side by side on one colour scale (modkit/report/robot_comparison.py)."""

from __future__ import annotations

import numpy as np

from modkit.report.robot_comparison import _draw_side_by_side, side_by_side


def test_both_matrices_share_one_scale_and_the_page_says_what_it_shows(tmp_path):
    ours, robot = np.array([[10.0, -40.0], [5.0, 0.0]]), np.array([[100.0, -20.0], [0.0, 60.0]])
    drawn = _draw_side_by_side(ours, robot, ["a", "b"], ["M1", "M2"], "title", "caption", "units")
    left, right = (ax for ax in drawn.figure.axes if ax.get_label() != "<colorbar>")
    assert left.images[0].get_clim() == right.images[0].get_clim() == (-100.0, 100.0)
    labels = next(c for c in left.collections if c.get_gid() == "cell labels")
    assert labels.cell_texts == ("10", "-40", "5", "0")
    assert left.get_position().x1 < right.get_position().x0  # side by side, not overlapping
    assert drawn.title == "title" and drawn.caption == "caption"
    path = side_by_side(ours, robot, ["a", "b"], ["M1", "M2"], tmp_path / "pair.png", "title", "caption",
                        "units")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_table_of_magnitudes_reads_from_zero():
    drawn = _draw_side_by_side(np.array([[1.0, 50.0]]), np.array([[80.0, 3.0]]), ["a"], ["M1", "M2"],
                               "t", "c", "impact", signed=False)
    left = next(ax for ax in drawn.figure.axes if ax.get_label() != "<colorbar>")
    assert left.images[0].get_clim() == (0.0, 80.0) and left.images[0].cmap.name == "Reds"
