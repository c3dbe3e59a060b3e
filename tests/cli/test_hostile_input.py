"""What a careful attacker or a clumsy user gives modkit, case by case (issue 10's list): each
is one located message and a non-zero exit, writes nothing outside the output folder and
leaves no partial output; never a traceback."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
from conftest import LEG, with_second_leg

from modkit.cli import main

REPO = Path(__file__).resolve().parents[2]


def run(capsys, *argv) -> tuple[int, str]:
    code = main(list(argv))
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


def everything(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


@pytest.fixture
def sandbox(tmp_path):
    """A design folder and a deep output folder: an escape two levels up stays visible."""
    (tmp_path / "in").mkdir()
    (tmp_path / "work" / "a" / "b").mkdir(parents=True)
    return tmp_path


def compile_in(sandbox: Path, capsys, text: str | bytes, *extra) -> tuple[int, str]:
    design = sandbox / "in" / "design.yaml"
    design.write_bytes(text if isinstance(text, bytes) else text.encode())
    before = everything(sandbox)
    code, err = run(capsys, "compile", str(design), "-o", str(sandbox / "work" / "a" / "b" / "out"),
                    *extra)
    after = everything(sandbox)
    if code != 0:
        assert after == before, f"a failed compile wrote {sorted(after - before)}"
    return code, err


def located(err: str, file: str = "design.yaml") -> list[str]:
    lines = [l for l in err.splitlines() if l]
    assert lines and all(file in l.split(": ")[0] for l in lines), err
    assert all(len(l) < 500 for l in lines), "a message quotes too much"
    return lines


@pytest.mark.parametrize("name", ["../../escaped", "/tmp/modkit-abs-escape", "", "a/b", "x\0y",
                                  ".hidden", "a" * 65, "x" * 50_000])
def test_a_design_name_that_is_not_a_name_is_refused(sandbox, capsys, name):
    code, err = compile_in(sandbox, capsys, LEG.replace("name: probe", f"name: {json.dumps(name)}"))
    assert code == 1
    assert "the design's name" in located(err)[0] and "is not a name of letters" in err
    assert not Path("/tmp/modkit-abs-escape.xml").exists()


@pytest.mark.parametrize("field", ["parts", "ports", "bodies"])
def test_a_catalogue_name_that_is_not_a_name_is_refused(sandbox, capsys, field):
    parts = sandbox / "parts"
    shutil.copytree(REPO / "parts", parts)
    text = (parts / "hub.yaml").read_text()
    text = {"parts": text.replace("name: hub", "name: ../../evil"),
            "ports": text.replace("  px:", "  ../px:", 1),
            "bodies": text.replace("  main:", "  ../../main:", 1)}[field]
    (parts / "hub.yaml").write_text(text)
    code, err = compile_in(sandbox, capsys, LEG, "--catalogue", str(parts))
    assert code == 1 and "hub.yaml" in located(err, "hub.yaml")[0] and "not a name" in err
    assert not list(sandbox.rglob("evil*"))


def test_hostile_files_in_the_catalogue_are_refused_at_once(sandbox, capsys):
    parts = sandbox / "parts"
    shutil.copytree(REPO / "parts", parts)
    os.mkfifo(parts / "fifo.yaml")
    os.symlink("/dev/zero", parts / "zero.yaml")
    (parts / "binary.yaml").write_bytes(b"name: x\n\x00\x01\x02")
    (parts / "latin1.yaml").write_bytes("name: caf\xe9\n".encode("latin-1"))
    code, err = compile_in(sandbox, capsys, LEG, "--catalogue", str(parts))
    # the FIFO and /dev/zero would hang a reader: the messages say what they are, unread
    assert code == 1
    assert "fifo.yaml: not a regular file (a FIFO)" in err
    assert "zero.yaml: not a regular file (a character device)" in err
    assert "binary.yaml:2:1: a NUL byte" in err
    assert "latin1.yaml:1:10: not UTF-8 text (byte 0xe9)" in err


@pytest.mark.parametrize("text,words", [
    (b"name: probe\n\xff\xfe", ["design.yaml:2:1", "not UTF-8"]),
    (b"\x00\x01binary", ["design.yaml:1:1", "NUL byte"]),
    ("a: &a [x,x,x,x,x,x,x,x,x]\n" + "".join(
        f"{c}: &{c} [{','.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefgh", "bcdefghi")),
     ["expands to more than 100,000 values"]),
    ("[" * 5000, ["nest", "deep"]),
])
def test_hostile_yaml_is_one_located_message(sandbox, capsys, text, words):
    code, err = compile_in(sandbox, capsys, text)
    assert code == 1 and all(w in err for w in words), err
    located(err)


def _nested(depth: int) -> str:
    lines = ["name: deep", "root: body", "assemblies:",
             "  a0: {parts: {hip: ax12a}, ports: {mount: hip.bottom}}"]
    lines += [f"  a{i}: {{parts: {{inner: a{i - 1}}}, ports: {{mount: inner.mount}}}}"
              for i in range(1, depth)]
    lines += [f"parts: {{body: spine, leg: a{depth - 1}}}",
              "connections:", "  - {from: body.left_mid, to: leg.mount}"]
    return "\n".join(lines) + "\n"


def test_sub_assemblies_nested_1000_deep_are_refused(sandbox, capsys):
    code, err = compile_in(sandbox, capsys, _nested(1000))
    assert code == 1 and "nests sub-assemblies" in err and "at most 8" in err


def test_a_design_of_2000_parts_is_refused_before_it_is_built(sandbox, capsys):
    parts = "".join(f"  p{i}: hub\n" for i in range(2000))
    code, err = compile_in(sandbox, capsys, f"name: big\nroot: body\nparts:\n  body: spine\n{parts}")
    assert code == 1 and "2001 parts" in err and "at most 400" in err


def test_assemblies_that_multiply_to_many_parts_are_refused(sandbox, capsys):
    lines = ["name: bomb", "root: body", "assemblies:", "  a0: {parts: {h: hub}}"]
    lines += [f"  a{i}: {{parts: {{{', '.join(f'x{k}: a{i - 1}' for k in range(9))}}}}}"
              for i in range(1, 7)]
    lines += ["parts: {body: spine, big: a6}"]
    code, err = compile_in(sandbox, capsys, "\n".join(lines) + "\n")
    assert code == 1 and "531442 parts" in err


@pytest.mark.parametrize("old,new,words", [
    ("turn: 90", "turn: " + "9" * 400, ["a number may have at most 100 characters"]),
    ("turn: 90", "turn: " + "9" * 99, ["turn of hip.horn - knee.left is an integer of 99 digits",
                                       "0, 90, 180, 270"]),
    ("turn: 90", "turn: 90.0", ["'turn' (degrees) must be an integer"]),
    ("turn: 90", "turn: '90'", ["'turn' (degrees) must be an integer"]),
    ("hip.horn, to", "hip.horn\0, to", ["design.yaml:14:20: a NUL byte"]),
    ("hip: ax12a", "'hip/x': ax12a", ["part name 'hip/x' is not a name"]),
    ("hip: ax12a", "hip: " + "a" * 50_000, ["is not a name", "(50000 characters)"]),
])
def test_hostile_values_in_a_design(sandbox, capsys, old, new, words):
    code, err = compile_in(sandbox, capsys, LEG.replace(old, new, 1))
    assert code == 1
    lines = located(err)
    assert any(all(w in l for w in words) for l in lines) or all(w in err for w in words), err


@pytest.mark.parametrize("old,new,words", [
    ("value: 0.0526", "value: 1.0e+300", ["'mass' is 1e+300", "0.0001 <= x <= 10 kg"]),
    ("value: 0.0526", "value: .nan", ["'mass' value must be a number"]),
    ("value: 0.0526", "value: 0", ["'mass' is 0", "0.0001 <= x <= 10 kg"]),
    ("value: 0.0526", "value: 1e-320", ["'mass' value must be a number, not '1e-320' (YAML 1.1 reads "
                                        "1e-320 as text, an exponent without a '.': write 1.0e-320)"]),
    ("pos: [0, 0.0135, 0.024]", "pos: [0, 1e-3, 0.024]", ["write 1.0e-3"]),  # issue 32, item 17
    ("radius: 0.011", "radius: 1.0e-320", ["shape sizes are 9.99989e-321", "0.0001 <= x <= 1 m"]),
    ("kp: {value: 9.2", "kp: {value: 1.0e+12", ["'kp' is 1e+12", "N m/rad"]),
    ("pos: [0, 0.0135, 0.024]", "pos: [0, .inf, 0.024]", ["'pos' must be a list of 3 numbers"]),
    ("pos: [0, 0.0135, 0.024]", "pos: [0, 1.0e+308, 0.024]", ["'pos' coordinate is 1e+308"]),
    ("color: [0.15, 0.15, 0.17, 1.0]", "color: [red, 0.15, 0.17, 1.0]",
     ["'color' must be a list of 4 numbers from 0 to 1"]),
    ("range: {value: [-2.618, 2.618]", "range: {value: [2.618, -2.618]", ["lower end must be below"]),
])
def test_unphysical_numbers_in_a_part_file(sandbox, capsys, old, new, words):
    parts = sandbox / "parts"
    shutil.copytree(REPO / "parts", parts)
    text = (parts / "ax12a.yaml").read_text()
    assert old in text
    (parts / "ax12a.yaml").write_text(text.replace(old, new, 1))
    code, err = compile_in(sandbox, capsys, LEG, "--catalogue", str(parts))
    assert code == 1 and all(w in err for w in words), err
    located(err, "ax12a.yaml")


def test_a_connector_part_of_the_wrong_kind(sandbox, capsys):
    parts = sandbox / "parts"
    shutil.copytree(REPO / "parts", parts)
    text = (parts / "foot.yaml").read_text().replace("name: foot", "name: connector")
    (parts / "connector.yaml").write_text(text)
    (parts / "foot.yaml").unlink()
    code, err = compile_in(sandbox, capsys, LEG, "--catalogue", str(parts))
    assert code == 1 and "part 'connector' is a foot; it must be of kind connector" in err


@pytest.mark.parametrize("argv,words", [
    (["walk", "quadruped", "--duration", "nan"], ["--duration", "from 1 to 3600"]),
    (["walk", "quadruped", "--duration", "inf"], ["--duration", "from 1 to 3600"]),
    (["walk", "quadruped", "--duration", "1e308"], ["--duration", "from 1 to 3600"]),
    (["experiment", "push", "quadruped", "--at", "nan"], ["--at", "from 0 to 3600"]),
    (["experiment", "push", "quadruped", "--for", "-2"], ["--for", "more than 0"]),
    (["experiment", "init", "quadruped", "--runs", "0"], ["--runs", "from 1 to 1000"]),
    (["reproduce", "--workers", "-3"], ["--workers", "from 1 to 256"]),
    (["learn", "quadruped", "--amplitude", "inf"], ["--amplitude", "more than 0 to 45"]),
    (["learn", "quadruped", "--seed", "9" * 400], ["--seed", "an integer"]),
])
def test_numeric_options_are_finite_and_within_their_range(capsys, argv, words):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and all(w in err for w in words), err
    assert "Traceback" not in err


@pytest.mark.parametrize("argv,words", [
    (["walk", "quadruped", "--coefficients", "simple", "--init", "1e300,0,0,0"],
     ["--init '1e300,0,0,0'", "-6.28319 <= x <= 6.28319"]),
    (["experiment", "push", "quadruped", "--coefficients", "simple", "--at", "59.9", "--for", "1"],
     ["must end within the 60 s walk"]),
    (["experiment", "sweep", "quadruped", "--coefficients", "simple", "--omega", "nan"],
     ["--omega 'nan'", "comma-separated numbers"]),
])
def test_values_checked_against_the_run_are_one_message(tmp_path, capsys, argv, words):
    code, err = run(capsys, *argv, "-o", str(tmp_path / "out"))
    assert code == 1 and all(w in err for w in words), err
    assert not (tmp_path / "out").exists()


def test_a_push_lasts_as_long_as_asked_even_3_s(tmp_path, capsys):
    code, _ = run(capsys, "experiment", "push", "quadruped", "--coefficients", "simple", "--duration",
                  "5", "--at", "1", "--for", "3", "--workers", "1", "-q", "-o", str(tmp_path / "p"))
    assert code == 0
    case = json.loads((tmp_path / "p" / "experiment.json").read_text())["cases"][0]["case"]
    assert case["events"][0]["duration"] == 3.0


@pytest.mark.parametrize("doc,words", [
    ({"k": [[1, 0, 0, 0]] * 4, "limbs": None}, ["'limbs' must be a list of limb labels"]),
    ({"k": [[1, 0, 0, 0]] * 4, "sigma": -1}, ["'sigma' is -1"]),
    ({"k": [[1e300, 0, 0, 0]] * 4}, ["'k' must be a 4x4 matrix of numbers within"]),
    ([1, 2], ["expected 'learned', 'simple', or a JSON file with 'k'"]),
])
def test_hostile_coefficient_files(tmp_path, capsys, doc, words):
    path = tmp_path / "k.json"
    path.write_text(json.dumps(doc))
    code, err = run(capsys, "walk", "quadruped", "--coefficients", str(path), "-o", str(tmp_path / "o"))
    assert code == 1 and all(w in err for w in words), err


def test_a_coefficient_file_nested_100000_deep(tmp_path, capsys):
    path = tmp_path / "k.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    code, err = run(capsys, "walk", "quadruped", "--coefficients", str(path), "-o", str(tmp_path / "o"))
    assert code == 1 and "k.json:1:65" in err and "deep" in err


def test_a_foot_off_the_floor_at_the_neutral_pose_is_a_warning(tmp_path, capsys):
    """A second leg, its femur turned sideways: its foot hangs in the air (it passed before)."""
    text = with_second_leg(femur="beam_40", hip_turn=90, knee_port="left", knee_turn=270,
                           ankle_port="px")
    path = tmp_path / "two.yaml"
    path.write_text(text)
    code = main(["validate", str(path)])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "warning: foot 'foot2' is 56.0 mm above the floor at the neutral pose" in out.out + out.err


def near_miss_design(names: int, connections: int, seed: int = 0) -> str:
    """A design of ``names`` hubs with 60-character names and ``connections`` connections
    between parts that are not there, each a letter away from a real one (issue 32, item 1)."""
    import random
    import string

    rng = random.Random(seed)
    made = ["p" + "".join(rng.choice(string.ascii_lowercase) for _ in range(59)) for _ in range(names)]
    lines = ["name: near_miss", "root: body", "parts:", "  body: spine",
             *(f"  {n}: hub" for n in made), "connections:"]
    for i in range(connections):
        a, b = made[i % names], made[(7 * i + 3) % names]
        lines.append(f"  - {{from: {a[:-1]}X.px, to: {b[:-2]}Y.nx}}")
    return "\n".join(lines) + "\n"


def test_near_miss_names_cost_a_bounded_number_of_comparisons(tmp_path, capsys, monkeypatch):
    """400 long names and 500 references to names that are not there: the hints compare at most
    a shortlist of names for each printed problem (difflib's ratio was called 160,000 times, a
    minute of work, for a 63 kB file), and the first problems still get their hint."""
    import difflib

    from modkit.errors import MAX_REPORTED
    from modkit.io.schema import SHORTLIST

    calls = []
    ratio = difflib.SequenceMatcher.ratio
    monkeypatch.setattr(difflib.SequenceMatcher, "ratio", lambda self: calls.append(1) or ratio(self))
    design = tmp_path / "near_miss.yaml"
    design.write_text(near_miss_design(399, 250))
    code, err = run(capsys, "validate", str(design))
    assert code == 1 and "... and 4" in err  # 500 unknown references, 15 printed
    assert err.count("did you mean 'p") >= MAX_REPORTED - 1
    assert len(calls) <= 2 * MAX_REPORTED * SHORTLIST  # and a few for the other checks


def test_an_unknown_opengl_backend_is_one_message_not_an_internal_error(tmp_path):
    """MUJOCO_GL=bogus made MuJoCo's import raise, and modkit exit 70 (issue 32, item 11)."""
    import subprocess
    import sys

    out = tmp_path / "o"
    done = subprocess.run([sys.executable, "-m", "modkit", "walk", "quadruped", "--coefficients", "simple",
                           "--duration", "1", "--no-video", "-o", str(out)], capture_output=True, text=True,
                          cwd=tmp_path, env={**os.environ, "MUJOCO_GL": "bogus", "PYTHONPATH": str(REPO)},
                          timeout=120)
    assert done.returncode == 1, done.stderr
    assert "MUJOCO_GL=bogus: MuJoCo could not start this OpenGL backend" in done.stderr
    assert "use MUJOCO_GL=egl" in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()


