"""The ``modkit`` command line. ``main(argv)`` returns the exit code.

Exit codes: 0 success; 1 an error in the user's input (design, catalogue, coefficients
file, options, output folder) or a walk that failed (the robot fell, the simulation became
unstable, no foot lifted), reported as one message each; 2 bad usage (argparse); 130 and 143
interrupted by SIGINT (Ctrl-C) and SIGTERM; 70 an internal error (a bug: -v shows the traceback).
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import threading
import time
import traceback

from modkit.cli.console import Console, StreamError, drop_stdout
from modkit.cli.parser import parser
from modkit.errors import ModkitError, ProblemsFound, deduplicated, summarised
from modkit.io.schema import excerpt, quote
from modkit.progress import clear_stage_times, stage_times
from modkit.signals import (
    INTERRUPTED_STARTING,
    Interrupted,
    forget_stops,
    imports_held,
    note_stop,
    stop_noted,
)

TIMED = ("compile", "render", "learn", "walk", "run", "experiment", "reproduce",
         "sweep")  # end on their wall time


def wall_time_line(command: str, seconds: float, stages: list[tuple[str, float]]) -> str:
    """The last line of a command that works for a while: its whole wall time, and that of the
    stages that showed progress (:func:`modkit.progress.stage_times`; a stage run more than once,
    e.g. twitching each robot of ``reproduce``, summed under its label), with what is left over."""
    totals: dict[str, float] = {}
    for label, t in stages:
        totals[label] = totals.get(label, 0.0) + t
    shown = [(label, t) for label, t in totals.items() if t >= 0.05]
    parts = [f"{label} {t:.1f} s" for label, t in shown]
    if parts:
        parts.append(f"other {max(0.0, seconds - sum(t for _, t in shown)):.1f} s")
    return f"modkit {command}: {seconds:.1f} s wall time" + (f" ({', '.join(parts)})" if parts else "")


EXIT_INTERRUPTED = {signal.SIGINT: 130, signal.SIGTERM: 143}  # 128 + the signal, as shells do
EXIT_INTERNAL = 70  # a bug in modkit (EX_SOFTWARE)
WHAT_AN_INTERRUPT_LEAVES = {
    "compile": "; the output folder is as it was",
    "learn": "; its folder's manifest says so",
    "walk": "; its summary.json and manifest say so",
    "run": "; its summary.json and manifest say so",
    "experiment": "; nothing is written before every walk has ended",
    "reproduce": "; nothing is written before every walk has ended",
}


STOPPING = (signal.SIGINT, signal.SIGTERM)


def _stop_on(signum, frame) -> None:
    """SIGTERM ends a run as Ctrl-C does: temporary files removed, the run marked interrupted.
    SIGINT comes here too, not to Python's own handler: a KeyboardInterrupt that one raises
    inside an extension's import (MuJoCo's) made Python end by SIGINT after modkit had handled it
    (exit -2, not 130). The signal is noted too, in case a library loses the exception
    (:func:`modkit.signals.note_stop`)."""
    note_stop(signum)
    raise Interrupted(signum)


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``) and return its exit code (see the
    module docstring); bad usage exits 2 through argparse's SystemExit instead."""
    try:  # before this command's own handlers: building the parser imports the commands' options
        p = parser()
        args = p.parse_args(_negative_values_joined(p, sys.argv[1:] if argv is None else list(argv)))
    except KeyboardInterrupt:
        print(INTERRUPTED_STARTING, file=sys.stderr)
        return 130
    out = Console(-1 if args.quiet else args.verbose, document_mode=getattr(args, "json", False))
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = {s: signal.getsignal(s) for s in STOPPING} if in_main_thread else {}
    forget_stops()
    for s in previous:
        signal.signal(s, _stop_on)
    try:
        with imports_held():  # a command imports what it needs as it goes
            code = out.failed(args.command, _dispatch(args, out))
        sys.stdout.flush()  # here, where a reader that has gone, or a full disk, is still seen
        return code
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        return _closed_pipe()
    except OSError as exc:  # the last of stdout could not be written
        drop_stdout()
        out.error(f"modkit {args.command}: {StreamError('stdout', exc)}")
        return 1
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)
        forget_stops()


