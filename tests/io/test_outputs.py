"""Output folders: nothing modkit writes leaves the folder, no file of the user's is deleted, a
reused folder holds only the new run's files, and a run stopped at any point says so."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from modkit import progress
from modkit.cli import main
from modkit.io import outputs
from modkit.io.outputs import MANIFEST, OutputFolder, OutputRefused

REPO = Path(__file__).resolve().parents[2]
QUICK_WALK = ["--coefficients", "simple", "--duration", "2", "--no-video", "-q"]
# every command that writes, with the options that make it quick; "learn" and "run" twitch
WRITERS = {
    "compile": ["compile", "quadruped"],
    "learn": ["learn", "quadruped", "--cycles", "1", "--no-figures", "-q"],
    "walk": ["walk", "quadruped", *QUICK_WALK],
    "run": ["run", "quadruped", "--duration", "2", "--no-video", "-q"],
    "experiment": ["experiment", "load", "quadruped", "--coefficients", "simple", "--duration", "3",
                   "--at", "1", "--workers", "1", "-q"],
}


def snapshot(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def manifest(folder: Path) -> dict:
    return json.loads((folder / MANIFEST).read_text())


def listed(folder: Path) -> set[str]:
    return {e["path"] for e in manifest(folder)["files"]}


def files_in(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()} - {MANIFEST}


@pytest.mark.parametrize("command", WRITERS)
def test_a_users_file_in_the_output_folder_survives(tmp_path, command, capsys):
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    (out / "notes.txt").write_text("mine")
    (out / "sub" / "data.csv").write_text("1,2")
    before = snapshot(tmp_path)
    assert main([*WRITERS[command], "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "not a folder modkit made" in err and "notes.txt" in err and "--force" in err
    assert snapshot(tmp_path) == before, "a refused command changed something"
    assert main([*WRITERS[command], "-o", str(out), "--force"]) == 0
    assert (out / "notes.txt").read_text() == "mine" and (out / "sub" / "data.csv").read_text() == "1,2"
    assert manifest(out)["status"] == "complete" and "notes.txt" not in listed(out)
    assert files_in(out) == listed(out) | {"notes.txt", "sub/data.csv"}
    # run again over its own output, with the user's files still there: kept again
    assert main([*WRITERS[command], "-o", str(out), "--force"]) == 0
    assert (out / "notes.txt").read_text() == "mine" and (out / "sub" / "data.csv").read_text() == "1,2"


@pytest.mark.parametrize("command", ["compile", "walk"])
def test_a_users_file_inside_modkits_folder_blocks_reuse_and_survives_force(tmp_path, command, capsys):
    out = tmp_path / "out"
    assert main([*WRITERS[command], "-o", str(out)]) == 0
    place = out / ("meshes" if command == "compile" else "")
    (place / "mine.txt").write_text("mine")
    assert main([*WRITERS[command], "-o", str(out)]) == 1
    assert "a folder modkit made, holding files modkit did not write" in capsys.readouterr().err
    assert main([*WRITERS[command], "-o", str(out), "--force"]) == 0
    assert (place / "mine.txt").read_text() == "mine"


def test_a_file_modkit_wrote_and_the_user_changed_is_never_replaced(tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*WRITERS["walk"], "-o", str(out)]) == 0
    (out / "report.md").write_text("my notes on this run")
    for extra in ([], ["--force"]):
        assert main([*WRITERS["walk"], "-o", str(out), *extra]) == 1
        assert "were changed since: report.md" in capsys.readouterr().err
        assert (out / "report.md").read_text() == "my notes on this run"


def test_a_folder_with_any_maps_json_is_not_taken_for_modkits(tmp_path, capsys):
    """It used to be replaced whole, deleting the user's other files."""
    out = tmp_path / "build"
    out.mkdir()
    (out / "maps.json").write_text("{}")
    (out / "thesis.tex").write_text("mine")
    assert main(["compile", "quadruped", "-o", str(out)]) == 1
    assert sorted(p.name for p in out.iterdir()) == ["maps.json", "thesis.tex"]
    assert "not a folder modkit made" in capsys.readouterr().err


