"""One way to run many independent tasks, whatever runs them: this process, a pool of local
processes, or Ray.

An :class:`Executor` maps a top-level function over picklable tasks and yields each result
with the index of its task as soon as it is done, so that the caller can save it at once and
count it on a progress bar: experiments (:func:`modkit.runs.experiments.run_cases`), the
paper's reproduction and sweeps (:mod:`modkit.runs.sweep`) all go through one.

* :class:`ProcessExecutor` (the default) runs the tasks in a pool of processes forked from this
  one, or in this process itself with one worker.
* :class:`RayExecutor` runs the same tasks on Ray: a local instance it starts (``ray.init()``)
  or an existing cluster (``ray start --head`` on one machine, ``ray start --address=HEAD:6379``
  on the others; then ``address="HEAD:6379"``). A task carries everything it needs (the
  resolved design and catalogue, not file paths), so the machines share no disk; each must have
  the same modkit installed. Ray is an optional dependency: ``pip install 'modkit[cluster]'``.

A task's result is the same, to the last bit, on any executor: every walk is fixed by its seed.
Ctrl-C (or SIGTERM) stops the workers at once: the pool is terminated, Ray's tasks cancelled.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import socket
from abc import ABC, abstractmethod
from collections.abc import Callable, Generator, Sequence
from functools import partial
from typing import Any, TypeVar

from modkit.errors import ModkitError

T = TypeVar("T")
R = TypeVar("R")

INSTALL_RAY = "pip install 'modkit[cluster]'"
CONNECT_TIMEOUT = 5.0  # s to reach a Ray cluster's address before ray.init is tried at all


class ExecutorError(ModkitError):
    """An executor cannot run: Ray is not installed (``install`` says how to install it) or its
    cluster cannot be reached (``address``)."""

    def __init__(self, message: str, address: str | None = None, install: str | None = None):
        self.address, self.install = address, install
        super().__init__(message)


class Executor(ABC):
    """Runs a top-level function over tasks on ``workers`` workers; :meth:`map` yields
    ``(index, result)`` as each task finishes. Use it as a context manager, or :meth:`close`
    it, to let its workers go."""

    workers: int
    name: str  # what runs the tasks, for messages: "1 process", "Ray (local, 2 CPUs)"

    @abstractmethod
    def map(self, function: Callable[[T], R], tasks: Sequence[T]) -> Generator[tuple[int, R], None, None]:
        """``(i, function(tasks[i]))`` for every task, in the order they finish. ``function`` must
        be a module's top-level function and the tasks picklable. An exception raised by a task
        is raised here, and the tasks not yet done are stopped; so are they when the caller
        closes the generator (or is interrupted while it waits for a result)."""

    def close(self) -> None:  # noqa: B027 (a no-op unless an executor keeps workers between maps)
        """Let the workers go (nothing to do for an executor that keeps none between maps)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _indexed(function: Callable[[T], R], item: tuple[int, T]) -> tuple[int, R]:
    i, task = item
    return i, function(task)


