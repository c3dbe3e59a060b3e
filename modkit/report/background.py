"""A run's figures drawn by a second process while the run goes on.

Drawing a run's figures takes about as long as its walk: in a process of their own, on the
machine's second core, they are drawn while the robot twitches and walks, and the run waits
only for what is left when it is done. :class:`Drawing` starts the process (``python -c``, in
a session of its own, so that Ctrl-C at the terminal reaches only modkit, which ends it) and
sends it jobs; each job is one of :data:`modkit.report.jobs.JOBS`, pickled with its arguments.
The process draws on one core while the run steps its robot, and on every core once the run
waits for its figures (:mod:`modkit.report.drawing_process`). It writes
each file under a temporary name inside the output folder and says which; this process then
notes each in the folder's manifest and renames it into place
(:meth:`modkit.io.outputs.OutputFolder.place`), so the manifest still names every file before
it appears. Where the machine has one core, or ``background=False``, each job is drawn here
when it is submitted, into the same files.
"""

from __future__ import annotations

import itertools
import os
import pickle
import signal
import subprocess
import sys
import threading
from pathlib import Path

from modkit.errors import ModkitError
from modkit.io.outputs import OutputFolder
from modkit.report.drawing_process import cores, message, receive


class DrawingError(ModkitError):
    """The drawing process failed or ended; the message carries what it said."""


class Pending:
    """A submitted job; :meth:`Drawing.result` waits for it."""

    def __init__(self, job: str):
        self.job = job
        self.answer: tuple | None = None
        self.ready = threading.Event()
        self.drawer: _Drawer | None = None  # the process drawing it, if another


