"""The drawing process of :mod:`modkit.report.background`: its messages, and :func:`serve`.

The process imports matplotlib, Pillow, MuJoCo and the figures once, and then forks its
workers, which share those imports: :func:`serve` hands them the parts of each job
(:mod:`modkit.report.jobs`, one figure each) as they come. While the run still steps its robot
on one core, one worker draws at a time (on a two-core machine); once the run says it waits
for its figures (``("waiting",)``), every worker does, and the parts left are drawn on every
core. A job is answered when its last part is drawn; answers may come in another order than
their jobs.

Messages are pickles, each after its length (:data:`HEADER`). To the process: ``("job", id,
folder, job, pickled arguments)`` and ``("waiting",)``; from it: ``(id, "done", value, staged
files)`` or ``(id, "failed", message)``. The process ends when its input does; the run ends it
and its workers at once (they share its process group).
"""

from __future__ import annotations

import gc
import os
import pickle
import selectors
import struct
import sys
import tempfile
import traceback
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

HEADER = struct.Struct("!Q")  # the length of the pickle that follows
MAX_WORKERS = 3  # a run has at most 11 figures; more workers would mostly wait


def message(obj) -> bytes:
    """``obj`` as one message: its pickle after its length."""
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    return HEADER.pack(len(data)) + data


def receive(stream):
    """The next message on the binary ``stream``, or None at its end."""
    head = stream.read(HEADER.size)
    if len(head) < HEADER.size:
        return None
    return pickle.loads(stream.read(HEADER.unpack(head)[0]))


class Messages:
    """Messages cut from bytes as they arrive on a pipe read piece by piece."""

    def __init__(self) -> None:
        self.buffer = bytearray()

    def feed(self, data: bytes) -> list:
        """The messages completed by ``data``, in order."""
        self.buffer += data
        done = []
        while len(self.buffer) >= HEADER.size:
            (n,) = HEADER.unpack_from(self.buffer)
            if len(self.buffer) < HEADER.size + n:
                break
            done.append(pickle.loads(self.buffer[HEADER.size:HEADER.size + n]))
            del self.buffer[:HEADER.size + n]
        return done


class Staging:
    """The output folder as a drawing worker sees it: :meth:`path_for` gives a new temporary
    file inside it (top-level names only) and remembers which output it stands for."""

    def __init__(self, path: Path):
        self.path = path
        self.staged: dict[str, str] = {}

    def path_for(self, rel: str) -> Path:
        """A temporary file in the folder that will become output ``rel``."""
        from modkit.io.outputs import TMP_PREFIX, check_relative

        rel = check_relative(rel)
        if "/" in rel:
            raise ValueError(f"the drawing process writes top-level files only, not '{rel}'")
        fd, name = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=Path(rel).suffix, dir=self.path)
        os.close(fd)
        self.staged[rel] = name
        return Path(name)

    def remove(self) -> None:
        """Remove every file staged."""
        remove_staged(self.staged)


def remove_staged(staged: dict[str, str]) -> None:
    """Remove the staged temporary files (output -> temporary file)."""
    for name in staged.values():
        Path(name).unlink(missing_ok=True)


