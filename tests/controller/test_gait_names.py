"""Naming a gait from its groups (trot, pace, bound, pronk, tripod, bipod, wave) and saying
where a limb is on the body."""

import math

import numpy as np
import pytest

from modkit.controller import (
    GAIT_NAMES,
    bipod_offsets,
    classify_gait,
    closest_named_gait,
    gait_name,
    limb_location,
    named_gaits,
    side_labels,
    tripod_offsets,
    trot_offsets,
)

QUADRUPED = ["R2", "R1", "L1", "L2"]
HEXAPOD = ["R3", "R2", "R1", "L1", "L2", "L3"]


def phases_of(groups, spread=None):
    """Limb -> phase for ``groups`` evenly spread round the cycle (or at ``spread``, rad)."""
    at = spread or [2 * math.pi * g / len(groups) for g in range(len(groups))]
    return {label: at[g] for g, members in enumerate(groups) for label in members}


@pytest.mark.parametrize("groups, name", [
    ([("R1", "L2"), ("R2", "L1")], "trot"),
    ([("L2", "R1"), ("L1", "R2")], "trot"),  # any order within and between groups
    ([("R1", "R2"), ("L1", "L2")], "pace"),
    ([("R1", "L1"), ("R2", "L2")], "bound"),
    ([("R1", "R2", "L1", "L2")], "pronk"),
    ([("R1", "R3", "L2"), ("R2", "L1", "L3")], "tripod"),
    ([("R1", "L3"), ("R2", "L2"), ("R3", "L1")], "bipod"),  # the paper's
    ([("R1", "L1"), ("R2", "L2"), ("R3", "L3")], "bipod"),  # three right-left pairs
    ([("R1", "L3"), ("R2",), ("R3", "L1"), ("L2",)], None),  # the hexapod's: two limbs alone
    ([("R1", "R2"), ("R3", "L1"), ("L2", "L3")], None),  # same-side pairs are no bipod
    ([("R1", "L1", "R2"), ("L2",)], None),
])
def test_named_from_groups(groups, name):
    assert gait_name(groups) == name
    if name is not None:
        assert gait_name(groups, phases_of(groups)) == name  # evenly spaced: the same name
        assert name in GAIT_NAMES


def test_the_shipped_hexapods_gait_has_no_name():
    phases = {"R3": 0.0, "R2": 2.906, "R1": 3.774, "L1": 6.248, "L2": 1.369, "L3": 3.78}
    gait = classify_gait(list(phases.values()), list(phases))
    assert gait.notation == "(R1L3)(R2)(R3L1)(L2)" and gait_name(gait.groups, phases) is None


def test_a_name_needs_the_groups_evenly_spaced():
    trot = [("R1", "L2"), ("R2", "L1")]
    assert gait_name(trot, phases_of(trot, [0.0, math.pi + 0.3])) == "trot"  # within 0.5 rad
    assert gait_name(trot, phases_of(trot, [0.0, 1.2])) is None  # the pairs 69 degrees apart
    bipod = [("R1", "L3"), ("R2", "L2"), ("R3", "L1")]
    assert gait_name(bipod, phases_of(bipod, [0.0, 2.0, 4.3])) == "bipod"
    assert gait_name(bipod, phases_of(bipod, [0.0, 1.0, 4.3])) is None


def test_the_controllers_offsets_classify_and_name_as_their_gaits():
    for offsets, labels, name in ((trot_offsets, QUADRUPED, "trot"), (tripod_offsets, HEXAPOD, "tripod"),
                                  (bipod_offsets, HEXAPOD, "bipod")):
        phi = offsets(labels) + 0.7  # rotated: the name does not depend on the reference
        gait = classify_gait(phi, labels)
        assert gait_name(gait.groups, dict(zip(labels, phi))) == name