def test_a_users_dot_old_folder_beside_the_output_survives(tmp_path):
    out = tmp_path / "build"
    old = tmp_path / ".build.old"
    old.mkdir()
    (old / "keep.txt").write_text("mine")
    assert main(["compile", "quadruped", "-o", str(out)]) == 0
    assert main(["compile", "quadruped", "-o", str(out)]) == 0  # replacing its own output
    assert (old / "keep.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".build.old", "build"]


def test_a_reused_run_folder_holds_only_the_new_runs_files(tmp_path):
    out = tmp_path / "run"
    assert main([*WRITERS["walk"], "-o", str(out)]) == 0
    walked = listed(out)
    assert {"summary.json", "report.md", "walk_gait_diagram.png"} <= walked
    assert main([*WRITERS["learn"], "-o", str(out)]) == 0
    assert files_in(out) == listed(out) and "learning.json" in listed(out)
    assert not (walked - listed(out)) & files_in(out), "an earlier run's file stayed"
    assert manifest(out)["kind"] == "learn"


def test_the_manifest_lists_every_file_with_its_hash_and_the_summary_comes_last(tmp_path):
    out = tmp_path / "run"
    assert main([*WRITERS["run"], "-o", str(out)]) == 0
    doc = manifest(out)
    assert doc["status"] == "complete" and doc["kind"] == "run"
    order = [e["path"] for e in doc["files"]]
    assert order[-1] == "report.md"  # after the summary only the report and its design picture
    assert set(order[order.index("summary.json") + 1:-1]) <= {"design.png"}
    assert {"model/quadruped.xml", "model/maps.json", "learning.json"} <= set(order)
    for e in doc["files"]:
        assert (out / e["path"]).stat().st_size == e["bytes"] and len(e["sha256"]) == 64
    assert json.loads((out / "summary.json").read_text())["status"] == "complete"


def test_output_names_never_leave_the_folder(tmp_path):
    folder = OutputFolder.claim(tmp_path / "out", "test")
    for bad in ("../x", "/etc/x", "a/../../x", "", ".", "a//b", "x\0y", ".modkit-tmp-1", "a" * 300):
        with pytest.raises(ValueError, match="not a relative path of plain names"):
            folder.path_for(bad)
    (tmp_path / "elsewhere").mkdir()
    os.symlink(tmp_path / "elsewhere", tmp_path / "out" / "link")
    with pytest.raises(OutputRefused):
        folder.path_for("link/x.txt")
    folder.finish()
    assert list((tmp_path / "elsewhere").iterdir()) == []


def test_a_manifest_from_a_stranger_cannot_delete_outside_the_folder(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("mine")
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"format": "modkit-manifest/2", "kind": "run",
                                            "files": [{"path": "../victim.txt"}]}))
    for force in (False, True):  # an invalid manifest is not modkit's, and never replaced
        with pytest.raises(OutputRefused, match="holds a modkit-manifest.json that modkit did not"):
            OutputFolder.claim(out, "test", force=force)
    assert victim.read_text() == "mine"


@pytest.mark.parametrize("where", ["out", "n/a/b/out"])
def test_a_failed_compile_write_leaves_nothing(tmp_path, monkeypatch, where):
    """Stopped while writing (here: the third file), a compile removes what it wrote; SIGTERM
    and Ctrl-C arrive as KeyboardInterrupt and end the same way, with their exit codes."""
    from modkit.cli.commands import Interrupted

    real = OutputFolder.write_bytes
    calls = []

    def stopping(self, rel, data):
        calls.append(rel)
        if len(calls) == 3:
            raise Interrupted(signal.SIGTERM)
        return real(self, rel, data)

    monkeypatch.setattr(OutputFolder, "write_bytes", stopping)
    assert main(["compile", "quadruped", "-o", str(tmp_path / where)]) == 143
    assert list(tmp_path.iterdir()) == []  # nor the folders made on the way (issue 32, item 13)


def _start(tmp_path: Path, args: list[str]) -> tuple[subprocess.Popen, Path]:
    out = tmp_path / "run"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "modkit", *args, "-o", str(out)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / MANIFEST).exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    time.sleep(1.0)  # into the walk
    return proc, out


