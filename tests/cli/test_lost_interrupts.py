"""A Ctrl-C or SIGTERM that a library loses still stops the command (the flaky
test_a_compile_stopped_while_its_libraries_load_is_interrupted): MuJoCo's bindings, converting a
call's arguments when the handler raises, take the KeyboardInterrupt for arguments that do not
fit and try the call's next form (the compile ran on to exit 0) or raise a TypeError in its
place (an internal error, exit 70). The signal is noted (modkit.signals.note_stop): the output
folder does not commit after it, and an error that follows it is the interrupt."""

from __future__ import annotations

import signal

import pytest

import modkit.cli.parser as cli_parser
from modkit.cli.commands import main
from modkit.io.outputs import OutputFolder, Status
from modkit.signals import forget_stops, stop_noted


def _lost(signum: int) -> None:
    """A library's call that loses the interrupt the handler raises (as MuJoCo's overloads do)."""
    try:
        signal.raise_signal(signum)
    except KeyboardInterrupt:
        pass


@pytest.mark.parametrize("signum, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupt_lost_while_writing_leaves_no_output_and_exits_interrupted(tmp_path, monkeypatch, capsys,
                                                                                 signum, code):
    out = tmp_path / "o"

    def compile_like(args, console):
        with OutputFolder.claim(out, "compile", transactional=True) as folder:
            folder.write_text("a.txt", "half")
            _lost(signum)
            folder.write_text("b.txt", "the rest")
        return 0

    monkeypatch.setattr(cli_parser, "cmd_designs", compile_like)
    assert main(["designs"]) == code
    assert f"interrupted ({signal.Signals(signum).name})" in capsys.readouterr().err
    assert not out.exists()  # the folder as it was: not there
    assert stop_noted() is None  # forgotten once the command ended


def test_an_interrupt_a_library_turned_into_an_error_is_the_interrupt(monkeypatch, capsys):
    def mangled(args, console):
        _lost(signal.SIGTERM)
        raise TypeError("(): incompatible function arguments")

    monkeypatch.setattr(cli_parser, "cmd_designs", mangled)
    assert main(["designs"]) == 143
    err = capsys.readouterr().err
    assert "interrupted (SIGTERM)" in err and "internal error" not in err


def test_an_interrupt_lost_after_the_output_was_kept_exits_as_interrupted(tmp_path, monkeypatch, capsys):
    def finished(args, console):
        with OutputFolder.claim(tmp_path / "o", "walk") as folder:
            folder.write_text("a.txt", "all")
        _lost(signal.SIGINT)
        return 0

    monkeypatch.setattr(cli_parser, "cmd_designs", finished)
    assert main(["designs"]) == 130
    assert "after its work was done" in capsys.readouterr().err
    assert (tmp_path / "o" / "a.txt").read_text() == "all"


def test_a_folder_left_after_a_lost_stop_is_marked_interrupted_not_complete(tmp_path):
    from modkit.signals import note_stop

    try:
        note_stop(signal.SIGINT)
        with pytest.raises(KeyboardInterrupt):
            with OutputFolder.claim(tmp_path / "o", "walk") as folder:
                folder.write_text("a.txt", "some")
        assert folder.status is Status.INTERRUPTED
    finally:
        forget_stops()
