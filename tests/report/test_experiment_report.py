"""``report.md`` of ``modkit experiment`` (modkit/report/experiment_report.py): a row per case in
the order run, each number in the unit its column names and rounded as it says, "-" for what was
not measured, the gait diagram and the notes after the table; and a case that stopped says why
in its own row, where a markdown reader shows it."""

from __future__ import annotations

import math

import pytest
from test_tables import gfm_cells

from modkit.report.experiment_report import experiment_markdown
from modkit.runs.experiments import CaseResult
from modkit.sim.walking import WalkSummary

HEADER = ["case", "gait before", "gait after", "(re)convergence s", "speed cm/s", "crab angle deg",
          "yaw rate deg/s", "radius m"]


def summary(gait="(1,3)(2,4)", speed=0.0412, sideways=0.0, yaw=0.0, radius=math.inf, convergence=8.26):
    return WalkSummary(gait, ((),), convergence, speed, radius, 2.0, {}, 10.0, {}, sideways, yaw)


RESULTS = [
    CaseResult("push 10 N y for 0.3 s at 30 s", "", None, 1.0, before=summary(),
               after=summary(gait="(1,2)(3,4)", speed=0.03456, sideways=0.01, yaw=-2.34, radius=3.21),
               reconvergence_time=4.56),
    CaseResult("random 0", "", None, 1.0, after=summary(speed=-0.005, yaw=0.04)),  # no event, no before
    CaseResult("block L1 for 3 s at 30 s", "", "the robot fell over at t = 31.20 s", 1.0,
               before=summary()),  # stopped: nothing after
]


@pytest.fixture(scope="module")
def report() -> str:
    return experiment_markdown("push", "designs/quadruped.yaml", RESULTS, "event_gait_diagram.png",
                               notes=["", "A note.", "| x | y |"])


def table(report: str) -> list[str]:
    return [line for line in report.splitlines() if line.startswith("|")][:2 + len(RESULTS)]


def test_the_report_is_its_title_the_table_the_diagram_and_the_notes(report):
    lines = report.splitlines()
    assert lines[:2] == ["# modkit experiment push: designs/quadruped.yaml", ""]
    assert gfm_cells(lines[2]) == HEADER and lines[3] == "|---" * len(HEADER) + "|"
    after = lines[2 + 2 + len(RESULTS):]
    assert after == ["", "![gait diagram](event_gait_diagram.png)", "", "", "A note.", "| x | y |"]
    assert report.endswith("| x | y |\n")


def test_each_case_is_a_row_in_order_its_numbers_in_the_columns_units(report):
    rows = [gfm_cells(line) for line in table(report)[2:]]
    crab = math.degrees(math.atan2(0.01, 0.03456))
    assert rows[0] == ["push 10 N y for 0.3 s at 30 s", "(1,3)(2,4)", "(1,2)(3,4)", "4.6", "3.46",
                       f"+{crab:.1f}", "-2.3", "3.2"]
    # no event: the walk's own convergence time; walking backwards is a crab angle of 180 degrees,
    # and a straight walk's radius is infinite
    assert rows[1][:8] == ["random 0", "-", "(1,3)(2,4)", "8.3", "-0.50", "+180.0", "+0.0", "inf"]
    assert rows[2][1:4] + rows[2][5:7] == ["(1,3)(2,4)", "-", "-", "-", "-"]
    assert rows[2][0].startswith("block L1 for 3 s at 30 s (stopped: ")


def test_a_stopped_case_says_why_inside_the_table(report):
    """A markdown reader drops the cells of a row beyond its header's: the reason a case stopped
    must be within the row's cells, and every row as wide as the header."""
    lines = table(report)
    assert all(len(gfm_cells(line)) == len(HEADER) for line in lines), lines
    [stopped] = [gfm_cells(line) for line in lines if "block L1" in line]
    assert any("the robot fell over at t = 31.20 s" in cell for cell in stopped), stopped


def test_a_case_with_nothing_measured_after_claims_no_straight_path(report):
    """Its crab angle and yaw rate are "-"; so must its radius be, not "inf" (a straight walk's):
    the sweep's report says "-" for a run that did not walk."""
    [stopped] = [gfm_cells(line) for line in table(report) if "block L1" in line]
    assert stopped[HEADER.index("radius m")] == "-", stopped
