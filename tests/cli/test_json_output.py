"""``--json``: every command that takes it prints exactly one JSON document on stdout and the
lines for people (progress, tables, ``report: ...``, the wall time) on stderr, also with ``-v``,
also when it fails. Captured at the file descriptors, so that a print from C would show too."""

from __future__ import annotations

import json

import pytest
from conftest import REPO

from modkit.cli import main

FAMILY = REPO / "tests" / "data" / "family.yaml"


def one_document(capfd) -> tuple[dict, str]:
    """stdout parsed as one JSON document (json.loads refuses anything after it), and stderr."""
    captured = capfd.readouterr()
    return json.loads(captured.out), captured.err


COMMANDS = {
    "parts": (["parts", "ax12a"], lambda d, tmp: "ax12a" in d),
    "designs": (["designs"], lambda d, tmp: "quadruped" in d),
    "validate": (["validate", "quadruped"], lambda d, tmp: list(d.values()) == [[]]),
    "show": (["show", "quadruped", "-v"], lambda d, tmp: len(d["limbs"]) == 4),
    "compile": (["compile", "quadruped", "--no-picture", "-o", "{tmp}/c"], lambda d, tmp: "mjcf" in d),
    "render": (["render", "quadruped", "-o", "{tmp}/q.png"],
               lambda d, tmp: list(d.values()) == [str(tmp / "q.png")]),
    "learn": (["learn", "quadruped", "--cycles", "1", "--no-figures", "-o", "{tmp}/l", "-v"],
              lambda d, tmp: len(d["k"]) == 4),
    "walk": (["walk", "quadruped", "--coefficients", "simple", "--duration", "2", "--no-video",
              "-o", "{tmp}/w", "-v"], lambda d, tmp: d["failure"] is None and d["coefficients"] == "simple"),
    "run": (["run", "quadruped", "--duration", "2", "--no-video", "-o", "{tmp}/r", "-v"],
            lambda d, tmp: d["status"] == "complete" and d["k"] is not None),
    "experiment": (["experiment", "push", "quadruped", "--coefficients", "simple", "--duration", "6",
                    "--at", "3", "--workers", "1", "-o", "{tmp}/e"],
                   lambda d, tmp: d["kind"] == "push" and len(d["cases"]) == 1),
    "sweep": (["sweep", str(FAMILY), "--seeds", "1", "--duration", "2", "--cycles", "1", "--workers", "1",
               "-o", "{tmp}/s", "-v"], lambda d, tmp: d["runs"] == d["ran"] == 1),
    "search": (["search", str(REPO / "designs" / "families" / "printed_legged.yaml"), "--set", "pairs=2",
                "--budget", "2", "--batch", "2", "--duration", "2", "--cycles", "1", "--workers", "1",
                "-o", "{tmp}/f", "-v"], lambda d, tmp: d["trials"] == d["ran"] == 2),
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_json_prints_one_document_and_nothing_else(command, tmp_path, capfd):
    argv, check = COMMANDS[command]
    code = main([a.replace("{tmp}", str(tmp_path)) for a in argv] + ["--json"])
    doc, err = one_document(capfd)
    assert code == 0, err
    assert check(doc, tmp_path), doc
    if command in ("walk", "run", "experiment", "sweep"):
        assert "report: " in err  # the lines for people, on stderr
        assert f"modkit {command}: " in err and "wall time" in err


def test_every_command_with_json_is_covered():
    """A new command that takes --json gets its case above (reproduce is in test_experiments, view,
    which serves until it is stopped, in tests/view/test_view_browser.py)."""
    from modkit.cli.commands import parser

    sub = next(a for a in parser()._actions if a.dest == "command")
    takes_json = {name for name, p in sub.choices.items()
                  if any("--json" in a.option_strings for a in p._actions)}
    assert takes_json == set(COMMANDS) | {"reproduce", "view"}


@pytest.mark.parametrize("argv", [
    ["validate", "no-such-design"],
    ["walk", "quadruped", "--coefficients", "{tmp}/missing.json", "--duration", "2", "-o", "{tmp}/w"],
    ["show", "{tmp}/broken.yaml"],
])
def test_a_failure_under_json_is_one_document_too(argv, tmp_path, capfd):
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n")
    code = main([a.replace("{tmp}", str(tmp_path)) for a in argv] + ["--json"])
    doc, err = one_document(capfd)
    assert code == 1
    assert err.strip()  # the message for people
    if argv[0] != "validate":  # validate's document is its report; the others say what failed
        assert doc["exit"] == 1 and doc["command"] == argv[0] and doc["errors"]
        assert all(line in err for line in doc["errors"])


@pytest.mark.parametrize("argv, code", [
    (["validate", "quadruped", "--json"], 141),  # succeeded, but its reader never read it
    (["validate", "no-such-design", "--json"], 141),  # failed: never 0
    (["designs"], 141),
])
def test_a_closed_pipe_is_never_a_success(argv, code, tmp_path):
    """`modkit ... | true`: stdout's reader is gone before anything is written. The exit code is
    SIGPIPE's 141, as for a program that signal ended, with no traceback."""
    import os
    import subprocess
    import sys

    read, write = os.pipe()
    os.close(read)
    try:
        done = subprocess.run([sys.executable, "-m", "modkit", *argv], stdout=write, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(REPO)},
                              timeout=120)
    finally:
        os.close(write)
    assert done.returncode == code, done.stderr
    assert "Traceback" not in done.stderr
