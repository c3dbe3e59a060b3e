"""Issue 30: ``modkit view`` and ``modkit run --view`` refuse what they cannot serve with one
message and exit 1, before anything is compiled or any folder claimed."""

from __future__ import annotations

import argparse

from modkit.cli.commands import main
from modkit.cli.view import add_view_options


def test_a_host_it_cannot_bind_is_refused_before_the_run_folder_is_claimed(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "quadruped", "--view", "--host", "10.1.2.3", "-o", str(out)]) == 1
    assert "--host '10.1.2.3'" in capsys.readouterr().err and not out.exists()
    assert main(["view", "quadruped", "--host", "example.org"]) == 1
    assert "every interface" in capsys.readouterr().err


def test_a_target_that_is_no_design_and_no_folder_is_one_message(tmp_path, capsys):
    assert main(["view", str(tmp_path / "nothing.yaml")]) == 1
    err = capsys.readouterr().err
    assert "nothing.yaml" in err and "Traceback" not in err


def test_the_view_options_are_checked_numbers():
    p = argparse.ArgumentParser(exit_on_error=False)
    add_view_options(p, live=True)
    assert p.parse_args(["--view-speed", "0", "--port", "8090"]).view_speed == 0.0
    for bad in (["--port", "70000"], ["--view-speed", "-1"]):
        try:
            p.parse_args(bad)
        except (argparse.ArgumentError, SystemExit):
            continue
        raise AssertionError(f"{bad} was accepted")


def test_open_without_a_browser_says_so(monkeypatch):
    import webbrowser

    from modkit.cli.view import open_browser

    monkeypatch.setattr(webbrowser, "open", lambda url: False)
    assert open_browser("http://localhost:8080/") is False

    def broken(url):
        raise webbrowser.Error("could not locate runnable browser")

    monkeypatch.setattr(webbrowser, "open", broken)
    assert open_browser("http://localhost:8080/") is False