def test_wave_is_one_limb_at_a_time_rear_to_front():
    # hexapod wave: R3, R2, R1 then L3, L2, L1, a sixth of a cycle apart; a rear leg leads
    order = ["R1", "R2", "R3", "L1", "L2", "L3"]
    lead = {"R3": 5, "R2": 4, "R1": 3, "L3": 2, "L2": 1, "L1": 0}
    phases = {l: 2 * math.pi * lead[l] / 6 for l in order}
    groups = [(l,) for l in order]
    assert gait_name(groups, phases) == "wave"
    assert gait_name(groups) is None  # a wave cannot be told without the phases
    backwards = {l: -p for l, p in phases.items()}  # front to back: no wave
    assert gait_name(groups, backwards) is None
    uneven = {**phases, "L1": phases["L1"] + 0.6}
    assert gait_name(groups, uneven) is None
    # the bilateral octopod's wave of pairs, a quarter cycle apart, rear limbs leading
    octopod = [("R1", "L3"), ("R2", "L4"), ("R3", "L1"), ("R4", "L2")]
    assert gait_name(octopod, phases_of(octopod)) == "wave"
    assert gait_name(octopod, {l: -p for l, p in phases_of(octopod).items()}) is None  # front first
    same_side = [("R1", "R3"), ("R2", "R4"), ("L1", "L3"), ("L2", "L4")]
    assert gait_name(same_side, phases_of(same_side)) is None
    # radial bodies: evenly spread singletons are a wave, and an all-together pronk
    radial = {f"P{i}": 2 * math.pi * i / 5 for i in range(1, 6)}
    assert gait_name([(l,) for l in radial], radial) == "wave"
    assert gait_name([tuple(radial)]) == "pronk"
    assert gait_name([("P1", "P2"), ("P3", "P4", "P5")]) is None


def test_bad_groups_have_no_name():
    assert gait_name([("R1", "R1"), ("L1",)]) is None
    assert gait_name([("R1",)]) is None
    assert gait_name([("R1", "L2"), ("R2", "L1")], {"R1": 0.0}) is None  # phases missing


def test_the_named_gaits_of_a_body_and_the_closest():
    assert set(named_gaits(QUADRUPED)) == {"pronk", "trot", "pace", "bound"}
    assert set(named_gaits(HEXAPOD)) == {"pronk", "tripod", "bipod"}
    assert set(named_gaits(["P1", "P2", "P3"])) == {"pronk"}
    assert side_labels(HEXAPOD) == 3 and side_labels(["P1", "P2"]) is None
    assert side_labels(["R1", "R2", "L1", "L3"]) is None
    # the shipped hexapod's gait (R1L3)(R2)(R3L1)(L2): a bipod but for R2 and L2
    phases = {"R3": 0.0, "R2": 2.906, "R1": 3.774, "L1": 6.248, "L2": 1.369, "L3": 3.78}
    match = closest_named_gait(phases)
    assert match.name == "bipod" and set(match.furthest) == {"R2", "L2"}
    assert match.apart == pytest.approx(2.906 - 1.369)
    exact = closest_named_gait(dict(zip(HEXAPOD, tripod_offsets(HEXAPOD))))
    assert exact.name == "tripod" and exact.error == pytest.approx(0.0, abs=1e-9)
    assert closest_named_gait({"P1": 0.0}) is None


def test_limb_locations_from_labels_and_positions():
    assert [limb_location(l, QUADRUPED) for l in ("R1", "R2", "L1", "L2")] == [
        "front right", "rear right", "front left", "rear left"]
    assert [limb_location(l, HEXAPOD) for l in ("R2", "L2", "L3")] == [
        "middle right", "middle left", "rear left"]
    octopod = [f"{s}{i}" for s in "RL" for i in range(1, 5)]
    assert limb_location("R2", octopod) == "2nd right from the front"
    assert limb_location("L3", octopod) == "3rd left from the front"
    assert limb_location("R4", octopod) == "rear right"
    radial = ["P1", "P2", "P3", "P4", "P5"]
    assert limb_location("P1", radial) == ""  # no position, no place
    places = [limb_location("P1", radial, (math.cos(a), math.sin(a)))
              for a in np.radians([0, 45, 90, 135, 180, 225, 270, 315])]
    assert places == ["front", "front left", "left", "rear left", "rear", "rear right", "right",
                      "front right"]
