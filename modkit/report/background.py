"""A run's figures drawn by a second process while the run goes on.

Drawing a run's figures takes about as long as its walk: in a process of their own, on the
machine's second core, they are drawn while the robot twitches and walks, and the run waits
only for what is left when it is done. :class:`Drawing` starts the process (``python -c``, in
a session of its own, so that Ctrl-C at the terminal reaches only modkit, which ends it) and
sends it jobs; each job is one of :data:`JOBS`, pickled with its arguments. The process writes
each file under a temporary name inside the output folder and says which; this process then
notes each in the folder's manifest and renames it into place
(:meth:`modkit.io.outputs.OutputFolder.place`), so the manifest still names every file before
it appears. Where the machine has one core, or ``background=False``, each job is drawn here
when it is submitted, into the same files.
"""

from __future__ import annotations

import gc
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from modkit.errors import ModkitError
from modkit.io.outputs import TMP_PREFIX, OutputFolder, check_relative

_HEADER = struct.Struct("!Q")  # the length of the pickle that follows


def _learning_figures(folder, result, feet):
    from modkit.report.figures import learning_figures

    return learning_figures(result, folder, feet)


def _walk_figures(folder, record, summary, feet, course=None):
    from modkit.report.walk_figures import walk_figures

    return walk_figures(record, summary, folder, feet=feet, course=course)


def _directions_figure(folder, directions) -> list:
    from modkit.report.direction_figures import directions_figure

    return [directions_figure(directions, folder.path_for("directions.png"))]


def _design_picture(folder, compiled) -> list[str]:
    """``design.png`` (:mod:`modkit.report.render`) and its markdown, or a note of why there is none."""
    from modkit.io.outputs import OutputRefused, atomic_path
    from modkit.report.render import NoPicture, render_design

    name = "design.png"
    try:
        target = folder.path_for(name)  # in the drawing process, a temporary file to become it
    except OutputRefused as exc:
        return [f"No picture of the design: {exc.reason}.", ""]
    try:
        picture = render_design(compiled)
    except NoPicture as exc:
        return [f"No picture of the design: {exc}.", ""]
    with atomic_path(target) as tmp:
        tmp.write_bytes(picture.png)
    return [f"![the design at its neutral pose: perspective, top and side views, each limb labelled "
            f"with its name and the paper's index]({name})", ""]


JOBS: dict[str, Callable[..., Any]] = {
    "learning figures": _learning_figures,  # (LearningResult, feet) -> [fig2a ... fig5]
    "walk figures": _walk_figures,  # (WalkRecord, WalkSummary, feet, Course or None) -> [walk_*.png]
    "directions figure": _directions_figure,  # (Directions) -> [directions.png]
    "design picture": _design_picture,  # (CompiledRobot without its spec) -> markdown lines
}


class DrawingError(ModkitError):
    """The drawing process failed or ended; the message carries what it said."""


class _Staging:
    """The output folder as the drawing process sees it: :meth:`path_for` gives a new temporary
    file inside it (top-level names only) and remembers which output it stands for."""

    def __init__(self, path: Path):
        self.path = path
        self.staged: dict[str, str] = {}

    def path_for(self, rel: str) -> Path:
        """A temporary file in the folder that will become output ``rel``."""
        rel = check_relative(rel)
        if "/" in rel:
            raise ValueError(f"the drawing process writes top-level files only, not '{rel}'")
        fd, name = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=Path(rel).suffix, dir=self.path)
        os.close(fd)
        self.staged[rel] = name
        return Path(name)


def _draw(job: str, folder, args: tuple) -> tuple[Any, dict[str, str]]:
    """Run ``job`` into ``folder``: (its value, with each staged path as its output's name; the
    staged files)."""
    value = JOBS[job](folder, *args)
    if isinstance(folder, _Staging):
        names = {v: k for k, v in folder.staged.items()}
        if isinstance(value, list):
            value = [names.get(str(v), v) if isinstance(v, Path) else v for v in value]
        return value, folder.staged
    return value, {}


def _send(stream, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)) + data)
    stream.flush()


def _receive(stream):
    """The next pickled object on ``stream``, or None at its end."""
    head = stream.read(_HEADER.size)
    if len(head) < _HEADER.size:
        return None
    return pickle.loads(stream.read(_HEADER.unpack(head)[0]))


def serve() -> None:
    """The drawing process: read jobs (folder, job, arguments) on stdin, draw each, and answer
    on stdout with ("done", value, staged files) or ("failed", message), until stdin ends."""
    # No garbage collection: the process draws one run's figures and ends with it, so its garbage
    # goes with it; collecting matplotlib's and MuJoCo's 100,000 objects cost it 0.2-0.3 s of CPU
    # (peak memory 242 MB against 231 MB; measured for issue 28).
    gc.disable()
    channel = sys.stdout.buffer
    sys.stdout = sys.stderr  # anything a library prints must not mix with the answers
    os.environ.setdefault("MUJOCO_GL", "egl")
    # matplotlib, Pillow and the figures imported while the run starts, not at its first job
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import PIL.Image  # noqa: F401

    import modkit.report.walk_figures  # noqa: F401

    while (request := _receive(sys.stdin.buffer)) is not None:
        path, job, args = request
        staging = _Staging(Path(path))
        try:
            _send(channel, ("done", *_draw(job, staging, args)))
        except Exception as exc:  # noqa: BLE001 - reported to the run, which raises it
            for name in staging.staged.values():
                Path(name).unlink(missing_ok=True)
            detail = str(exc) if isinstance(exc, ModkitError) else traceback.format_exc(limit=8)
            _send(channel, ("failed", f"{job}: {type(exc).__name__}: {detail}"))