class _Drawer:
    """The drawing process (:func:`modkit.report.drawing_process.serve`) and the threads that
    feed it its jobs and read its answers."""

    def __init__(self) -> None:
        import modkit

        env = dict(os.environ)
        env.setdefault("MUJOCO_GL", "egl")
        home = str(Path(modkit.__file__).resolve().parent.parent)  # where this modkit is imported from
        env["PYTHONPATH"] = os.pathsep.join(x for x in (home, env.get("PYTHONPATH")) if x)
        self.process = subprocess.Popen(
            [sys.executable, "-c", "from modkit.report.drawing_process import serve; serve()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
            start_new_session=True)
        self.pending: dict[int, Pending] = {}  # sent, not yet answered, by id
        self._ids = itertools.count()
        self._lock = threading.Lock()
        self._stderr: list[str] = []
        self._outbox: list[bytes] = []
        self._wake = threading.Condition()
        self._closing = self._waiting = False
        for target in (self._read, self._read_stderr, self._write):
            threading.Thread(target=target, daemon=True).start()

    def send(self, pending: Pending, folder: Path, job: str, args: tuple) -> None:
        """Queue ``job`` with ``args`` for the process; ``pending`` gets its answer."""
        with self._lock:
            job_id = next(self._ids)
            self.pending[job_id] = pending
        self._post(message(("job", job_id, str(folder), job,
                            pickle.dumps(args, protocol=pickle.HIGHEST_PROTOCOL))))

    def waiting(self) -> None:
        """Tell the process that this one now waits for its drawings: it may draw on every core."""
        if not self._waiting:
            self._waiting = True
            self._post(message(("waiting",)))

    def _post(self, data: bytes) -> None:
        with self._wake:  # a thread writes it: the pipe takes it only as fast as the process reads
            self._outbox.append(data)
            self._wake.notify()

    @property
    def ended(self) -> bool:
        """Whether the process has ended."""
        return self.process.poll() is not None

    def last_words(self) -> str:
        """The last line it wrote on its standard error, if any."""
        return self._stderr[-1][:200] if self._stderr else "no message"

    def _write(self) -> None:
        assert self.process.stdin is not None
        while True:
            with self._wake:
                while not self._outbox and not self._closing:
                    self._wake.wait()
                if not self._outbox:
                    break
                data = self._outbox.pop(0)
            try:
                self.process.stdin.write(data)
                self.process.stdin.flush()
            except OSError:  # it ended; Drawing.result() says so
                return

    def _read(self) -> None:
        while (answer := receive(self.process.stdout)) is not None:
            job_id, *rest = answer
            with self._lock:
                pending = self.pending.pop(job_id)
            pending.answer = tuple(rest)
            pending.ready.set()

    def _read_stderr(self) -> None:
        assert self.process.stderr is not None
        for raw in self.process.stderr:
            self._stderr.append(raw.decode("utf-8", "replace").rstrip())
            del self._stderr[:-20]

    def end(self) -> None:
        """End the process and its workers at once, drawing or not: nothing they could still
        say is wanted (an interpreter's own ending takes a third of a second)."""
        with self._wake:
            self._closing = True
            self._wake.notify()
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            self.process.kill()
        self.process.wait()


def _background(background: bool | None) -> bool:
    return cores() > 1 if background is None else background


class DrawingProcess:
    """A drawing process started before its run's folder is known, so that its start-up
    (matplotlib and MuJoCo's imports, 0.6 s) goes on while the run compiles its design: a
    :class:`Drawing` given it (``started=``) uses it. As a context manager, one that no Drawing
    took is ended as the block ends (a design refused before its folder was claimed)."""

    def __init__(self, background: bool | None = None):
        self.drawer = _Drawer() if _background(background) else None

    def __enter__(self) -> DrawingProcess:
        return self

    def __exit__(self, *exc) -> None:
        if self.drawer is not None:
            self.drawer.end()
            self.drawer = None


class Drawing:
    """Jobs of :data:`modkit.report.jobs.JOBS` for ``folder``, drawn by a drawing process (by
    default where the machine has a second core; none with ``background=False``) or here. Use
    it as a context manager: the process is ended as the block ends, and any file it staged
    that was not placed, or was writing, is removed."""

    def __init__(self, folder: OutputFolder, background: bool | None = None,
                 started: DrawingProcess | None = None):
        self.folder = folder
        if started is not None:  # started before the folder was known: it takes it over
            self._drawer, started.drawer = started.drawer, None
        else:
            self._drawer = _Drawer() if _background(background) else None

    @property
    def background(self) -> bool:
        """Whether the jobs are drawn by another process."""
        return self._drawer is not None

    def submit(self, job: str, *args) -> Pending:
        """Draw ``job`` with ``args`` (pickled for the drawing process)."""
        from modkit.report.jobs import JOBS, draw_job  # the figures' modules: not before a job

        if job not in JOBS:
            raise KeyError(f"no drawing job '{job}'")
        pending = Pending(job)
        if self._drawer is None:
            pending.answer = ("done", draw_job(job, self.folder, args), {})
            pending.ready.set()
            return pending
        pending.drawer = self._drawer
        self._drawer.send(pending, self.folder.path, job, args)
        return pending

    def result(self, pending: Pending):
        """Wait for ``pending`` (the drawing process now draws on every core: this one waits),
        place its files in the folder, and return its value (the placed paths where the job
        returns paths). Raise DrawingError if it failed."""
        if pending.drawer is not None and not pending.ready.is_set():
            pending.drawer.waiting()
        while not pending.ready.wait(0.2):
            drawer = pending.drawer
            if (drawer is None or drawer.ended) and not pending.ready.wait(1.0):
                code = "ended" if drawer is None else f"exit code {drawer.process.returncode}"
                raise DrawingError(f"the drawing process ended ({code}) before drawing the {pending.job}"
                                   + ("" if drawer is None else f": {drawer.last_words()}"))
        assert pending.answer is not None
        if pending.answer[0] == "failed":
            raise DrawingError(f"drawing the {pending.answer[1]}")
        _, value, staged = pending.answer
        placed = {rel: self.folder.place(rel, Path(name)) for rel, name in staged.items()}
        pending.answer = ("placed", value, {})
        if isinstance(value, list):
            return [placed.get(v, v) if isinstance(v, str) else v for v in value]
        return value

    def close(self) -> None:
        """End the drawing process and remove what it staged that was not placed, and anything
        it was writing."""
        if self._drawer is None:
            return
        self._drawer.end()
        self._drawer = None
        self.folder.remove_temporaries()  # at the folder's top: this process writes none meanwhile

    def __enter__(self) -> Drawing:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
