"""The figures explain themselves (issue 16): what each draws, its caption, colour bars, legends
outside the data, readable text, the limb map, unwrapped phases, weights per twitch cycle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import compiled

from modkit.controller.twitch import TwitchProtocol
from modkit.report import figures as F
from modkit.report import walk_figures as WF
from modkit.report.render import picture_text
from modkit.sim.learning import learn
from modkit.sim.walking import WalkSettings, summarize, walk

CYCLES = 2


@pytest.fixture(scope="module")
def learned():
    return learn(compiled("quadruped"), seed=0, protocol=TwitchProtocol(cycles=CYCLES))


@pytest.fixture(scope="module")
def walked(learned):
    record = walk(compiled("quadruped"), learned.k, learned.sigma, np.zeros(4), WalkSettings(duration=14))
    return record, summarize(record)


def _renderer(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _colorbars(fig) -> list:
    return [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]


def _overlaps(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_text_colour_follows_the_background_luminance():
    assert F.readable_text_colour((0.02, 0.19, 0.38, 1.0)) == "white"  # navy, RdBu's darkest blue
    assert F.readable_text_colour((0.4, 0.0, 0.12)) == "white"  # dark red
    assert F.readable_text_colour((0.97, 0.97, 0.97)) == "black"
    assert F.readable_text_colour((1.0, 0.85, 0.6)) == "black"


def test_fig2a_shows_the_commanded_goal_and_the_measured_angle(learned):
    drawn = F._draw_twitch_signals(learned)
    servo = drawn.figure.axes[0]
    lines = {line.get_label(): line for line in servo.get_lines()}
    goal = next(line for name, line in lines.items() if name.startswith("commanded goal"))
    measured = lines["measured, raw\n(every 25 ms)"]
    amplitude = math.degrees(TwitchProtocol().amplitude)
    assert max(goal.get_ydata()) == pytest.approx(amplitude) and amplitude == pytest.approx(8.2, abs=0.05)
    assert max(measured.get_ydata()) < amplitude  # the measured angle falls short ...
    short = amplitude - measured.get_ydata()[-1]
    assert f"{short:.1f}° short of the goal" in drawn.caption  # ... and the caption says by how much
    assert "compliant position servo" in drawn.caption and "8.2°" in drawn.caption  # and why
    assert "rear right" in drawn.title  # the twitching limb, located
    legend = drawn.figure.legends[0].get_window_extent(_renderer(drawn.figure))
    assert not any(_overlaps(legend, ax.get_window_extent()) for ax in drawn.figure.axes[:4])


def test_fig2b_shows_each_motors_weight_after_each_twitch_cycle_in_its_own_panel(learned):
    drawn = F._draw_weight_convergence(learned)
    jac = learned.learning.jacobian
    panels = [ax for ax in drawn.figure.axes if ax.get_lines() and ax.get_title()]
    assert len(panels) == len(learned.motors)  # one motor a panel: no line hides another
    for ax in panels:
        motor = ax.get_title().split(" (")[0]
        j = learned.motors.index(motor)
        row = learned.normal_rows[learned.limbs.index(learned.structural_limb[j])]
        plus, minus = (line for line in ax.get_lines() if line.get_label().endswith("twitches"))
        assert len(plus.get_xdata()) == CYCLES  # one point a cycle, not one a ramp sample
        assert plus.get_ydata()[-1] == pytest.approx(jac.w_positive[row, j])
        assert minus.get_ydata()[-1] == pytest.approx(jac.w_negative[row, j])
    assert "\"LC L1 up\"" in drawn.caption and "the axis that points up" in drawn.caption
    assert "in the last cycle" in drawn.caption


def test_fig3_has_a_colour_bar_and_defines_the_groups_and_the_speed_rows(learned):
    drawn = F._draw_jacobian(learned)
    bars = _colorbars(drawn.figure)
    assert len(bars) == 1 and "group's largest" in bars[0].get_ylabel()
    ax = drawn.figure.axes[0]
    notes = ax.get_title().removeprefix("100 = ").split("; ")
    assert [n.split(":")[0] for n in notes] == ["load cells", "body speed", "gyro"]
    assert notes[0].endswith(" N/rad") and notes[1].endswith(" (m/s)/(rad/s)")
    assert "integrated from the accelerometer" in drawn.caption and "group of rows" in drawn.caption
    # every entry's text reads on its cell: white on the dark ends of the scale
    image = ax.get_images()[0]
    for text in ax.texts:
        x, y = text.get_position()
        value = image.get_array()[int(round(y)), int(round(x))]
        assert text.get_color() == F.readable_text_colour(image.cmap(image.norm(value)))
    assert any(t.get_color() == "white" for t in ax.texts)


def test_fig4_says_what_boxes_and_numbers_mean(learned):
    drawn = F._draw_limb_assignment(learned)
    ax = drawn.figure.axes[0]
    values = ax.get_images()[0].get_array()
    assert np.allclose(values.max(axis=0), 100)  # per motor, in percent of its strongest
    boxes = [p for p in ax.patches if p.get_fill() is False]
    assert len(boxes) == sum(own is not None for own in learned.structural_limb)
    good = sum(tuple(np.round(b.get_edgecolor()[:3], 2)) == (0.1, 0.59, 0.25) for b in boxes)
    assert good == sum(learned.agreement)
    assert "green when eq. (7) assigned it there, red when another cell won" in drawn.caption
    assert "percent of that motor's strongest" in drawn.caption
    assert len(_colorbars(drawn.figure)) == 1
    assert f"{sum(learned.agreement)}/{len(learned.motors)}" in drawn.title


def test_fig5_panels_do_not_repeat_each_other(learned):
    drawn = F._draw_tegotae_matrix(learned)
    heat, body = drawn.figure.axes[0], drawn.figure.axes[1]
    assert heat.get_images() and not body.get_images()  # a matrix, then the body's top view
    K = learned.k
    n = len(learned.limbs)
    couplings = sum(abs(K[i, j] + K[j, i]) / 2 >= 0.05 for i in range(n) for j in range(i + 1, n))
    edges = [p for p in body.patches if p.get_gid() == "coupling"]
    assert len(edges) == couplings
    scale = float(np.max(np.abs(learned.k_raw)))
    assert f"{scale:.3g} N/rad" in _colorbars(drawn.figure)[0].get_ylabel()
    assert "unloads" in drawn.caption and "takes up the load" in drawn.caption
    texts = {t.get_text(): t.get_color() for t in heat.texts}
    strongest = f"{K.flat[np.argmax(np.abs(K))]:+.2f}"
    assert texts[strongest] == "white"  # no black on navy


def test_the_limb_map_places_limbs_from_the_labels_or_the_feet():
    layout = F.limb_layout(["R2", "R1", "L1", "L2"])
    assert layout["R1"][0] > layout["R2"][0] and layout["R1"][1] < 0 < layout["L1"][1]
    feet = F.foot_layout(compiled("quadruped"))
    for label, (forward, left) in layout.items():  # the compiled feet agree with the labels
        assert np.sign(feet[label][0]) == np.sign(forward - np.mean([p[0] for p in layout.values()]))
        assert np.sign(feet[label][1]) == np.sign(left)
    radial = F.limb_layout(["P1", "P2", "P3", "P4", "P5"])
    assert radial["P1"] == pytest.approx((1.0, 0.0)) and radial["P2"][1] > 0  # ccw from forward
    assert F.locations(["R2", "R1", "L1", "L2"])["R2"] == "rear right"
    plt = F._plt()
    fig, ax = plt.subplots()
    F.limb_map(ax, ["R2", "R1", "L1", "L2"], highlight=("R1",))
    assert sorted(t.get_text() for t in ax.texts) == ["L1", "L2", "R1", "R2", "front"]
    plt.close(fig)


def test_phases_are_unwrapped_without_jumps_and_end_where_the_summary_says(walked):
    record, summary = walked
    rel = WF.relative_phases_unwrapped(record)
    assert np.max(np.abs(np.diff(rel, axis=0))) < 1.0  # no +-2 pi jump: no band of vertical lines
    end = np.degrees(rel[record.times >= record.times[-1] - record.cycle].mean(axis=0))
    for label, value in zip(record.limbs, end):
        table = round(math.degrees(summary.relative_phases[label])) % 360
        assert -22.5 <= value < 337.5
        assert abs((value - table + 180) % 360 - 180) < 2
    drawn = WF._draw_phase_plot(record, summary)
    main = drawn.figure.axes[0]
    legend = main.get_legend().get_window_extent(_renderer(drawn.figure))
    assert not _overlaps(legend, main.get_window_extent())  # the legend is outside the data
    assert any(ax.name == "polar" for ax in drawn.figure.axes)  # the circular view
    assert "unwrapped" in drawn.caption and "locked" in drawn.caption
    styles = {(line.get_linestyle(), line.get_linewidth()) for line in main.get_lines()[1:len(record.limbs)]}
    assert len(styles) == len(record.limbs) - 1  # lines that lie on one another stay visible


def test_gait_diagram_colours_the_groups_and_gives_duty_factors(walked):
    record, summary = walked
    drawn = WF._draw_gait_diagram(record, summary)
    left, right = drawn.figure.axes[0], drawn.figure.axes[1]
    labels = [t.get_text() for t in left.get_yticklabels()]
    assert "R1 front right" in labels and "L2 rear left" in labels
    duty = [t.get_text() for t in right.get_yticklabels()]
    assert all(d.endswith(" %") for d in duty)
    colours = {}
    for row, collection in zip(range(len(labels))[::-1], left.collections):
        colours[labels[row].split()[0]] = tuple(np.round(collection.get_facecolor()[0][:3], 3))
    for group in summary.groups:
        assert len({colours[l] for l in group}) == 1
    assert len({colours[g[0]] for g in summary.groups}) == len(summary.groups)
    assert "duty factor" in drawn.caption.lower() and "stance" in drawn.caption


def test_the_caption_is_written_into_the_png(tmp_path, learned, walked):
    record, summary = walked
    paths = [F.tegotae_matrix(learned, tmp_path / "k.png"), WF.path_plot(record, summary, tmp_path / "p.png"),
             WF.forces_plot(record, tmp_path / "f.png")]
    for path in paths:
        text = picture_text(path)
        assert text["Title"].startswith("quadruped") and len(text["Description"]) > 100


def test_nothing_drawn_falls_outside_the_saved_page(learned, walked):
    record, summary = walked
    for drawn in (F._draw_twitch_signals(learned), F._draw_weight_convergence(learned),
                  F._draw_jacobian(learned), F._draw_limb_assignment(learned),
                  F._draw_tegotae_matrix(learned), WF._draw_phase_plot(record, summary),
                  WF._draw_gait_diagram(record, summary), WF._draw_path_plot(record, summary),
                  WF._draw_forces_plot(record)):
        box = drawn.figure.get_tightbbox(_renderer(drawn.figure))  # inches
        x0, y0, x1, y1 = drawn.extent
        assert x0 - 0.02 <= box.x0 and box.x1 <= x1 + 0.02, drawn.title
        assert y0 - 0.02 <= box.y0 and box.y1 <= y1 + 0.02, drawn.title
        F._plt().close(drawn.figure)