@pytest.mark.parametrize("command", ["reproduce", "designs"])
def test_an_option_a_command_would_ignore_is_refused(command, tmp_path, capsys):
    """reproduce and designs use the shipped parts only: --catalogue was accepted and ignored
    (issue 32, item 15); now it is bad usage, exit 2, before any work."""
    with pytest.raises(SystemExit) as stop:
        main([command, "--catalogue", str(tmp_path)])
    assert stop.value.code == 2
    assert "unrecognized arguments: --catalogue" in capsys.readouterr().err


def test_a_coefficient_file_whose_name_is_not_utf8_walks_and_is_drawn(tmp_path, capsys):
    """The file's name titles the figures: one that is not UTF-8 made the drawing fail with a
    35-line PIL traceback after the walk (issue 32, item 12)."""
    K = [[-1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    name = os.fsdecode(b"k\xff.json")
    (tmp_path / name).write_text(json.dumps({"k": K, "sigma": 2.0}))
    out = tmp_path / "walk"
    code, err = run(capsys, "walk", "quadruped", "--coefficients", str(tmp_path / name), "--duration", "3",
                    "--no-video", "-q", "-o", str(out))
    assert code == 0, err
    assert json.loads((out / "summary.json").read_text())["coefficients"] == "file k\\udcff.json"
    assert (out / "walk_gait_diagram.png").stat().st_size > 10_000


@pytest.mark.parametrize("diagonal, says", [
    (0.0, "has no 'sigma', and its 'k' gives none (section IV): K: has a zero trace"),
    (-1e-300, "has no 'sigma', and the one its 'k' gives (section IV) is 1.8"),
])
def test_a_coefficient_files_problem_names_the_file(tmp_path, capsys, diagonal, says):
    """A K from which no sigma follows, in a file without 'sigma': the message names the file
    and says the sigma was not in it (issue 32, item 17: "K: has a zero trace", "'sigma' is inf")."""
    path = tmp_path / "k.json"
    path.write_text(json.dumps({"k": [[diagonal if i == j else 0.0 for j in range(4)] for i in range(4)]}))
    # the sigma section IV gives scales with the robot's weight: the yaw-hip quadruped's is 1.8e299
    code, err = run(capsys, "walk", "quadruped_yaw_hip", "--coefficients", str(path), "--duration", "3",
                    "--no-video", "-q", "-o", str(tmp_path / "w"))
    assert code == 1 and err.startswith(f"{path}: {says}"), err
    assert not (tmp_path / "w").exists()


def test_an_output_folder_that_is_a_dangling_link_is_named_so(tmp_path, capsys):
    """-o on a link to nothing said 'File exists' (issue 32, item 17)."""
    link = tmp_path / "out"
    os.symlink(tmp_path / "nowhere", link)
    code, err = run(capsys, "compile", "quadruped", "-o", str(link))
    assert code == 1 and f"{link}: is a link to '{tmp_path / 'nowhere'}', which is not there" in err
    assert link.is_symlink() and not (tmp_path / "nowhere").exists()


@pytest.mark.parametrize("argv", [["parts"], ["designs", "--json"], ["show", "quadruped"]])
def test_a_full_disk_under_stdout_is_one_message_naming_stdout(argv):
    """`modkit parts > /dev/full` named no file (issue 32, item 17)."""
    import subprocess
    import sys

    with open("/dev/full", "w") as full:
        done = subprocess.run([sys.executable, "-m", "modkit", *argv], stdout=full, stderr=subprocess.PIPE,
                              text=True, env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=120)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines() == ["stdout: No space left on device; modkit's output could "
                                                "not be written there"]


def test_a_negative_list_after_an_option_is_its_value(tmp_path, capsys):
    """`--init -6.28,0,0,0` was taken for an option (issue 32, item 17)."""
    out = tmp_path / "w"
    code, err = run(capsys, "walk", "quadruped", "--coefficients", "simple", "--init", "-6.28,0,0,0",
                    "--duration", "2", "--no-video", "-q", "-o", str(out))
    assert code == 0, err
    assert json.loads((out / "summary.json").read_text())["initial_phases"][0] == -6.28


def test_servos_that_never_moved_are_named(tmp_path, capsys):
    """`learn --amplitude 1e-300` listed the servos by index (issue 32, item 17)."""
    # the yaw-hip quadruped: its servos hip_fl.. are the ones that do not move
    code, err = run(capsys, "learn", "quadruped_yaw_hip", "--amplitude", "1e-300", "-q",
                    "-o", str(tmp_path / "l"))
    assert code == 1
    assert "quadruped_yaw_hip's servos hip_fl, hip_fr, hip_rl, hip_rr did not move" in err
    assert "(got [" not in err and "learn --amplitude DEG" in err


@pytest.mark.parametrize("text", [
    "name: q\nroot: *" + "x" * 500_000 + "\n",  # an alias to nothing
    "name: q\nroot: !" + "x" * 500_000 + " body\n",  # a tag of no constructor
])
def test_a_huge_name_yaml_quotes_is_clipped(tmp_path, capsys, text):
    """A 500 kB alias or tag name was quoted whole: a 500 kB message (issue 32, item 16)."""
    design = tmp_path / "huge.yaml"
    design.write_text(text)
    code, err = run(capsys, "validate", str(design))
    assert code == 1 and "x" * 36 + "...'" in err and len(err) < 400, err[:400]


def test_a_long_setting_is_clipped_where_it_is_located(capsys):
    """`--set femur=<1001 characters>`: the location quoted 51 (issue 32, item 16)."""
    family = REPO / "tests" / "data" / "family.yaml"
    code, err = run(capsys, "show", str(family), "--set", "femur=" + "y" * 1001)
    assert code == 1
    where = err.split(": ", 1)[0]
    assert where.startswith("--set femur=y") and len(where) <= len("--set ") + 40, where