class Pending:
    """A submitted job; :meth:`Drawing.result` waits for it."""

    def __init__(self, job: str):
        self.job = job
        self.answer: tuple | None = None
        self.ready = threading.Event()
        self.drawer: _Drawer | None = None  # the process drawing it, if another


def _second_core() -> bool:
    try:
        return len(os.sched_getaffinity(0)) > 1
    except AttributeError:  # pragma: no cover - not Linux
        return (os.cpu_count() or 1) > 1


class _Drawer:
    """One drawing process (:func:`serve`) and the threads that feed it its jobs and read its
    answers, in order."""

    def __init__(self) -> None:
        import modkit

        env = dict(os.environ)
        env.setdefault("MUJOCO_GL", "egl")
        home = str(Path(modkit.__file__).resolve().parent.parent)  # where this modkit is imported from
        env["PYTHONPATH"] = os.pathsep.join(x for x in (home, env.get("PYTHONPATH")) if x)
        self.process = subprocess.Popen(
            [sys.executable, "-c", "from modkit.report.background import serve; serve()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
            start_new_session=True)
        self.queue: list[Pending] = []  # sent, not yet answered, in order
        self._lock = threading.Lock()
        self._stderr: list[str] = []
        self._outbox: list[bytes] = []
        self._wake = threading.Condition()
        self._closing = False
        for target in (self._read, self._read_stderr, self._write):
            threading.Thread(target=target, daemon=True).start()

    def send(self, pending: Pending, request: tuple) -> None:
        """Queue ``request`` for the process; ``pending`` gets its answer."""
        data = pickle.dumps(request, protocol=pickle.HIGHEST_PROTOCOL)
        with self._lock:
            self.queue.append(pending)
        with self._wake:  # a thread writes it: the pipe takes it only as fast as the process reads
            self._outbox.append(_HEADER.pack(len(data)) + data)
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
        while (answer := _receive(self.process.stdout)) is not None:
            with self._lock:
                pending = self.queue.pop(0)
            pending.answer = answer
            pending.ready.set()

    def _read_stderr(self) -> None:
        assert self.process.stderr is not None
        for raw in self.process.stderr:
            self._stderr.append(raw.decode("utf-8", "replace").rstrip())
            del self._stderr[:-20]

    def end(self) -> None:
        """End the process at once, drawing or not: nothing it could still say is wanted (its
        interpreter's own ending takes a third of a second)."""
        with self._wake:
            self._closing = True
            self._wake.notify()
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            self.process.kill()
        self.process.wait()


class DrawingProcesses:
    """Drawing processes started before their run's folder is known, so that their start-up
    (matplotlib and MuJoCo's imports, 0.6 s) goes on while the run compiles its design: a
    :class:`Drawing` given them (``started=``) uses them. As a context manager, the ones no
    Drawing took are ended as the block ends (a design refused before its folder was claimed)."""

    def __init__(self, background: bool | None = None, processes: int = 1):
        background = _second_core() if background is None else background
        self.drawers = [_Drawer() for _ in range(processes)] if background else []

    def __enter__(self) -> DrawingProcesses:
        return self

    def __exit__(self, *exc) -> None:
        for drawer in self.drawers:
            drawer.end()
        self.drawers = []


class Drawing:
    """Jobs of :data:`JOBS` for ``folder``, drawn by ``processes`` drawing processes (by
    default one where the machine has a second core, none with ``background=False``) or here.
    Each job goes to the process with the fewest jobs still to draw. (A run's figures drawn by
    two processes on two cores took 0.9 s longer than by one: they compete with the run.) Use it as a context
    manager: the processes are ended as the block ends, and any file they staged that was not
    placed, or were writing, is removed."""

    def __init__(self, folder: OutputFolder, background: bool | None = None, processes: int = 1,
                 started: DrawingProcesses | None = None):
        self.folder = folder
        if started is not None:  # started before the folder was known: they take it over
            self._drawers, started.drawers = started.drawers, []
            return
        background = _second_core() if background is None else background
        self._drawers = [_Drawer() for _ in range(processes)] if background else []

    @property
    def background(self) -> bool:
        """Whether the jobs are drawn by other processes."""
        return bool(self._drawers)

    def submit(self, job: str, *args) -> Pending:
        """Draw ``job`` with ``args`` (pickled for the drawing process)."""
        pending = Pending(job)
        if not self._drawers:
            pending.answer = ("done", *_draw(job, self.folder, args))
            pending.ready.set()
            return pending
        pending.drawer = min(self._drawers, key=lambda d: len(d.queue))
        pending.drawer.send(pending, (str(self.folder.path), job, args))
        return pending

    def result(self, pending: Pending):
        """Wait for ``pending``, place its files in the folder, and return its value (the placed
        paths where the job returns paths). Raise DrawingError if it failed."""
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
        """End the drawing processes and remove what they staged that was not placed, and
        anything they were writing."""
        if not self._drawers:
            return
        for drawer in self._drawers:
            drawer.end()
        self._drawers = []
        self.folder.remove_temporaries()  # at the folder's top: this process writes none meanwhile

    def __enter__(self) -> Drawing:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
