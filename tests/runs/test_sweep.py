"""modkit sweep: a family over a grid of settings and seeds, run on local processes and on a real
local Ray instance, gives one table, byte for byte; a sweep run again runs only what is missing,
an interrupted one goes on where it stopped, and a changed design runs again."""

from __future__ import annotations

import csv
import json
import math
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from conftest import REPO

from modkit.cli import main
from modkit.digest import digest
from modkit.errors import DesignError
from modkit.runs.executor import ExecutorError, ProcessExecutor, RayExecutor
from modkit.runs.sweep import (
    COLUMNS,
    RunSettings,
    Sweep,
    plan,
    run_record,
    run_sweep,
    saved_runs,
    table_jsonl,
)

SETTINGS = RunSettings(duration=3.0, cycles=1)  # a twitch cycle per direction, a 3 s walk: ~1 s a run
GRID = (("femur", ("beam_80", "beam_40")),)  # given out of order: the table sorts them


def family_text(name: str = "quad_${femur}") -> str:
    """The shipped yaw-hip quadruped (the quadruped as built has no femur, only a 40 mm shin) as
    a family of one parameter, its femur."""
    shipped = (REPO / "designs" / "quadruped_yaw_hip.yaml").read_text()
    text = shipped.replace("name: quadruped_yaw_hip\n", f"name: {name}\nparameters:\n  femur: "
                           "{type: string, default: beam_40, values: [beam_40, beam_80]}\n", 1)
    family = text.replace("femur: beam_40", "femur: ${femur}")
    assert shipped != text != family, "the design no longer has the name and femur replaced here"
    return family