def _ignore_interrupts() -> None:
    """Pool workers leave Ctrl-C and SIGTERM to the parent, which stops them (no tracebacks)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class ProcessExecutor(Executor):
    """Tasks on ``workers`` processes forked from this one (default: one per core), at most one
    per task; with one worker, or one task, in this process, one after another."""

    def __init__(self, workers: int | None = None):
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.name = f"{self.workers} process{'es' if self.workers > 1 else ''}"

    def map(self, function: Callable[[T], R], tasks: Sequence[T]) -> Generator[tuple[int, R], None, None]:
        """See :meth:`Executor.map`; the pool lives as long as the iteration."""
        tasks = list(tasks)
        if self.workers == 1 or len(tasks) <= 1:
            for i, task in enumerate(tasks):
                yield i, function(task)
            return
        pool = None
        try:
            pool = multiprocessing.Pool(min(self.workers, len(tasks)), initializer=_ignore_interrupts)
            yield from pool.imap_unordered(partial(_indexed, function), enumerate(tasks), chunksize=1)
        except BaseException:  # a task's error, Ctrl-C, SIGTERM or the caller stopping: stop now
            if pool is not None:
                pool.terminate()
            raise
        finally:
            if pool is not None:
                pool.close()
                pool.join()


def _call(function: Callable[[T], R], task: T) -> R:
    """What a Ray task runs: ``function(task)``."""
    return function(task)


def _import_ray():
    try:
        import ray
    except ImportError:
        raise ExecutorError(f"--ray needs Ray, which is not installed: {INSTALL_RAY}",
                            install=INSTALL_RAY) from None
    return ray


def _reachable(address: str) -> str | None:
    """Why a Ray cluster at ``address`` (``HOST:PORT``) cannot be reached, or None when a
    connection opens (or the address is of another form, such as ``auto`` or ``ray://...``,
    which Ray resolves itself)."""
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit() or "/" in address:
        return None
    try:
        with socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT):
            return None
    except OSError as exc:
        return exc.strerror or str(exc) or type(exc).__name__


class RayExecutor(Executor):
    """Tasks on Ray, one CPU each: on a local instance of ``workers`` CPUs (default: one per
    core) started when the first map begins and stopped by :meth:`close`, or on the cluster at
    ``address``, with at most ``workers`` tasks at a time (default: as many as it has CPUs).
    A Ray already initialised in this process (``ray.init()`` called by the caller) is used as
    it is, and left running. Raise :class:`ExecutorError` when Ray is not installed, or no
    cluster answers at ``address``."""

    def __init__(self, workers: int | None = None, address: str | None = None):
        self._ray = _import_ray()
        if address is not None and not self._ray.is_initialized():  # refused now, before any work
            why = _reachable(address)
            if why is not None:
                raise ExecutorError(f"--ray-address {address}: no Ray cluster answers there ({why}); "
                                    "start one with `ray start --head`, or leave out --ray-address for "
                                    "a local Ray", address=address)
        self.address = address
        self.workers = max(1, workers) if workers else 0  # 0: as many as the cluster has CPUs
        self.name = f"Ray ({address or 'local'})"
        self._started = False  # this executor called ray.init, and shuts it down
        self._remote: Any = None

    def _connect(self) -> None:
        ray = self._ray
        if not ray.is_initialized():
            local = self.address is None
            try:
                ray.init(address="local" if local else self.address,  # local: a new instance, always
                         num_cpus=(self.workers or os.cpu_count() or 1) if local else None,
                         include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR)
            except (ConnectionError, RuntimeError, ValueError) as exc:  # unreachable, a version
                # mismatch, a bad address: Ray's own words
                where = f"--ray-address {self.address}: cannot join the Ray cluster" if not local \
                    else "--ray: cannot start a local Ray"
                raise ExecutorError(f"{where}: {exc}", address=self.address) from None
            self._started = True
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = min(self.workers, cpus) if self.workers else max(1, cpus)
        self.name = f"Ray ({self.address or 'local'}, {self.workers} at a time)"
        self._remote = ray.remote(num_cpus=1)(_call)

    def map(self, function: Callable[[T], R], tasks: Sequence[T]) -> Generator[tuple[int, R], None, None]:
        """See :meth:`Executor.map`; at most :attr:`workers` tasks are submitted at a time, so
        that an interrupt has few to cancel."""
        tasks = list(tasks)
        if not tasks:
            return
        if self._remote is None:
            self._connect()
        ray = self._ray
        waiting = iter(enumerate(tasks))
        pending: dict[Any, int] = {}

        def submit() -> None:
            for i, task in waiting:
                pending[self._remote.remote(function, task)] = i
                if len(pending) >= self.workers:
                    return

        submit()
        try:
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                ref = done[0]
                i = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:  # the task's own exception, as it was
                    cause = getattr(exc, "cause", None)
                    raise (cause if isinstance(cause, BaseException) else exc) from None
                except ray.exceptions.RayError as exc:  # a worker or node lost, out of memory
                    raise ExecutorError(f"Ray lost a run: {type(exc).__name__}: "
                                        f"{str(exc).splitlines()[0] if str(exc) else ''}") from None
                submit()
                yield i, result
        except BaseException:
            for ref in pending:
                ray.cancel(ref, force=True)
            raise

    def close(self) -> None:
        """Stop the local Ray instance this executor started (a cluster joined is left as it
        is, and this process leaves it)."""
        if self._started:
            self._ray.shutdown()
            self._started = False
        self._remote = None


def choose_executor(workers: int | None = None, ray: bool = False,
                    ray_address: str | None = None) -> Executor:
    """The executor the command line's ``--workers``, ``--ray`` and ``--ray-address`` choose
    (``--ray-address`` implies ``--ray``)."""
    if ray or ray_address is not None:
        return RayExecutor(workers, ray_address)
    return ProcessExecutor(workers)