NEGATIVE = re.compile(r"-[0-9.]\S*")  # a value that starts with a minus: -6.28,0,0,0 or -90


def _negative_values_joined(p: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``--init -6.28,0,0,0`` as ``--init=-6.28,0,0,0``, and ``--direction -x`` as
    ``--direction=-x``: argparse takes a value that starts with '-' and is not one plain number
    for an option, and says the option lacks its argument."""
    sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
    taking: dict[str, set] = {}  # an option that takes one value -> its choices, in any command
    for command in sub.choices.values():
        for a in command._actions:
            if a.option_strings and a.nargs is None:
                for o in a.option_strings:
                    taking.setdefault(o, set()).update(a.choices or ())
    joined: list[str] = []
    at = 0
    while at < len(argv):
        value = argv[at + 1] if at + 1 < len(argv) else None
        if argv[at] in taking and value is not None and (
                NEGATIVE.fullmatch(value) or (value.startswith("-") and value in taking[argv[at]])):
            joined.append(f"{argv[at]}={value}")
            at += 2
        else:
            joined.append(argv[at])
            at += 1
    return joined


EXIT_CLOSED_PIPE = 128 + 13  # as a program that SIGPIPE ended: never 0, whatever the command did


def _closed_pipe() -> int:
    """The exit code once stdout's reader has gone; what is still buffered is dropped quietly."""
    drop_stdout()
    return EXIT_CLOSED_PIPE


def _dispatch(args, out: Console) -> int:
    """The command ``args`` names, its errors turned into messages and exit codes."""
    start = time.perf_counter()
    clear_stage_times()
    try:
        code = args.func(args, out)
        lost = stop_noted()
        if lost is not None:  # a library lost the interrupt, after the command's output was kept
            name = signal.Signals(lost)
            out.error(f"modkit {args.command}: interrupted ({name.name}) after its work was done")
            return EXIT_INTERRUPTED[name]
        if args.command in TIMED:  # on stderr under --json
            out.info(wall_time_line(args.command, time.perf_counter() - start, stage_times()))
        return code
    except ProblemsFound as exc:
        for line in summarised(deduplicated(exc.problems)):
            out.error(line)
        return 1
    except ModkitError as exc:  # the controller's errors too
        out.error(str(exc))
        return 1
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        out.error(f"modkit {args.command}: interrupted ({signal.Signals(signum).name})"
                  + WHAT_AN_INTERRUPT_LEAVES.get(args.command, ""))
        return EXIT_INTERRUPTED[signum]
    except BrokenPipeError:
        raise
    except OSError as exc:
        where = str(exc.filename or "")
        out.error(f"{where if len(where) <= 200 else where[:197] + '...'}: {exc.strerror or exc}")
        return 1
    except Exception as exc:  # a bug: one line for the user, the traceback with -v
        lost = stop_noted()
        if lost is not None:  # the interrupt, which a library turned into an error of its own
            name = signal.Signals(lost)
            out.error(f"modkit {args.command}: interrupted ({name.name})"
                      + WHAT_AN_INTERRUPT_LEAVES.get(args.command, ""))
            return EXIT_INTERRUPTED[name]
        if isinstance(exc, (RuntimeError, ImportError)) and "MUJOCO_GL" in str(exc):  # at import
            gl = excerpt(os.environ.get("MUJOCO_GL", ""))
            out.error(f"MUJOCO_GL={gl}: MuJoCo could not start this OpenGL backend "
                      f"({quote(str(exc), 120)}); use MUJOCO_GL=egl (modkit's default), "
                      "MUJOCO_GL=osmesa (Debian libosmesa6) or, with a display, MUJOCO_GL=glfw")
            return 1
        if args.verbose:
            traceback.print_exc()
        out.error(f"modkit {args.command}: internal error ({type(exc).__name__}: "
                  f"{quote(str(exc), 200)}); please report it, with the input and -v output")
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