@pytest.mark.parametrize("signum,code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_walk_stopped_by_a_signal_says_so_and_leaves_no_temporary_files(tmp_path, signum, code):
    proc, out = _start(tmp_path, ["walk", "quadruped", "--coefficients", "simple", "--duration",
                                  "600", "--no-video", "-q"])
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert "Traceback" not in err and "interrupted" in err
    assert manifest(out)["status"] == "interrupted"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and "while walking" in summary["failure"]["reason"]
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(outputs.TMP_PREFIX)]


def test_a_walk_whose_robot_falls_exits_1_and_reports_the_fall_not_a_gait(tmp_path, monkeypatch, capsys):
    import functools

    from modkit.sim import runtime, walking

    # any tilt counts as a fall
    monkeypatch.setattr(walking, "RuntimeSettings", functools.partial(runtime.RuntimeSettings,
                                                                      fall_tilt=1e-4))
    out = tmp_path / "run"
    assert main([*WRITERS["walk"], "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "the walk failed" in err and "fell over" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "fell over" in summary["failure"]["reason"]
    assert summary["failure"]["time"] < 2.0 and "gait" not in summary and "speed" not in summary
    report = (out / "report.md").read_text()
    assert "## The walk failed" in report and "What emerged" not in report
    assert manifest(out)["status"] == "failed"


def test_a_walk_that_never_lifts_a_foot_or_leans_over_fails():
    import numpy as np

    from modkit.sim.walking import WalkRecord, WalkSettings, WalkSummary, walk_failure

    t = np.arange(1, 501) * 0.02
    summary = WalkSummary("(R1)(L1)", (("R1",), ("L1",)), 1.0, 0.0, 1.0, 0.0,
                          {"R1": 0.6, "L1": 0.6}, 1.0, {"R1": 0.0, "L1": 0.0})
    stepping = np.where((np.arange(500)[:, None] + [0, 25]) % 50 < 30, 5.0, 0.0)
    record = lambda tilt, forces: WalkRecord(
        "biped", "learned", ("R1", "L1"), None, 1.0, np.zeros(2), t, np.zeros((500, 2)), forces,
        np.zeros((500, 3)), np.zeros(500), np.array([1.0, 0, 0]), WalkSettings(),
        tilt=np.full(500, np.radians(tilt)))
    assert "no foot lifted off the ground after 2.0 s" in walk_failure(record(0.0, np.ones((500, 2))),
                                                                       summary)
    assert "leaned 31 degrees" in walk_failure(record(31.0, stepping), summary)
    assert walk_failure(record(10.0, stepping), summary) is None


def test_reproduce_refuses_a_folder_of_the_users_before_any_work(tmp_path, capsys):
    (tmp_path / "paper.tex").write_text("mine")
    assert main(["reproduce", "-o", str(tmp_path / "reproduction.md")]) == 1
    assert progress.stage_times() == [], "it twitched or walked before it checked the folder"
    assert "not a folder modkit made" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["paper.tex"]


def test_a_run_whose_robot_falls_while_twitching_says_so(tmp_path, capsys, monkeypatch):
    """Two legs side by side: the robot tips over as soon as a servo twitches (the static
    analysis, which refuses it before it twitches, is let pass to see the fall)."""
    from conftest import with_second_leg

    import modkit.assembly.stability

    monkeypatch.setattr(modkit.assembly.stability, "stability_problem", lambda *a, **k: None)
    design = tmp_path / "biped.yaml"
    design.write_text(with_second_leg().replace("name: probe", "name: biped"))
    out = tmp_path / "run"
    assert main(["run", str(design), "--no-video", "-q", "-o", str(out)]) == 1
    assert "learning by twitching failed" in capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "fell over" in summary["failure"]["reason"]
    assert summary["failure"]["time"] > 0 and manifest(out)["status"] == "failed"


def test_a_video_that_was_never_made_is_not_listed_and_a_users_file_there_survives(tmp_path,
                                                                                   monkeypatch):
    from modkit.report import video

    def no_gl(*args, **kwargs):
        raise video.NoVideo("no OpenGL here")

    monkeypatch.setattr(video, "render_walk", no_gl)
    out = tmp_path / "run"
    walk = ["walk", "quadruped", "--coefficients", "simple", "--duration", "2", "-q", "-o", str(out)]
    assert main(walk) == 0
    assert "walk.mp4" not in listed(out)
    (out / "walk.mp4").write_text("my own video")
    assert main([*walk, "--force"]) == 0
    assert (out / "walk.mp4").read_text() == "my own video"


def test_a_listed_file_behind_a_link_is_never_deleted(tmp_path, capsys):
    """A manifest from a stranger naming a file, with its right hash, behind a linked folder."""
    import hashlib

    outside = tmp_path / "outside"
    outside.mkdir()
    secret = outside / "secret.txt"
    secret.write_text("mine")
    out = tmp_path / "out"
    out.mkdir()
    os.symlink(outside, out / "link")
    st = secret.stat()
    entry = {"path": "link/secret.txt", "bytes": 4, "sha256": hashlib.sha256(b"mine").hexdigest(),
             "inode": st.st_ino, "mtime_ns": st.st_mtime_ns}
    (out / MANIFEST).write_text(json.dumps({"format": "modkit-manifest/2", "kind": "compile",
                                            "status": "complete", "files": [entry]}))
    assert main(["compile", "quadruped", "-o", str(out), "--force"]) == 1
    assert "changed since: link/secret.txt" in capsys.readouterr().err
    assert secret.read_text() == "mine"


def test_nothing_is_made_through_a_linked_folder(tmp_path, capsys):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    os.symlink(elsewhere, out / "model")
    assert main(["run", "quadruped", "--duration", "2", "--no-video", "-q", "-o", str(out),
                 "--force"]) == 1
    assert "which is not a folder of modkit's (a link or a file)" in capsys.readouterr().err
    assert list(elsewhere.iterdir()) == []


def test_a_failed_compile_keeps_the_previous_compile(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert main(["compile", "quadruped", "-o", str(out)]) == 0
    before = snapshot(out)
    real = OutputFolder.write_bytes

    def failing(self, rel, data):
        if rel.endswith(".urdf"):
            raise OSError(28, "No space left on device")
        return real(self, rel, data)

    monkeypatch.setattr(OutputFolder, "write_bytes", failing)
    assert main(["compile", "quadruped", "-o", str(out)]) == 1
    assert snapshot(out) == before


def test_outputs_are_ordinary_files_and_names_up_to_the_limits_fit(tmp_path):
    """Files get the umask's mode, not mkstemp's 0600; a part and a body of 64 characters each
    make a mesh file name that fits."""
    parts = tmp_path / "parts"
    shutil.copytree(REPO / "parts", parts)
    long_part, long_body = "h" * 64, "m" * 64
    text = (parts / "hub.yaml").read_text().replace("name: hub", f"name: {long_part}")
    (parts / "hub.yaml").write_text(text.replace("  main:", f"  {long_body}:", 1)
                                    .replace("body: main", f"body: {long_body}"))
    design = tmp_path / "d.yaml"
    from conftest import LEG

    design.write_text(LEG.replace(": hub\n", f": {long_part}\n"))
    out = tmp_path / "out"
    assert main(["compile", str(design), "-o", str(out), "--catalogue", str(parts)]) == 0
    assert (out / "meshes" / f"{long_part}.{long_body}.stl").is_file()
    mask = os.umask(0)
    os.umask(mask)
    assert {p.stat().st_mode & 0o777 for p in out.rglob("*") if p.is_file()} == {0o666 & ~mask}


def test_two_modkits_never_write_into_one_folder_at_once(tmp_path, capsys):
    out = tmp_path / "out"
    with OutputFolder.claim(out, "compile"):
        assert main(["compile", "quadruped", "-o", str(out)]) == 1
        assert "another modkit is writing into this folder now" in capsys.readouterr().err
    assert main(["compile", "quadruped", "-o", str(out)]) == 0


def test_another_commands_folder_is_replaced_only_with_force(tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*WRITERS["walk"], "-o", str(out)]) == 0
    assert main(["compile", "quadruped", "-o", str(out)]) == 1
    assert "holds the output of `modkit walk`" in capsys.readouterr().err
    assert main(["compile", "quadruped", "-o", str(out), "--force"]) == 0
    assert manifest(out)["kind"] == "compile" and not (out / "summary.json").exists()


def _forged(folder: Path, kind: str, files: list[Path], identity: bool = False) -> None:
    """A manifest written by hand, listing ``files`` with their true size and SHA-256 (and, with
    ``identity``, an inode and time that are not theirs)."""
    import hashlib

    entries = [{"path": f.name, "bytes": f.stat().st_size,
                "sha256": hashlib.sha256(f.read_bytes()).hexdigest(),
                **({"inode": f.stat().st_ino + 1, "mtime_ns": 0} if identity else {})} for f in files]
    (folder / MANIFEST).write_text(json.dumps({"format": "modkit-manifest/2" if identity else
                                               "modkit-manifest/1", "kind": kind, "status": "complete",
                                               "files": entries}))


WALK_1S = ["walk", "quadruped", "--coefficients", "simple", "--duration", "1", "--no-video", "-q"]


@pytest.mark.parametrize("kind, command", [
    ("walk", WALK_1S), ("walk", [*WALK_1S, "--force"]),
    ("compile", ["compile", "quadruped", "--no-picture", "-q", "--force"])])
@pytest.mark.parametrize("identity", [False, True], ids=["format-1", "format-2"])
def test_a_forged_manifest_deletes_nothing(tmp_path, capsys, kind, command, identity):
    """A folder holding the user's thesis.tex and a manifest that lists it with its true size and
    hash (as an older modkit's did, or the current format with an inode and time made up): the
    command is refused before any work, and the thesis is kept."""
    out = tmp_path / "o"
    out.mkdir()
    thesis = out / "thesis.tex"
    thesis.write_text("\\documentclass{article} years of work")
    _forged(out, kind, [thesis], identity)
    assert main([*command, "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert ("not the ones modkit wrote here" if identity else "an older modkit wrote") in err
    assert thesis.read_text() == "\\documentclass{article} years of work"
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "thesis.tex"]


def test_a_copied_run_folder_is_not_modkits_to_replace(tmp_path, capsys):
    """A run folder copied elsewhere (``cp -r``: the same content, other files) is refused, its
    files kept; the folder modkit wrote is replaced as always."""
    import shutil

    out = tmp_path / "run"
    assert main([*WALK_1S, "-o", str(out)]) == 0
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    assert main([*WALK_1S, "-o", str(copy)]) == 1
    assert "copied from elsewhere" in capsys.readouterr().err
    assert (copy / "summary.json").read_bytes() == (out / "summary.json").read_bytes()
    assert main([*WALK_1S, "-o", str(out)]) == 0


@pytest.mark.parametrize("name, text", [(".modkit-tmp-draft.md", "my draft"),
                                        (".modkit-lock", "my notes on locking")])
def test_a_users_file_with_a_reserved_name_is_never_deleted(tmp_path, capsys, name, text):
    """A user's file named like modkit's temporary files or its lock, in a folder modkit made:
    the next run refuses the folder (it is not modkit's), and with --force writes beside it, or,
    for a lock that is not modkit's, refuses still; the file is kept either way (issue 32, item 4)."""
    out = tmp_path / "run"
    assert main([*WALK_1S, "-o", str(out)]) == 0
    mine = out / name
    mine.write_text(text)
    assert main([*WALK_1S, "-o", str(out)]) == 1
    assert name in capsys.readouterr().err
    assert main([*WALK_1S, "-o", str(out), "--force"]) == (1 if name == ".modkit-lock" else 0)
    assert mine.read_text() == text


def test_modkits_own_leftovers_are_still_removed(tmp_path):
    """What a hard stop leaves (a temporary file named as mkstemp names them, an empty or
    modkit's own lock) is modkit's, removed by the next run, which then writes as always."""
    from modkit.io.outputs import LOCK, is_temporary

    out = tmp_path / "run"
    assert main([*WALK_1S, "-o", str(out)]) == 0
    leftover = out / ".modkit-tmp-ab12_xyz.png"
    leftover.write_bytes(b"half a figure")
    (out / LOCK).write_bytes(b"")
    assert is_temporary(leftover.name) and not is_temporary(".modkit-tmp-draft.md")
    assert main([*WALK_1S, "-o", str(out)]) == 0
    assert not leftover.exists() and not (out / LOCK).exists()
    assert manifest(out)["status"] == "complete"


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_compile_stopped_while_its_libraries_load_is_interrupted(tmp_path, signum):
    """A signal at any moment of a compile's first second, while trimesh and MuJoCo load
    (trimesh swallowed a Ctrl-C there and the compile ran on to exit 0; a SIGTERM failed
    MuJoCo's import; MuJoCo's bindings lost it, or made a TypeError of it: exit 0, exit 70): the
    command is interrupted, says so in one line, and leaves nothing, or, where the signal came
    after the compile had put its output in place (it takes about 0.7 s), that output whole
    (issue 32, item 8). Offsets from the start, spread by a seeded draw."""
    import random

    rng = random.Random(int(signum))
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    for at in sorted(rng.uniform(0.1, 0.8) for _ in range(6)):
        out = tmp_path / f"at-{at:.3f}"
        proc = subprocess.Popen([sys.executable, "-m", "modkit", "compile", "quadruped", "-o", str(out)],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(at)
        if proc.poll() is not None:  # it had ended before the signal: nothing to interrupt
            assert proc.returncode == 0 and manifest(out)["status"] == "complete", at
            continue
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=60)
        if proc.returncode == 0:  # the signal came after Python's last step: the compile had ended
            assert manifest(out)["status"] == "complete", at  # (a lost one mid-compile exits 128 + s)
            continue
        # killed by the signal before Python could handle it counts too: a shell shows 128 + signal
        assert proc.returncode in (128 + signum, -signum), (at, proc.returncode, err)
        assert "Traceback" not in err, (at, err)
        if out.exists():  # the signal came once the output was in place: it is whole, and kept
            assert manifest(out)["status"] == "complete" and (out / "quadruped.urdf").is_file(), at
            assert proc.returncode == -signum or "interrupted" in err, (at, err)  # -signum: as it exited


@pytest.mark.parametrize("command, name", [
    (WALK_1S, "report.md"), (WALK_1S, "summary.json"),
    (["learn", "quadruped", "--cycles", "1", "--no-figures", "-q"], "learning.json"),
    (["compile", "quadruped", "-q"], "quadruped.urdf")])
def test_force_beside_a_users_file_of_modkits_name_is_refused_before_any_work(tmp_path, capsys,
                                                                            command, name):
    """--force writes beside a user's files, never over them: one with the name of a file the
    command writes is refused at once, not after the whole walk (issue 32, item 17)."""
    out = tmp_path / "o"
    out.mkdir()
    (out / name).write_text("mine")
    assert main([*command, "-o", str(out), "--force"]) == 1
    err = capsys.readouterr().err
    assert f"{name}: modkit writes a file of this name here, and the one there is not modkit's" in err
    assert "twitching" not in err and "walking" not in err  # nothing ran
    assert sorted(p.name for p in out.iterdir()) == [name] and (out / name).read_text() == "mine"


def test_a_signal_as_a_temporary_file_is_made_leaves_no_file_behind(tmp_path, monkeypatch):
    """Ctrl-C between the temporary file's making and its naming left it behind (in CI-like
    runs: ``meshes/.modkit-tmp-*.stl`` in a compile's folder said to be 'as it was'): the making
    holds the signal, and the file is removed when it is raised."""
    import tempfile as tempfiles

    from modkit.io.outputs import atomic_path

    made = tempfiles.mkstemp

    def interrupted_mkstemp(*args, **kwargs):
        fd, name = made(*args, **kwargs)
        signal.raise_signal(signal.SIGINT)  # Python's own handler: a KeyboardInterrupt, here or later
        return fd, name

    monkeypatch.setattr(tempfiles, "mkstemp", interrupted_mkstemp)
    target = tmp_path / "figure.png"
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"never")
    assert list(tmp_path.iterdir()) == []
