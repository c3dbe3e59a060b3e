"""The modkit program's own process: the garbage collector kept out of the way of what it
imports, and an end without the interpreter's tear-down that still runs every exit hook and
exits with the command's code; a caller of main() (these tests) sees neither."""

from __future__ import annotations

import gc
import subprocess
import sys
import textwrap

import pytest

from modkit.cli import process


def test_in_a_callers_process_the_collector_is_left_as_it_is():
    before, running = gc.get_freeze_count(), gc.isenabled()
    with process.long_lived():
        assert gc.isenabled() == running
    assert gc.isenabled() == running and gc.get_freeze_count() == before


def test_in_the_programs_process_what_is_made_meanwhile_is_frozen_and_the_collector_resumed(monkeypatch):
    monkeypatch.setattr(process, "_PROGRAM", {"running": True})
    running = gc.isenabled()
    gc.enable()  # as the program's process starts
    before = gc.get_freeze_count()
    try:
        with process.long_lived():
            assert not gc.isenabled()
            made = [[i] for i in range(1000)]  # containers: tracked by the collector
        assert gc.isenabled() and gc.get_freeze_count() >= before + len(made)
    finally:
        gc.unfreeze()  # the test process's objects back to the collector
        if not running:
            gc.disable()


def run(body: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(body)], capture_output=True, text=True,
                          timeout=60)


@pytest.mark.parametrize("code", [0, 3])
def test_the_program_ends_with_its_commands_code_after_every_other_exit_hook(code):
    done = run(f"""
        import atexit, sys
        from modkit.cli import process
        atexit.register(process.end_without_tear_down)  # as program() does: first, so run last
        process.started()
        atexit.register(lambda: print("a later hook ran", flush=True))
        class Noisy:
            def __del__(self):  # would be called by the tear-down
                print("torn down")
        kept = Noisy()
        print("the command's output", end="")  # still buffered: flushed before the end
        process.ended({code})
        sys.exit({code})
        """)
    assert done.returncode == code
    assert done.stdout == "the command's outputa later hook ran\n"  # nothing lost, nothing torn down
    assert "torn down" not in done.stdout and done.stderr == ""


def test_a_command_that_raised_ends_the_usual_way():
    done = run("""
        import atexit
        from modkit.cli import process
        atexit.register(process.end_without_tear_down)
        process.started()
        raise RuntimeError("a bug")
        """)
    assert done.returncode == 1 and "RuntimeError: a bug" in done.stderr