def cores() -> int:
    """How many cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _work(jobs: int, answers: int) -> None:
    """A worker: draw each part it is given ((job id, part), folder, job, part, pickled
    arguments) and answer ((job id, part), "done", value, staged) or ((job id, part), "failed",
    message), until its input ends."""
    from modkit.errors import ModkitError
    from modkit.report.jobs import draw_part, staged_names

    given, out = os.fdopen(jobs, "rb"), os.fdopen(answers, "wb")
    while (task := receive(given)) is not None:
        key, path, job, part, args = task
        staging = Staging(Path(path))
        answer: tuple
        try:
            value = draw_part(job, part, staging, pickle.loads(args))
            answer = (key, "done", staged_names(value, staging.staged), staging.staged)
        except Exception as exc:  # noqa: BLE001 - reported to the run, which raises it
            staging.remove()
            detail = str(exc) if isinstance(exc, ModkitError) else traceback.format_exc(limit=8)
            answer = (key, "failed", f"{type(exc).__name__}: {detail}")
        out.write(message(answer))
        out.flush()


@dataclass
class _Worker:
    pid: int
    jobs: int  # the pipe this process writes its parts to
    answers: int  # the pipe it reads its answers from
    part: tuple[int, int] | None = None  # (job id, part) it is drawing


def _fork_worker(others: list[_Worker]) -> _Worker:
    jobs_r, jobs_w = os.pipe()
    answers_r, answers_w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the worker: it keeps only its own ends of its own pipes, and stdout is stderr
        try:
            for fd in (jobs_w, answers_r, *(x for w in others for x in (w.jobs, w.answers))):
                os.close(fd)
            null = os.open(os.devnull, os.O_RDONLY)
            os.dup2(null, 0)
            os.dup2(2, 1)
            _work(jobs_r, answers_w)
        finally:
            os._exit(0)  # no interpreter ending: nothing of it is wanted (nor OpenGL's exit hooks)
    os.close(jobs_r)
    os.close(answers_w)
    return _Worker(pid, jobs_w, answers_r)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


@dataclass
class _Job:
    path: str
    name: str
    args: bytes  # pickled
    values: list = field(default_factory=list)  # each part's, None until drawn
    staged: dict[str, str] = field(default_factory=dict)
    failed: bool = False


class _Dispatcher:
    """The drawing process's own loop: jobs read from the run, their parts handed to the
    workers, each job answered when its last part is drawn."""

    def __init__(self, workers: list[_Worker], channel, busy_while_running: int):
        self.workers, self.channel = workers, channel
        self.limit = busy_while_running  # workers drawing at once while the run steps its robot
        self.jobs: dict[int, _Job] = {}
        self.queue: deque[tuple[int, int]] = deque()  # (job id, part) not yet handed out
        self.selector = selectors.DefaultSelector()
        self.incoming = {w.answers: Messages() for w in workers}
        for w in workers:
            self.selector.register(w.answers, selectors.EVENT_READ, w)
        self.selector.register(0, selectors.EVENT_READ, None)
        self.run_messages = Messages()

    def serve(self) -> None:
        from modkit.report.jobs import parts

        while True:
            for key, _ in self.selector.select():
                worker = key.data
                data = os.read(key.fd, 1 << 16)
                if worker is None:  # the run
                    if not data:  # it has ended: nothing more is wanted (it removes what was staged)
                        return
                    for request in self.run_messages.feed(data):
                        if request[0] == "waiting":
                            self.limit = len(self.workers)
                        else:
                            _, job_id, path, name, args = request
                            try:
                                n = parts(name)
                            except KeyError:
                                self._answer(job_id, "failed", f"{name}: no such drawing job")
                                continue
                            self.jobs[job_id] = _Job(path, name, args, [None] * n)
                            self.queue.extend((job_id, i) for i in range(n))
                elif not data:
                    self._lost(worker)
                else:
                    for answer in self.incoming[worker.answers].feed(data):
                        worker.part = None
                        self._drawn(*answer)
            self._hand_out()

    def _hand_out(self) -> None:
        busy = sum(1 for w in self.workers if w.part)
        for worker in self.workers:
            if busy >= self.limit or not self.queue:
                return
            if worker.part is None:
                job_id, part = task = self.queue.popleft()
                job = self.jobs[job_id]
                try:
                    _write_all(worker.jobs, message((task, job.path, job.name, part, job.args)))
                except BrokenPipeError:  # it had ended, unseen yet: another draws the part
                    self.queue.appendleft(task)
                    self._lost(worker)
                    return self._hand_out()
                worker.part = task
                busy += 1

    def _drawn(self, key: tuple[int, int], status: str, *rest) -> None:
        job_id, part = key
        job = self.jobs[job_id]
        if status == "done":
            value, staged = rest
            job.staged |= staged
            if job.failed:  # another of its parts failed: its files are not wanted
                remove_staged(staged)
                self._forget_failed(job_id)
                return
            job.values[part] = value
            if all(v is not None for v in job.values):
                self._answer(job_id, "done", [x for v in job.values for x in v], job.staged)
                del self.jobs[job_id]
        elif job.failed:
            self._forget_failed(job_id)
        else:
            self._fail(job_id, rest[0])

    def _fail(self, job_id: int, reason: str) -> None:
        job = self.jobs[job_id]
        job.failed = True
        remove_staged(job.staged)
        self.queue = deque(t for t in self.queue if t[0] != job_id)
        self._answer(job_id, "failed", f"{job.name}: {reason}")
        self._forget_failed(job_id)

    def _forget_failed(self, job_id: int) -> None:
        """A failed job forgotten once no worker draws a part of it any more."""
        if not any(w.part is not None and w.part[0] == job_id for w in self.workers):
            del self.jobs[job_id]

    def _lost(self, worker: _Worker) -> None:
        """A worker ended (it is killed, or crashed): its part fails, and the others go on."""
        self.selector.unregister(worker.answers)
        os.close(worker.answers)
        os.close(worker.jobs)
        _, status = os.waitpid(worker.pid, 0)
        self.workers.remove(worker)
        if worker.part is not None and self.jobs[worker.part[0]].failed:
            self._forget_failed(worker.part[0])
        elif worker.part is not None:
            code = (f"signal {-os.waitstatus_to_exitcode(status)}" if os.WIFSIGNALED(status)
                    else f"exit code {os.waitstatus_to_exitcode(status)}")
            self._fail(worker.part[0], f"a drawing worker ended ({code})")
        if not self.workers:
            sys.stderr.write("modkit's drawing process: every drawing worker ended\n")
            sys.stderr.flush()
            os._exit(1)
        self.limit = min(self.limit, len(self.workers))

    def _answer(self, job_id: int, *answer: Any) -> None:
        self.channel.write(message((job_id, *answer)))
        self.channel.flush()


def serve() -> None:
    """The drawing process: import what drawing needs, fork the workers, and serve the run's
    jobs (read on stdin, answered on stdout) until its input ends."""
    # No garbage collection: the process draws one run's figures and ends with it, so its garbage
    # goes with it; collecting matplotlib's and MuJoCo's 100,000 objects cost it 0.2-0.3 s of CPU
    # (peak memory 242 MB against 231 MB; measured for issue 28). Its workers inherit this.
    gc.disable()
    channel = sys.stdout.buffer
    sys.stdout = sys.stderr  # anything a library prints must not mix with the answers
    os.environ.setdefault("MUJOCO_GL", "egl")
    # matplotlib, Pillow and the figures imported once, while the run starts, before the fork
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import PIL.Image  # noqa: F401

    import modkit.report.jobs  # noqa: F401

    n = cores()
    workers: list[_Worker] = []
    for _ in range(max(1, min(n, MAX_WORKERS))):
        workers.append(_fork_worker(workers))
    _Dispatcher(workers, channel, busy_while_running=max(1, min(len(workers), n - 1))).serve()
