"""Parts that overlap at the neutral pose (modkit/export/overlap.py): found by MuJoCo's collision
detection over every pair of parts, one located problem per pair, never a pair that touches by
construction (the bodies of one part, parts joined by a connection)."""

from __future__ import annotations

import pytest
from conftest import LEG, compiled

from modkit.assembly.robot import assemble
from modkit.design.dsl import parse_design
from modkit.errors import SourceLocation
from modkit.export.overlap import find_overlaps

# a beam on the hip's right side and a hub on the body's left rear: they meet 9 mm deep
CROSSED = LEG.replace("  foot: foot\n", "  foot: foot\n  bar: beam_80\n  block: hub\n") + \
    "  - {from: hip.right, to: bar.end_a}\n  - {from: body.left_rear, to: block.ny}\n"


def test_no_part_of_a_shipped_design_overlaps_another(design_name):
    assert find_overlaps(compiled(design_name).robot) == []


def test_touching_by_construction_is_no_overlap(catalogue):
    robot = assemble(parse_design(LEG, "probe.yaml"), catalogue)
    assert find_overlaps(robot) == []  # each connection's parts touch, a servo's case its horn


def test_two_parts_that_overlap_are_one_problem_at_the_first(catalogue):
    robot = assemble(parse_design(CROSSED, "probe.yaml"), catalogue)
    problems = find_overlaps(robot)
    assert [(p.code, p.subject, p.is_error) for p in problems] == [("overlap", "bar+block", True)]
    assert problems[0].location == SourceLocation("probe.yaml", 12, 8)  # where 'bar' is declared
    depth = float(problems[0].message.split(" overlap by ")[1].split(" mm")[0])
    assert depth == pytest.approx(9.0, abs=0.5)
    assert problems[0].message.endswith("at the neutral pose; change a turn or a port so they do not collide")
