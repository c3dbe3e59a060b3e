"""MuJoCo Studio's web viewer as ``modkit view`` serves it (``mujoco.studio``, MuJoCo 4.2): in this
process, on a thread of its own, bound to this machine unless asked otherwise, accepting no
dropped file and loading no other model, and closed with the command (Ctrl-C and SIGTERM
included: the browsers' connections end with it, and no process is left behind).

:func:`serving` is the one place that starts it: ``modkit view`` for a design or a run folder
(:mod:`modkit.view.show`), and ``modkit run --view`` for a run as it runs (:mod:`modkit.view.live`).
"""

from __future__ import annotations

import contextlib
import logging
import queue
import sys
import threading
from collections.abc import Iterator
from dataclasses import dataclass

import mujoco

from modkit.errors import ModkitError

LOCAL_HOSTS = ("localhost", "127.0.0.1")  # --host values that keep the viewer on this machine
EVERY_HOST = ("0.0.0.0", "::", "all")  # --host values that open it to every interface
START_SECONDS = 30.0  # the longest the viewer may take to listen


class ViewerUnavailable(ModkitError):
    """Why no viewer could be served (an old MuJoCo, a port taken, a host MuJoCo cannot bind)."""


@dataclass(frozen=True)
class Served:
    """A running viewer: the handle its simulation side is driven through, and its address."""

    handle: object  # mujoco.studio.viewer_handle.ViewerHandle
    url: str
    public: bool


def check_host(host: str) -> bool:
    """Whether ``host`` opens the viewer to other machines (ViewerUnavailable for a host that
    MuJoCo's viewer cannot bind: it binds this machine's loopback or every interface)."""
    if host in LOCAL_HOSTS:
        return False
    if host in EVERY_HOST:
        return True
    raise ViewerUnavailable(f"--host {host!r}: MuJoCo's web viewer listens either on this machine only "
                            f"({' or '.join(LOCAL_HOSTS)}, the default) or on every interface "
                            f"({', '.join(EVERY_HOST)})")


def _studio():
    """``mujoco.studio``'s modules, or ViewerUnavailable naming the MuJoCo that lacks them."""
    try:
        from mujoco.studio import launch_thread, viewer_protocol, web_viewer
    except ImportError as exc:
        raise ViewerUnavailable(f"MuJoCo {mujoco.__version__} has no web viewer ({exc}); modkit view needs "
                                "MuJoCo 4.2 or later with mujoco-studio "
                                "(pip install -c constraints.txt .)") from None
    return launch_thread, viewer_protocol, web_viewer


@contextlib.contextmanager
def serving(model: mujoco.MjModel, viewer_plugins: list, sim_plugins: list, *, title: str,
            host: str = "localhost", port: int = 0, verbose: bool = False) -> Iterator[Served]:
    """Serve ``model`` with the plugins on ``host`` (:func:`check_host`) and ``port`` (0: the
    first free one from 8080) while the block runs; closed when it ends, however it ends."""
    public = check_host(host)
    launch_thread, viewer_protocol, web_viewer = _studio()
    logging.getLogger("WebServer").setLevel(logging.INFO if verbose else logging.WARNING)
    bound: queue.Queue = queue.Queue()

    class Viewer(web_viewer.WebViewer):  # type: ignore[name-defined]
        """The web viewer, refusing dropped files (they are dropped unread: nothing is written)."""

        def __init__(self, *args, **kwargs):
            try:
                with contextlib.redirect_stdout(sys.stderr):  # its banner: stdout holds --json's document
                    super().__init__(*args, **kwargs)
            except BaseException as exc:
                bound.put(exc)
                raise
            bound.put(self._http_port)

        def get_drop_file(self) -> str:
            with contextlib.suppress(queue.Empty):
                while True:
                    self._drop_queue.get_nowait()
            return ""

    config = viewer_protocol.ViewerConfig(title=f"modkit view: {title}", gfx="web", http_port=port,
                                          private=not public)

    def target(endpoint) -> None:
        viewer_protocol.run_viewer_loop(Viewer(config, endpoint, plugins=viewer_plugins))

    handle = launch_thread.launch_thread(target, sim_plugins=sim_plugins)
    try:
        got = bound.get(timeout=START_SECONDS)
    except queue.Empty:
        got = TimeoutError(f"MuJoCo's web viewer did not start listening within {START_SECONDS:g} s")
    if isinstance(got, BaseException):
        with contextlib.suppress(Exception):  # the viewer thread's own error, said below
            handle.close()
        raise ViewerUnavailable(f"no viewer: {got}")
    with handle:
        handle.set_model(model)
        yield Served(handle, f"http://localhost:{got}/", public)


def run_until_closed(served: Served) -> None:
    """Sync the viewer until it closes or the command is stopped (KeyboardInterrupt, which the
    caller's ``serving`` block turns into a clean close)."""
    handle = served.handle
    while handle.is_running():  # type: ignore[attr-defined]
        handle.sync()  # type: ignore[attr-defined]


def threads_left() -> list[str]:
    """The names of the threads besides the main one still running: the viewer's are among them
    while :func:`serving` serves, and gone once it has ended (its tests compare before and after)."""
    return [t.name for t in threading.enumerate() if t is not threading.main_thread() and t.is_alive()]
