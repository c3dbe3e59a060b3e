"""Progress: a bar on a terminal, a line every few seconds without one, nothing when quiet; and
the last line of a command that works for a while gives its whole wall time."""

from __future__ import annotations

import io
import re

import pytest

from modkit import progress
from modkit.cli import main
from modkit.cli.commands import wall_time_line
from modkit.progress import Progress


class Terminal(io.StringIO):
    encoding = "utf-8"

    def isatty(self) -> bool:
        return True


def test_on_a_terminal_one_line_is_redrawn_and_ended(monkeypatch):
    stream = Terminal()
    clock = iter(range(1000))
    monkeypatch.setattr(progress.time, "perf_counter", lambda: float(next(clock)))
    bar = Progress(100, "walking", stream=stream)
    for done in (10, 50, 100, 100):
        bar.update(done)
    text = stream.getvalue()
    assert text.count("\n") == 1 and text.endswith("\n"), "one line, ended once"
    frames = text.rstrip("\n").split("\r")[1:]
    assert len(frames) == 3
    assert "10 % after" in frames[0] and "left" in frames[0]
    assert "100 % in" in frames[-1] and "\u2588" * 10 in frames[-1]
    assert len({len(f) for f in frames}) == 1, "each redraw covers the last one"


def test_without_a_terminal_a_line_every_few_seconds_and_one_at_the_end(monkeypatch):
    stream = io.StringIO()
    now = [0.0]
    monkeypatch.setattr(progress.time, "perf_counter", lambda: now[0])
    bar = Progress(1000, "twitching", stream=stream, log_every=5.0)
    for second in range(1, 20):  # 20 s in all: a line at 5, 10 and 15 s, none in between
        now[0] = float(second)
        bar.update(50 * second)
    now[0] = 20.0
    bar.update(1000)
    lines = stream.getvalue().splitlines()
    assert lines == ["twitching:  25 % after 5.0 s, about 15.0 s left",
                     "twitching:  50 % after 10.0 s, about 10.0 s left",
                     "twitching:  75 % after 15.0 s, about 5.0 s left",
                     "twitching: done in 20.0 s"]
    assert "\r" not in stream.getvalue()


def test_quiet_progress_says_nothing_but_the_stage_is_timed(monkeypatch):
    progress.clear_stage_times()
    stream = Terminal()
    bar = Progress(3, "video", enabled=False, stream=stream)
    bar.update(3)
    assert stream.getvalue() == ""
    assert [label for label, _ in progress.stage_times()] == ["video"]


def test_a_closed_stream_does_not_stop_the_work():
    progress.clear_stage_times()
    stream = io.StringIO()
    stream.close()
    bar = Progress(2, "walking", stream=stream, log_every=0.0)
    bar.update(1)  # its line cannot be written: no ValueError, and the bar writes no more
    assert not bar.enabled and stream.closed
    bar.update(2)
    assert [label for label, _ in progress.stage_times()] == ["walking"], "the stage still ends"
    bar.update(2)
    assert len(progress.stage_times()) == 1, "and ends once"


def test_the_wall_time_line_names_the_stages_and_the_rest():
    line = wall_time_line("run", 9.84, [("twitching", 2.8), ("walking", 1.04), ("video", 3.0)])
    assert line == "modkit run: 9.8 s wall time (twitching 2.8 s, walking 1.0 s, video 3.0 s, other 3.0 s)"
    assert wall_time_line("compile", 1.23, []) == "modkit compile: 1.2 s wall time"
    # reproduce twitches and walks two robots: each stage once, summed
    twice = wall_time_line("reproduce", 90.0, [("twitching", 2.8), ("twitching", 5.3), ("walking", 0.9),
                                              ("walking", 1.7)])
    assert twice == "modkit reproduce: 90.0 s wall time (twitching 8.1 s, walking 2.6 s, other 79.3 s)"


@pytest.mark.parametrize("argv, stages", [
    (["compile", "quadruped", "--no-picture"], []),
    (["walk", "quadruped", "--coefficients", "simple", "--duration", "10", "--no-video"], ["walking"]),
])
def test_the_last_line_of_a_command_is_its_whole_wall_time(tmp_path, capsys, argv, stages):
    assert main([*argv, "-o", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    last = captured.out.splitlines()[-1]
    assert re.fullmatch(rf"modkit {argv[0]}: \d+\.\d s wall time.*", last), last
    for stage in stages:
        assert re.search(rf"\b{stage} \d+\.\d s", last), last
        assert f"{stage}: done in" in captured.err  # stderr is no terminal here: a line per stage


def test_json_output_stays_json(tmp_path, capsys):
    import json

    assert main(["compile", "quadruped", "--no-picture", "--json", "-o", str(tmp_path / "o")]) == 0
    json.loads(capsys.readouterr().out)


def test_quiet_prints_no_wall_time(tmp_path, capsys):
    assert main(["compile", "quadruped", "--no-picture", "-q", "-o", str(tmp_path / "o")]) == 0
    assert capsys.readouterr().out == ""
