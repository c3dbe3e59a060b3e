"""Figures drawn by a second process: the same files as drawn here, in the manifest before they
appear, nothing left behind when a job fails or the run ends early."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from modkit.io.outputs import TMP_PREFIX, OutputFolder
from modkit.report import drawing_process
from modkit.report.background import Drawing, DrawingError, DrawingProcess


def temporaries(folder) -> list[str]:
    return [p.name for p in folder.iterdir() if p.name.startswith(TMP_PREFIX)]


def draw(tmp_path, name, background, short_walk):
    with OutputFolder.claim(tmp_path / name, "run") as folder, Drawing(folder, background) as drawing:
        paths = drawing.result(drawing.submit("walk figures", *short_walk))
        listed = set(folder._entries)
    return folder.path, paths, listed


def test_a_second_process_draws_the_same_files_and_the_manifest_names_them(tmp_path, short_walk):
    here, here_paths, _ = draw(tmp_path, "here", False, short_walk)
    there, there_paths, listed = draw(tmp_path, "there", True, short_walk)
    assert [p.name for p in there_paths] == [p.name for p in here_paths] and len(there_paths) == 4
    for a, b in zip(here_paths, there_paths):
        assert b.parent == there and a.read_bytes() == b.read_bytes()
    assert {p.name for p in there_paths} <= listed
    assert temporaries(there) == []


def test_a_failed_job_raises_with_its_reason_and_leaves_no_file(tmp_path, short_walk):
    record, summary, feet = short_walk
    with OutputFolder.claim(tmp_path / "run", "run") as folder, Drawing(folder, True) as drawing:
        pending = drawing.submit("walk figures", record, "no summary", feet)  # not one: it fails
        with pytest.raises(DrawingError, match="walk figures"):
            drawing.result(pending)
        # the process goes on serving after a failed job
        assert len(drawing.result(drawing.submit("walk figures", *short_walk))) == 4
    assert temporaries(folder.path) == []


def test_processes_started_before_the_folder_draw_its_jobs_and_end_with_it(tmp_path, short_walk):
    with DrawingProcess(background=True) as started:
        drawer = started.drawer
        with OutputFolder.claim(tmp_path / "run", "run") as folder, \
                Drawing(folder, started=started) as drawing:
            assert drawing.background and started.drawer is None  # the Drawing took it over
            paths = drawing.result(drawing.submit("walk figures", *short_walk))
        assert drawer.ended  # the Drawing ended it with its folder
    assert [p.name for p in paths] == [p.name for p in draw(tmp_path, "here", False, short_walk)[1]]
    with DrawingProcess(background=True) as unused:  # a design refused before its folder
        drawer = unused.drawer
    assert drawer.ended and unused.drawer is None


def test_files_drawn_but_never_placed_are_removed_when_the_run_ends(tmp_path, short_walk):
    with OutputFolder.claim(tmp_path / "run", "run") as folder, Drawing(folder, True) as drawing:
        pending = drawing.submit("walk figures", *short_walk)
        pending.ready.wait(60)
    assert temporaries(folder.path) == [] and not list(folder.path.glob("walk_*.png"))


def test_only_a_temporary_file_of_modkit_beside_the_output_is_placed(tmp_path):
    with OutputFolder.claim(tmp_path / "run", "run") as folder:
        mine = folder.path / "notes.txt"
        mine.write_text("the user's")
        with pytest.raises(ValueError, match="not a temporary file"):
            folder.place("walk_path.png", mine)
        assert mine.read_text() == "the user's"


def test_messages_cut_from_bytes_as_they_come_are_the_messages_sent():
    sent = [("job", 0, "/tmp/run", "walk figures", b"\x00" * 70_000), ("waiting",), (3, "done", [], {})]
    data = b"".join(drawing_process.message(m) for m in sent)
    for piece in (1, 7, 4096, len(data)):
        messages = drawing_process.Messages()
        got = [m for i in range(0, len(data), piece) for m in messages.feed(data[i:i + piece])]
        assert got == sent and not messages.buffer


def workers_of(drawing: Drawing) -> list[int]:
    """The process ids of the drawing process's workers, once it has forked them all."""
    pid = drawing._drawer.process.pid
    expected = max(1, min(drawing_process.cores(), drawing_process.MAX_WORKERS))
    for _ in range(1200):  # it forks them once its imports are done (0.6 s)
        children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
        if len(children) == expected:
            return [int(c) for c in children]
        time.sleep(0.05)
    raise AssertionError(f"the drawing process has {children}, not {expected} workers")


def killed(pid: int) -> None:
    """Kill a worker and wait until the drawing process has seen it end (and reaped it)."""
    os.kill(pid, signal.SIGKILL)
    for _ in range(600):
        if not Path(f"/proc/{pid}").exists():
            return
        time.sleep(0.05)
    raise AssertionError(f"worker {pid} was not reaped")


def test_a_lost_worker_leaves_the_others_drawing_and_the_last_one_lost_ends_the_process(tmp_path,
                                                                                        short_walk):
    with OutputFolder.claim(tmp_path / "run", "run") as folder, Drawing(folder, True) as drawing:
        first, *others = workers_of(drawing)
        if not others:
            pytest.skip("one core: the drawing process has one worker")
        killed(first)
        paths = drawing.result(drawing.submit("walk figures", *short_walk))  # drawn by the others
        assert [p.name for p in paths] == ["walk_phases.png", "walk_gait_diagram.png", "walk_path.png",
                                           "walk_forces.png"] and all(p.stat().st_size for p in paths)
        for pid in others:
            killed(pid)
        with pytest.raises(DrawingError, match="every drawing worker ended"):
            drawing.result(drawing.submit("walk figures", *short_walk))
    assert temporaries(folder.path) == []
