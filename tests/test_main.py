"""``python -m modkit`` (modkit/__main__.py) is the command line: it runs the command given and
exits with the command's code."""

from __future__ import annotations

import atexit
import gc
import signal
import sys

import pytest

from modkit.cli import exit_at_once, process


@pytest.mark.parametrize("argv, code, stream, text", [
    (["validate", "quadruped"], 0, "out", "quadruped.yaml: ok"),
    (["validate", "no_such_design"], 1, "err", "no_such_design: 1 error(s), 0 warning(s)"),
])
def test_python_m_modkit_runs_the_command_and_exits_with_its_code(monkeypatch, capsys, argv, code,
                                                                  stream, text):
    monkeypatch.setattr(sys, "argv", ["modkit", *argv])
    monkeypatch.delitem(sys.modules, "modkit.__main__", raising=False)
    # the program's own process is this test's for a while: none of it stays (its exit hook
    # would end the test process with the command's code)
    monkeypatch.setattr(process, "_PROGRAM", {})
    monkeypatch.setattr(process, "_ENDED", {})
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with pytest.raises(SystemExit) as info:
            import modkit.__main__  # noqa: F401
        # the command has ended: a signal as Python shuts down ends it at once (an exit hook of
        # OpenGL's printed a traceback for one)
        assert signal.getsignal(signal.SIGINT) is signal.getsignal(signal.SIGTERM) is exit_at_once
        assert process._ENDED == {"code": code}  # the process would end with it, hooks run
    finally:
        for s, handler in previous.items():  # not in the test's process beyond this test
            signal.signal(s, handler)
        atexit.unregister(process.end_without_tear_down)
        gc.unfreeze()
    assert info.value.code == code
    assert text in getattr(capsys.readouterr(), stream)
