"""Ctrl-C and SIGTERM held over the few steps that would lose them, and let through after.

trimesh (imported by yourdfpy too) wraps its optional imports in ``except BaseException``, which
swallows the KeyboardInterrupt of a Ctrl-C that arrives while it is imported (a run stopped in
its first two seconds went on to its end and exited 0), and an exception raised by the SIGTERM
handler while a C extension such as MuJoCo initialises fails that import ('initialization
failed', an internal error). :func:`signals_held` holds both signals in the main thread over
such a step; one that arrives meanwhile is raised again when the step is done, and ends the
command as usual (exit 130 or 143).
"""

from __future__ import annotations

import builtins
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

HELD = (signal.SIGINT, signal.SIGTERM)
_STOPS: list[int] = []  # the stop signals the command line's handler has raised (note_stop)
# what a command stopped by Ctrl-C before its own handlers are in place says (exit 130)
INTERRUPTED_STARTING = "modkit: interrupted (SIGINT) while starting; nothing was done"


class Interrupted(KeyboardInterrupt):
    """A KeyboardInterrupt that keeps its signal (SIGTERM, raised by the handler the command line
    installs), so that the exit code is 128 + the signal."""

    def __init__(self, signum: int = signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def note_stop(signum: int) -> None:
    """The command line's handler is raising :class:`Interrupted` for ``signum``. An extension can
    lose that exception: MuJoCo's bindings, converting a call's arguments when it is raised, take
    it for arguments that do not fit and try the call's next form (the command ran on to exit 0)
    or raise a TypeError in its place (an internal error). What is noted here stays: the output
    folder does not commit a complete output after it, and the command line takes an error that
    follows it for the interrupt (:func:`stop_noted`). Code that deals with an interrupt itself,
    and does not raise it on, forgets it (:func:`forget_stops`)."""
    _STOPS.append(signum)


def stop_noted() -> int | None:
    """The first stop signal noted since :func:`forget_stops`, or None."""
    return _STOPS[0] if _STOPS else None


def forget_stops() -> None:
    """A command begins or has ended, or has dealt with its interrupt: no stop is noted."""
    _STOPS.clear()


@contextmanager
def signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while the block runs: each is noted, not acted on, and each one
    noted that the handlers in force before it do not ignore is raised again when the block ends,
    in the order they came, for those handlers (an enclosing hold notes them all in turn: a pool's
    worker, which ignores Ctrl-C, still ends on the SIGTERM its pool's terminate sends after a
    Ctrl-C, where it kept only the Ctrl-C, ignored it, and waited for good). (Blocking
    them with ``pthread_sigmask`` does not do: the kernel hands a signal to another thread, such
    as one of OpenBLAS's, and Python runs its handler in the main thread all the same.) Only in
    the main thread, where Python handles signals; elsewhere the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in HELD}
    held = [s for s, handler in previous.items() if handler is not None]  # None: set from C, kept
    noted: list[int] = []
    for s in held:
        signal.signal(s, lambda signum, frame: noted.append(signum))
    try:
        yield
    finally:
        for s in held:
            signal.signal(s, previous[s])
        for number in dict.fromkeys(noted):  # a handler that raises (KeyboardInterrupt) ends the rest
            if previous[signal.Signals(number)] is not signal.SIG_IGN:
                signal.raise_signal(number)


@contextmanager
def imports_held() -> Iterator[None]:
    """Every import statement the block runs holds SIGINT and SIGTERM (:func:`signals_held`)
    while it loads its module: a signal raised inside a C extension's initialisation fails that
    import ('initialization failed'), and one raised in importlib's own callbacks is ignored and
    lost. A module already loaded costs a dictionary look-up, not the hold."""
    original = builtins.__import__

    def held(name, globals=None, locals=None, fromlist=(), level=0):
        loaded = sys.modules.get(name) if level == 0 else None
        if loaded is not None and all(hasattr(loaded, f) for f in fromlist or ()):
            return original(name, globals, locals, fromlist, level)
        with signals_held():
            return original(name, globals, locals, fromlist, level)

    builtins.__import__ = held
    try:
        yield
    finally:
        builtins.__import__ = original
