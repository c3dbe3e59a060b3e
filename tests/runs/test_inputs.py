"""The inputs of a walk as a user gives them (modkit/runs/inputs.py), read and checked before
anything runs: coefficients learned, simple (eq. 1) or from a JSON file such as a learning.json,
initial phases, a hard-coded gait's offsets and waypoints; each bad one a RunError that says
what was given, what was wrong and what would be valid."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import compiled

from modkit import controller
from modkit.io.options import MAX_WAYPOINTS
from modkit.io.outputs import OutputFolder
from modkit.io.userfiles import UserFileError
from modkit.runs import inputs
from modkit.runs.pipeline import learned
from modkit.runs.request import LearningSettings, RunError, RunRequest
from modkit.shipped import shipped_designs
from modkit.sim.learning import OMEGA

LABELS = ("R2", "R1", "L1", "L2")  # the quadruped's, counter-clockwise from the right rear
HEXAPOD = ("R3", "R2", "R1", "L1", "L2", "L3")


@pytest.fixture(scope="module")
def quadruped():
    robot = compiled("quadruped")
    assert tuple(l.label for l in robot.limb_map.limbs) == LABELS
    return robot


def write(tmp_path, doc, name="k.json"):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


# --- coefficients -------------------------------------------------------------------------------

def test_learned_coefficients_are_left_to_the_run_and_simple_ones_are_eq_1(quadruped):
    assert inputs.coefficients("learned", quadruped) is None
    simple = inputs.coefficients("simple", quadruped)
    assert simple.label == "simple" and simple.body_coupling is None and simple.jacobian is None
    assert np.array_equal(simple.k, controller.simple_tegotae(4))  # each limb its own cell only
    m = quadruped.limb_map
    assert simple.sigma == controller.sigma_from_k(simple.k, OMEGA, m.weight, m.own_cells())
    assert 0 < simple.sigma < 10


def test_a_learning_json_gives_back_the_k_and_sigma_it_learned(quadruped, tmp_path):
    learning = learned(RunRequest(shipped_designs()["quadruped"], learning=LearningSettings(cycles=1)),
                       quadruped)
    with OutputFolder.claim(tmp_path / "learned", "learn") as folder:  # as modkit learn writes it
        path = folder.write_json("learning.json", learning.to_dict(), finite=False)
    read = inputs.coefficients(str(path), quadruped)
    assert np.array_equal(read.k, learning.k) and read.sigma == learning.sigma
    assert read.label == "file learning.json"


def test_a_files_k_without_sigma_takes_section_ivs_from_it(quadruped, tmp_path):
    k = 0.5 * controller.simple_tegotae(4)
    read = inputs.coefficient_file(write(tmp_path, {"k": k.tolist(), "limbs": list(LABELS)}), quadruped)
    m = quadruped.limb_map
    assert read.sigma == pytest.approx(controller.sigma_from_k(k, OMEGA, m.weight, m.own_cells()))
    given = inputs.coefficient_file(write(tmp_path, {"k": k.tolist(), "sigma": 2}), quadruped)
    assert given.sigma == 2.0 and isinstance(given.sigma, float)


@pytest.mark.parametrize("doc, words", [
    ([1, 2], "expected 'learned', 'simple', or a JSON file with 'k', a 4x4 list of numbers within "
             "-100 <= x <= 100, for the limbs R2, R1, L1, L2 (e.g. a learning.json)"),
    ({"K": [[1]]}, "expected 'learned', 'simple', or a JSON file with 'k'"),
    ({"k": [[1, 0, 0, 0]] * 3}, "'k' must be a 4x4 matrix of numbers within -100 <= x <= 100: "
                                "quadruped has 4 limbs (R2, R1, L1, L2)"),
    ({"k": [[1, 0, 0]] * 4}, "'k' must be a 4x4 matrix"),
    ({"k": [[True, 0, 0, 0]] * 4}, "'k' must be a 4x4 matrix"),
    ({"k": [[101, 0, 0, 0]] * 4}, "'k' must be a 4x4 matrix"),
    ({"k": [["1", 0, 0, 0]] * 4}, "'k' must be a 4x4 matrix"),
    ({"k": [[1, 0, 0, 0]] * 4, "limbs": ["L2", "L1", "R1", "R2"]},
     "'k' is for the limbs L2, L1, R1, R2, but quadruped has R2, R1, L1, L2"),
    ({"k": [[1, 0, 0, 0]] * 4, "limbs": "R2,R1,L1,L2"}, "'limbs' must be a list of limb labels such as "
                                                        "R2, R1, L1, L2, not 'R2,R1,L1,L2'"),
    ({"k": [[1, 0, 0, 0]] * 4, "sigma": True}, "'sigma' is True; valid: 0 <= x <= 10000"),
    ({"k": [[1, 0, 0, 0]] * 4, "sigma": -1}, "'sigma' is -1; valid: 0 <= x <= 10000"),
    ({"k": [[1, 0, 0, 0]] * 4, "sigma": 1e5}, "'sigma' is 100000; valid"),
    ({"k": [[0, 0, 0, 0]] * 4}, "has no 'sigma', and its 'k' gives none (section IV): K: has a zero trace"),
])
def test_a_bad_coefficient_file_is_refused_naming_the_file_and_what_would_do(quadruped, tmp_path, doc, words):
    path = write(tmp_path, doc)
    with pytest.raises(RunError) as info:
        inputs.coefficients(str(path), quadruped)
    assert str(info.value).startswith(f"{path}: ") and words in str(info.value), str(info.value)


def test_a_coefficient_file_that_is_not_json_or_not_there_is_located(quadruped, tmp_path):
    with pytest.raises(UserFileError, match=r"k\.json:1:2: JSON syntax error"):
        inputs.coefficients(str(write(tmp_path, "{")), quadruped)
    with pytest.raises(UserFileError, match="No such file"):
        inputs.coefficients(str(tmp_path / "none.json"), quadruped)


# --- initial phases and fixed gaits -------------------------------------------------------------

def test_initial_phases_are_zero_a_named_gait_or_one_phase_per_limb():
    assert np.array_equal(inputs.initial_phases("zero", LABELS, 0), np.zeros(4))
    assert inputs.initial_phases("trot", LABELS, 0) == pytest.approx([math.pi, 0.0, math.pi, 0.0])
    assert inputs.initial_phases("-6.28,0,1.5,6.283", LABELS, 0) == pytest.approx([-6.28, 0, 1.5, 6.283])
    tripod = inputs.initial_phases("tripod", HEXAPOD, 0)  # (R1 L2 R3) half a cycle from (L1 R2 L3)
    assert tripod == pytest.approx([0.0, math.pi, 0.0, math.pi, 0.0, math.pi])
    bipod = inputs.initial_phases("bipod", HEXAPOD, 0)  # (R1 L3), (R2 L2), (R3 L1), each a third behind
    third = 2 * math.pi / 3
    assert bipod == pytest.approx([third, 2 * third, 0.0, third, 2 * third, 0.0])


def test_random_phases_are_drawn_from_the_seed_as_a_request_draws_them():
    a, b = inputs.initial_phases("random", LABELS, 3), inputs.initial_phases("random", LABELS, 3)
    assert np.array_equal(a, b) and not np.array_equal(a, inputs.initial_phases("random", LABELS, 4))
    assert np.all((a >= 0) & (a < 2 * math.pi)) and len(set(a)) == 4
    request = RunRequest("quadruped", seed=3, start="random")
    assert np.array_equal(request.initial_phases(4), a)  # modkit walk --init random, a sweep's random run


@pytest.mark.parametrize("spec", ["0,1,2", "0,1,2,3,4", "7,0,0,0", "nan,0,0,0", "x", "", "0,,1,2"])
def test_phases_that_are_not_one_per_limb_within_a_turn_are_refused(spec):
    with pytest.raises(RunError) as info:
        inputs.initial_phases(spec, LABELS, 0, "--phases")
    assert str(info.value) == (f"--phases {spec!r}: expected zero, random, trot, tripod, bipod, or 4 "
                               "comma-separated phases in radians (-6.28319 <= x <= 6.28319 rad) for the "
                               "limbs R2, R1, L1, L2")


def test_a_fixed_gait_is_named_or_given_as_phases_and_needs_its_limbs():
    assert inputs.fixed_offsets("trot", LABELS) == pytest.approx(controller.trot_offsets(LABELS))
    assert inputs.fixed_offsets("0,3.14,0,3.14", LABELS) == pytest.approx([0, 3.14, 0, 3.14])
    with pytest.raises(RunError) as info:
        inputs.fixed_offsets("tripod", LABELS)
    assert str(info.value) == ("the tripod gait needs the limbs L1, L2, L3, R1, R2, R3; this robot has "
                               "R2, R1, L1, L2")
    with pytest.raises(RunError, match="the trot gait needs the limbs L1, L2, R1, R2; this robot has R3"):
        inputs.fixed_offsets("trot", HEXAPOD)
    with pytest.raises(RunError, match=r"^--fixed '1,2': expected"):  # the option it came from
        inputs.fixed_offsets("1,2", LABELS)
    with pytest.raises(RunError, match="the bipod gait needs"):  # a named start is checked alike
        inputs.initial_phases("bipod", LABELS, 0)


# --- waypoints ----------------------------------------------------------------------------------

def test_waypoints_are_pairs_of_metres_forward_and_left_in_order():
    assert inputs.waypoints("1,0;1,1;0,1;0,0") == ((1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0))
    assert inputs.waypoints("-2.5,0.5") == ((-2.5, 0.5),)
    assert len(inputs.waypoints(";".join(["1,0"] * MAX_WAYPOINTS))) == MAX_WAYPOINTS
    assert inputs.waypoints("0.05,0;1,0") == ((0.05, 0.0), (1.0, 0.0))  # one point far enough will do


@pytest.mark.parametrize("text", ["", "1", "1,0;", "1;2", "1,0,0", "200,0", "nan,0", "a,b",
                                  ";".join(["1,0"] * (MAX_WAYPOINTS + 1))])
def test_waypoints_of_any_other_form_are_refused_with_an_example(text):
    with pytest.raises(RunError) as info:
        inputs.waypoints(text)
    message = str(info.value)
    assert message.startswith("--waypoints '")
    assert f"expected 1 to {MAX_WAYPOINTS} points x,y separated by ';'" in message
    assert "within -100 <= x <= 100 m (e.g. '1,0;1,1;0,1;0,0', a 1 m square)" in message


def test_waypoints_all_reached_at_the_start_are_refused():
    with pytest.raises(RunError) as info:
        inputs.waypoints("0.05,0;0,-0.07")
    assert "every point is within 8 cm of the start, where a point counts as reached" in str(info.value)


def test_a_coefficient_files_body_coupling_drives_the_body_servos_it_names(tmp_path):
    spine, quadruped = compiled("spine_quadruped"), compiled("quadruped")
    body = [spine.limb_map.servos[i].name for i in spine.limb_map.body_motors]
    labels = [l.label for l in spine.limb_map.limbs]
    doc = {"k": (-np.eye(4)).tolist(), "sigma": 1.0, "limbs": labels, "body_motors": body,
           "body_coupling": [[0.25, -0.25, 0.25, -0.25]] * len(body)}
    path = tmp_path / "learning.json"
    path.write_text(json.dumps(doc))
    assert inputs.coefficient_file(path, spine).body_coupling.tolist() == doc["body_coupling"]
    assert inputs.coefficient_file(path, quadruped).body_coupling is None  # no body servo to drive
    path.write_text(json.dumps({**doc, "body_motors": ["neck"]}))
    with pytest.raises(RunError, match="servos of no limb are"):
        inputs.coefficient_file(path, spine)
    path.write_text(json.dumps({**doc, "body_coupling": [[0.25, 0.25]] * len(body)}))
    with pytest.raises(RunError, match="'body_coupling' must be a"):
        inputs.coefficient_file(path, spine)
