"""Issue 30 in a real browser: ``modkit view`` serves a design and a run folder's replay to
headless Chromium, which draws the robot where its model puts it (its body's colour where
the body is, at the middle of the viewer, on which the Studio's camera is aligned), moves its
legs as the replay plays, and shows the labels; the server listens on this machine only,
writes nothing into the user's home, and ends with the command (Ctrl-C or SIGTERM) with
nothing left listening. CI installs Debian's chromium (``.ci/run``); elsewhere these tests are
skipped without it."""

from __future__ import annotations

import colorsys
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from browser import CHROMIUM, Browser, free_port
from conftest import REPO, compiled

pytestmark = pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"),
                                reason="no chromium (CI installs it: .ci/run)")
START = 60.0  # s: the longest a viewer may take to listen (the first compiles the design)


class Server:
    """``python -m modkit ARGS`` in a process of its own, its stdout and stderr read as they come
    (``output`` both, ``stdout`` the one), with a home folder of its own (to see that nothing is
    written into it)."""

    def __init__(self, args: list[str], home: Path):
        home.mkdir(parents=True, exist_ok=True)
        self.home = home
        env = {**os.environ, "HOME": str(home), "PYTHONPATH": str(REPO)}
        self.process = subprocess.Popen([sys.executable, "-m", "modkit", *args], cwd=REPO, env=env,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.lines: queue.Queue[str] = queue.Queue()
        self.output: list[str] = []
        self.stdout: list[str] = []
        readers = [threading.Thread(target=self._read, args=(stream, kept), daemon=True)
                   for stream, kept in ((self.process.stdout, self.stdout), (self.process.stderr, None))]
        for r in readers:
            r.start()
        self.readers = readers

    def _read(self, stream, kept) -> None:
        for line in stream:
            self.output.append(line)
            if kept is not None:
                kept.append(line)
            self.lines.put(line)

    def wait_for(self, words: str, timeout: float = START) -> str:
        """The first line of either stream that holds ``words``, said already or within ``timeout`` s
        (stdout and stderr are read apart, so their lines may come in either order)."""
        deadline = time.monotonic() + timeout
        while True:
            said = next((line for line in list(self.output) if words in line), None)
            if said is not None:
                return said
            try:
                line = self.lines.get(timeout=max(0.1, deadline - time.monotonic()))
            except queue.Empty:
                said = "".join(self.output)[-2000:]
                raise AssertionError(f"no {words!r} in {timeout:g} s: {said}") from None
            if words in line:
                return line

    def stop(self, signum: int = signal.SIGINT, timeout: float = 20.0) -> int:
        self.process.send_signal(signum)
        try:
            code = self.process.wait(timeout)
            for r in self.readers:
                r.join(5)
            return code
        finally:
            if self.process.poll() is None:
                self.process.kill()
                self.process.wait()


def listening(port: int) -> list[str]:
    """The local addresses (hex, as /proc/net/tcp{,6} give them) that listen on ``port``."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for row in Path(table).read_text().splitlines()[1:]:
            fields = row.split()
            address, state = fields[1], fields[3]
            if state == "0A" and int(address.split(":")[1], 16) == port:  # 0A: LISTEN
                found.append(address.split(":")[0])
    return found


def body_colour_near_centre(shot: np.ndarray, rgb) -> int:
    """How many pixels of the middle of the page have the hue of ``rgb`` (0-1), saturated and lit."""
    h, w, _ = shot.shape
    middle = shot[int(0.25 * h):int(0.75 * h), int(0.3 * w):int(0.7 * w)].reshape(-1, 3) / 255.0
    want = colorsys.rgb_to_hsv(*rgb)[0]
    mx, mn = middle.max(axis=1), middle.min(axis=1)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0)
    hue = np.array([colorsys.rgb_to_hsv(*p)[0] for p in middle[(sat > 0.35) & (mx > 0.25)]])
    return int((np.abs(hue - want) < 0.04).sum()) if len(hue) else 0


def body_rgb(name: str):
    robot = compiled(name)
    m, root = robot.model, robot.index.root_body
    g = next(g for g in range(m.ngeom) if m.geom_bodyid[g] == root)
    return tuple(float(x) for x in m.geom_rgba[g][:3])


@pytest.fixture(scope="module")
def browser():
    b = Browser()
    yield b
    b.close()


def _drawn(browser, url: str, rgb) -> np.ndarray:
    browser.goto(url)
    browser.wait_for(lambda s: body_colour_near_centre(s, rgb) > 400)
    time.sleep(2.0)  # the page's first frames settle (the camera, the panels)
    return browser.screenshot()


def test_a_design_is_drawn_where_its_model_puts_it_labelled_on_this_machine_only(browser, tmp_path):
    rgb = body_rgb("quadruped")
    ports = free_port(), free_port()
    labelled = Server(["view", "quadruped", "--port", str(ports[0])], tmp_path / "home")
    plain = Server(["view", "quadruped", "--port", str(ports[1]), "--no-labels"], tmp_path / "home2")
    try:
        line = labelled.wait_for("modkit view:")
        assert f"http://localhost:{ports[0]}/" in line
        plain.wait_for("modkit view:")
        assert listening(ports[0]) == ["0100007F"]  # 127.0.0.1, and no other interface
        with_labels = _drawn(browser, f"http://localhost:{ports[0]}/", rgb)
        assert body_colour_near_centre(with_labels, rgb) > 400
        without = _drawn(browser, f"http://localhost:{ports[1]}/", rgb)
        # the same robot from the same camera: the two differ by the labels' text only
        differ = np.abs(with_labels.astype(int) - without.astype(int)).max(axis=2) > 60
        h, w = differ.shape
        assert differ[int(0.1 * h):int(0.9 * h), int(0.25 * w):int(0.75 * w)].sum() > 150
        assert labelled.stop(signal.SIGINT) == 130 and plain.stop(signal.SIGTERM) == 143
        assert listening(ports[0]) == [] and listening(ports[1]) == []
        assert list((tmp_path / "home").iterdir()) == [] and list((tmp_path / "home2").iterdir()) == []
    finally:
        for s in (labelled, plain):
            if s.process.poll() is None:
                s.process.kill()


def test_a_replay_moves_the_legs_and_ends_with_the_command(browser, run_folder, tmp_path):
    rgb = body_rgb("quadruped")
    port = free_port()
    server = Server(["view", str(run_folder), "--port", str(port), "--walk", "--loop", "--json"],
                    tmp_path / "home")
    try:
        assert "replaying" in server.wait_for("modkit view:")
        first = _drawn(browser, f"http://localhost:{port}/", rgb)
        time.sleep(2.5)
        second = browser.screenshot()
        h, w, _ = first.shape
        middle = (slice(int(0.2 * h), int(0.85 * h)), slice(int(0.3 * w), int(0.7 * w)))
        moved = np.abs(first[middle].astype(int) - second[middle].astype(int)).max(axis=2) > 40
        assert moved.sum() > 300  # the legs (and the body a little) moved between the two
        assert body_colour_near_centre(second, rgb) > 400
        browser.goto("about:blank")
        assert server.stop(signal.SIGTERM) == 143
        assert listening(port) == []
        assert "interrupted (SIGTERM)" in "".join(server.output)
        # --json: its one document alone on stdout, MuJoCo's banner and logs (from C too) elsewhere
        document = json.loads("".join(server.stdout))
        assert document == {"url": f"http://localhost:{port}/", "robot": "quadruped", "replay": True,
                            "public": False}
    finally:
        if server.process.poll() is None:
            server.process.kill()


def test_every_interface_only_when_asked_and_then_with_a_warning(tmp_path):
    port = free_port()
    server = Server(["view", "quadruped", "--port", str(port), "--host", "all"], tmp_path / "home")
    try:
        server.wait_for("modkit view:")
        server.wait_for("listens on every interface")
        assert listening(port) == ["00000000000000000000000000000000"]  # ::, IPv4 mapped too
        assert server.stop() == 130
    finally:
        if server.process.poll() is None:
            server.process.kill()


def test_a_host_it_cannot_bind_and_a_folder_that_is_not_a_run_are_one_message_each(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO), "HOME": str(tmp_path)}
    bad = subprocess.run([sys.executable, "-m", "modkit", "view", "quadruped", "--host", "10.1.2.3"],
                         cwd=REPO, env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "--host '10.1.2.3'" in bad.stderr and "Traceback" not in bad.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    bad = subprocess.run([sys.executable, "-m", "modkit", "view", str(empty)],
                         cwd=REPO, env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "neither a run folder nor" in bad.stderr and "Traceback" not in bad.stderr


def test_a_run_watched_live_writes_the_summary_of_a_run_not_watched(tmp_path, run_folder):
    port = free_port()
    out = tmp_path / "watched"
    server = Server(["run", "quadruped", "--duration", "4", "--no-video", "-o", str(out), "--view",
                     "--view-speed", "0", "--port", str(port)], tmp_path / "home")
    try:
        server.wait_for("modkit run --view:")
        assert server.process.wait(300) == 0
    finally:
        if server.process.poll() is None:
            server.process.kill()
    assert listening(port) == []
    watched, plain = (json.loads((p / "summary.json").read_text()) for p in (out, run_folder))
    for d in (watched, plain):
        d.pop("wall_time")
    assert watched == plain
    assert (out / "replay.npz").read_bytes() == (run_folder / "replay.npz").read_bytes()