@pytest.fixture(scope="module")
def family(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("family") / "quadfam.yaml"
    path.write_text(family_text())
    return path


@pytest.fixture(scope="module")
def pooled(family, tmp_path_factory):
    """The sweep of 2 femurs x 2 seeds on a pool of 2 processes."""
    folder = tmp_path_factory.mktemp("pool") / "out"
    return run_sweep(Sweep(family, GRID, 2, SETTINGS), folder, ProcessExecutor(2))


@pytest.fixture(scope="module")
def ray_session():
    """One local Ray instance of 2 CPUs for the module's tests (it takes seconds to start)."""
    ray = pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_a_sweep_gives_its_table_in_order_with_every_column(pooled):
    folder = pooled.folder
    assert (pooled.runs, pooled.done_before, pooled.ran) == (4, 0, 4)
    with open(folder / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["femur", *COLUMNS]
    assert [(r["femur"], r["seed"]) for r in rows] == [("beam_40", "0"), ("beam_40", "1"),
                                                      ("beam_80", "0"), ("beam_80", "1")]
    lines = [json.loads(line) for line in (folder / "sweep.jsonl").read_text().splitlines()]
    assert [list(line) for line in lines] == [["femur", *COLUMNS]] * 4
    for row in lines:
        assert row["failure"] is None and row["fell"] is False and row["gait"].startswith("(")
        assert row["design"] == f"quad_{row['femur']}" and row["python"] and row["mujoco"]
        assert 0 < row["forward_speed"] < 0.2 and math.isfinite(row["crab_angle"])
        assert abs(row["walked"] - SETTINGS.duration) < 1e-6
    assert lines[0]["forward_speed"] != lines[1]["forward_speed"]  # the seed reaches the noise
    assert len({row["key"] for row in lines}) == 4
    assert set(saved_runs(folder)) == {row["key"] for row in lines}
    report = (folder / "sweep.md").read_text()
    assert "| femur | seed | gait |" in report and report.count("](runs/") == 4
    for name in ("sweep_forward_speed.png", "sweep_gait_map.png"):
        assert (folder / name).stat().st_size > 10_000 and f"]({name})" in report
    assert "compile" in (folder / "timing.csv").read_text().splitlines()[0]


def test_the_pool_yields_every_result_with_its_index_and_raises_a_tasks_error():
    tasks = [4.0, 9.0, 16.0, 25.0]
    for executor in (ProcessExecutor(1), ProcessExecutor(2)):
        assert dict(executor.map(math.sqrt, tasks)) == {0: 2.0, 1: 3.0, 2: 4.0, 3: 5.0}
        with pytest.raises(ValueError, match="math domain error"):
            list(executor.map(math.sqrt, [1.0, -1.0, 4.0]))


def test_a_run_travels_with_its_design_and_catalogue(family):
    run = plan(Sweep(family, GRID, 1, SETTINGS))[0]
    copy = pickle.loads(pickle.dumps(run))
    assert copy.key == run.key and copy.request.design == run.request.design
    assert digest(copy.request.catalogue) == digest(run.request.catalogue)
    assert copy.request.design.parameters == (("femur", "beam_40"),)


def test_a_random_start_is_drawn_from_the_seed(family):
    random = plan(Sweep(family, (), 1, RunSettings(duration=3.0, cycles=1, kind="random")))[0]
    zero = plan(Sweep(family, (), 1, SETTINGS))[0]
    assert random.request.start == "random" and zero.request.start == "zero" and random.key != zero.key
    a, b = run_record(random)["row"], run_record(zero)["row"]
    assert a["sigma"] == b["sigma"]  # the same twitches
    assert a["forward_speed"] != b["forward_speed"]  # another walk


def test_a_rerun_runs_only_what_is_missing_and_a_changed_design_runs_again(pooled, family, tmp_path):
    folder = tmp_path / "again"  # its own folder (a copy of pooled's is not modkit's to resume)
    run_sweep(Sweep(family, GRID, 2, SETTINGS), folder, ProcessExecutor(2))
    again = run_sweep(Sweep(family, GRID, 2, SETTINGS), folder, ProcessExecutor(2))
    assert (again.done_before, again.ran) == (4, 0)
    assert (folder / "sweep.csv").read_bytes() == (pooled.folder / "sweep.csv").read_bytes()
    changed = folder.parent / "changed.yaml"
    changed.write_text(family_text("quad2_${femur}"))
    only_40 = (("femur", ("beam_40",)),)
    redone = run_sweep(Sweep(changed, only_40, 2, SETTINGS), folder, ProcessExecutor(2))
    assert (redone.runs, redone.done_before, redone.ran) == (2, 0, 2)
    assert {r["design"] for r in redone.rows} == {"quad2_beam_40"}
    assert len(saved_runs(folder)) == 6  # the first sweep's records are kept


def test_an_interrupted_sweep_goes_on_where_it_stopped(family, tmp_path, capsys):
    out = tmp_path / "stopped"
    command = ["sweep", str(family), "--seeds", "4", "--duration", "3", "--cycles", "1", "-o", str(out),
               "--workers", "2"]
    child = subprocess.Popen([sys.executable, "-m", "modkit", *command], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not saved_runs(out) and time.monotonic() < deadline and child.poll() is None:  # a whole record
        time.sleep(0.02)
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=30)
    saved = len(saved_runs(out))
    assert child.returncode == 130, err
    assert 1 <= saved < 4
    assert f"{saved} of 4 runs are saved in {out}; the same command again runs the other {4 - saved}" in err
    assert json.loads((out / "modkit-manifest.json").read_text())["status"] == "interrupted"
    assert main([*command, "--json"]) == 0
    done = json.loads(capsys.readouterr().out)
    assert (done["runs"], done["done_before"], done["ran"]) == (4, saved, 4 - saved)
    assert len((out / "sweep.jsonl").read_text().splitlines()) == 4


@pytest.mark.parametrize("options, message", [
    (["--set", "femur"], "expected NAME=VALUE[,VALUE...], as in --set legs=4,6,8, not 'femur'"),
    (["--set", "femur=beam_40,,beam_80"], "expected NAME=VALUE[,VALUE...]"),
    (["--set", "femur=beam_40", "--set", "femur=beam_80"], "parameter 'femur' is set twice"),
    (["--set", "femur=beam_40,beam_40"], "gives 'beam_40' more than once"),
    (["--set", "seed=1,2"], "is the name of one of the table's own columns"),
    (["--set", "femur=beam_99"], "beam_99"),
    (["--metric", "speed"], "--metric 'speed': not a metric of the table; one of forward_speed"),
])
def test_bad_sweep_options_are_one_message(family, tmp_path, capsys, options, message):
    assert main(["sweep", str(family), "-o", str(tmp_path / "bad"), "-q", *options]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "bad").exists()  # refused before anything is written


def test_ray_missing_is_one_line_with_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    with pytest.raises(ExecutorError, match=r"pip install 'modkit\[cluster\]'"):
        RayExecutor(2)


def test_a_ray_address_where_no_cluster_answers_is_refused_before_anything(family, tmp_path, capsys):
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    out = tmp_path / "out"
    assert main(["sweep", str(family), "-o", str(out), "-q", "--ray-address", "127.0.0.1:1"]) == 1
    assert "--ray-address 127.0.0.1:1: no Ray cluster answers there" in capsys.readouterr().err
    assert not out.exists()


@pytest.fixture
def silent_and_http_ports():
    """Two listeners on this machine that are not Ray: one that accepts and says nothing, and a
    web server."""
    import http.server
    import socket
    import threading

    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    silent.listen()
    web = http.server.HTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    threading.Thread(target=web.serve_forever, daemon=True).start()
    yield silent.getsockname()[1], web.server_address[1]
    web.shutdown()
    silent.close()


def test_a_ray_address_that_is_not_ray_is_refused_not_waited_on(family, tmp_path, capsys, monkeypatch,
                                                                silent_and_http_ports):
    """A TCP listener or a web server at --ray-address made ray.init wait for good, deaf to
    Ctrl-C (issue 32, item 3); the probe asks for an HTTP/2 answer, as Ray's gRPC server gives."""
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    from modkit.runs import executor

    monkeypatch.setattr(executor, "CONNECT_TIMEOUT", 0.5)
    silent, web = silent_and_http_ports
    for port, why in ((silent, "timed out"), (web, "something answers there, but not as Ray's gRPC")):
        out = tmp_path / str(port)
        assert main(["sweep", str(family), "-o", str(out), "-q", "--ray-address", f"127.0.0.1:{port}"]) == 1
        err = capsys.readouterr().err
        assert f"--ray-address 127.0.0.1:{port}: no Ray cluster answers there ({why}" in err
        assert not out.exists()


@pytest.mark.parametrize("address, says", [
    (":6379", "expected HOST:PORT"), ("localhost:-1", "expected HOST:PORT"),
    ("h" * 300 + ":6379", "expected HOST:PORT"), ("[::1]:1", "no Ray cluster answers there"),
    ("a" * 70 + ".example:1", "no Ray cluster answers there (encoding with 'idna' codec failed"),
])
def test_a_ray_address_of_no_form_ray_takes_is_one_message(family, tmp_path, capsys, address, says):
    """Ray's own traceback, an internal error (idna) or a hang before (issue 32, items 3 and 11)."""
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    assert main(["sweep", str(family), "-o", str(tmp_path / "o"), "-q", "--ray-address", address]) == 1
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err and len(err) < 400, err


def test_sigterm_under_ray_interrupts_the_sweep_and_leaves_nothing_behind(family, tmp_path):
    """ray.init took SIGTERM over: exit 1 or SIGABRT, the manifest 'failed', workers left
    (issue 32, item 9); and each --ray left a session folder in /tmp/ray (item 7)."""
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    sessions = Path(tempfile.gettempdir()) / "ray"
    before = set(sessions.glob("session_2*")) if sessions.exists() else set()
    ours_before = set(Path(tempfile.gettempdir()).glob("modkit-ray-*"))
    out = tmp_path / "stopped"
    child = subprocess.Popen([sys.executable, "-m", "modkit", "sweep", str(family), "--seeds", "6",
                              "--duration", "3", "--cycles", "1", "-o", str(out), "--ray", "--workers", "1"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env={**os.environ, "PYTHONPATH": str(REPO)})
    deadline = time.monotonic() + 120
    while not saved_runs(out) and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.05)
    child.send_signal(signal.SIGTERM)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 143, err
    assert json.loads((out / "modkit-manifest.json").read_text())["status"] == "interrupted"
    time.sleep(1.0)  # Ray's workers end as their raylet does
    left = subprocess.run(["pgrep", "-g", str(child.pid)], capture_output=True, text=True)  # its group
    assert left.stdout.strip() == "", left.stdout  # no raylet, agent or ray::IDLE worker
    after = set(sessions.glob("session_2*")) if sessions.exists() else set()
    assert after == before and set(Path(tempfile.gettempdir()).glob("modkit-ray-*")) == ours_before


# Ray last: a pool forked from a process that holds a Ray session could inherit its threads


def test_the_pool_and_a_real_local_ray_give_identical_tables(pooled, family, ray_session, tmp_path):
    executor = RayExecutor(2)
    outcome = run_sweep(Sweep(family, GRID, 2, SETTINGS), tmp_path / "ray", executor)
    assert ray_session.is_initialized()  # a Ray started by the caller is left running
    assert outcome.ran == 4 and executor.name.startswith("Ray (local")
    for table in ("sweep.csv", "sweep.jsonl"):
        assert (tmp_path / "ray" / table).read_bytes() == (pooled.folder / table).read_bytes()


def test_ray_yields_every_result_with_its_index_and_raises_a_tasks_error(ray_session):
    executor = RayExecutor(2)
    assert dict(executor.map(math.sqrt, [4.0, 9.0, 16.0, 25.0])) == {0: 2.0, 1: 3.0, 2: 4.0, 3: 5.0}
    with pytest.raises(ValueError, match="math domain error"):  # the task's own error, not Ray's
        list(executor.map(math.sqrt, [1.0, -1.0, 4.0]))


def test_json_lines_keep_the_table_s_column_order_whatever_order_a_record_was_saved_in():
    rows = [{"b": 2, "a": 1, "seed": 0}, {"a": 3, "seed": 1, "b": 4}]
    lines = table_jsonl(rows, ("a", "b", "seed")).splitlines()
    assert lines == ['{"a": 1, "b": 2, "seed": 0}', '{"a": 3, "b": 4, "seed": 1}']


def test_a_run_s_folder_is_one_command_away():
    from modkit.report.sweep_report import run_commands

    row = {"pairs": 5, "femur": "beam_80", "seed": 2}
    doc = {"family": "designs/families/legged.yaml",
           "settings": {"kind": "run", "cycles": 5, "duration": 60.0}}
    assert run_commands(doc, row, ("pairs", "femur")) == [
        "modkit run designs/families/legged.yaml --set pairs=5 --set femur=beam_80 --seed 2 --duration 60 "
        "-o runs/legged_pairs-5_femur-beam_80_seed-2"]
    doc["settings"].update(kind="random", cycles=1)
    learn_cmd, walk_cmd = run_commands(doc, row, ("pairs", "femur"))
    assert learn_cmd.startswith("modkit learn ") and "--cycles 1 " in learn_cmd
    assert "--init random" in walk_cmd
    assert "--coefficients runs/legged_pairs-5_femur-beam_80_seed-2_learning/learning.json" in walk_cmd


def test_a_grid_of_bad_values_is_refused_after_one_resolve_per_value(monkeypatch):
    """200 x 20 settings whose 20 are all out of range: refused with one problem per bad value,
    after 220 resolves, not the 4,000 of every combination (issue 32, item 6)."""
    from modkit.runs import sweep as sweeps

    calls = []
    real = sweeps.resolve
    monkeypatch.setattr(sweeps, "resolve", lambda family, settings: calls.append(1) or real(family, settings))
    grid = (("scale", tuple(f"{0.5 + i / 1e4:g}" for i in range(200))),
            ("cells", tuple(str(c) for c in range(3, 23))))
    with pytest.raises(DesignError) as refused:
        plan(Sweep(REPO / "tests" / "data" / "family.yaml", grid, 1, SETTINGS))
    assert len(calls) == 220
    assert sorted(p.subject for p in refused.value.problems) == ["cells"] * 20
    assert all("outside its range, 1 to 2" in p.message for p in refused.value.problems)


@pytest.mark.parametrize("field, value", [("wall", [1, 2, 3]), ("row.forward_speed", "fast"),
                                          ("row.seed", None), ("simulated", {"walking": "long"})])
def test_a_record_of_the_wrong_types_is_run_again(family, tmp_path, field, value):
    """A saved record edited, its manifest made to match (as only someone who can write the
    folder can): it is no record, and its run runs again (issue 32, item 11: exit 70)."""
    import hashlib

    out = tmp_path / "s"
    command = ["sweep", str(family), "--set", "femur=beam_40", "--seeds", "1", "--duration", "3",
               "--cycles", "1", "-o", str(out), "-q", "--workers", "1"]
    assert main(command) == 0
    (key, saved), = saved_runs(out).items()
    record = json.loads(saved.data)
    if field.startswith("row."):
        record["row"][field[4:]] = value
    else:
        record[field] = value
    path = out / saved.name
    path.write_text(json.dumps(record))
    manifest = json.loads((out / "modkit-manifest.json").read_text())
    entry = next(e for e in manifest["files"] if e["path"] == saved.name)
    st = path.stat()
    entry.update(bytes=st.st_size, sha256=hashlib.sha256(path.read_bytes()).hexdigest(), inode=st.st_ino,
                 mtime_ns=st.st_mtime_ns)
    (out / "modkit-manifest.json").write_text(json.dumps(manifest))
    assert saved_runs(out) == {}
    assert main([*command, "--json"]) == 0
    assert key in saved_runs(out)
