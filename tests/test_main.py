"""``python -m modkit`` (modkit/__main__.py) is the command line: it runs the command given and
exits with the command's code."""

from __future__ import annotations

import sys

import pytest


@pytest.mark.parametrize("argv, code, stream, text", [
    (["validate", "quadruped"], 0, "out", "quadruped.yaml: ok"),
    (["validate", "no_such_design"], 1, "err", "no_such_design: 1 error(s), 0 warning(s)"),
])
def test_python_m_modkit_runs_the_command_and_exits_with_its_code(monkeypatch, capsys, argv, code,
                                                                  stream, text):
    monkeypatch.setattr(sys, "argv", ["modkit", *argv])
    monkeypatch.delitem(sys.modules, "modkit.__main__", raising=False)
    with pytest.raises(SystemExit) as info:
        import modkit.__main__  # noqa: F401
    assert info.value.code == code
    assert text in getattr(capsys.readouterr(), stream)
