"""A headless Chromium driven over the DevTools protocol (its WebSocket, with the ``websockets``
package that MuJoCo's viewer brings): open a page, take screenshots as a user would see it.
Debian's ``chromium`` (``.ci/run`` installs it), drawing WebGL in software (SwiftShader)."""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.request

import numpy as np

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SIZE = (1200, 800)  # the window; the page's viewport is a little shorter (the headless frame)


class Browser:
    """One headless Chromium with one page (``goto``, ``screenshot``), ended by ``close``."""

    def __init__(self):
        from websockets.sync.client import connect

        assert CHROMIUM, "no chromium"
        self.profile = tempfile.mkdtemp(prefix="modkit-chromium-")
        self.process = subprocess.Popen(
            [CHROMIUM, "--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--no-sandbox", "--no-first-run", f"--window-size={SIZE[0]},{SIZE[1]}",
             "--remote-debugging-port=0", f"--user-data-dir={self.profile}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.monotonic() + 30
        while not (os.path.exists(port_file) and open(port_file).read().strip()):
            if time.monotonic() > deadline or self.process.poll() is not None:
                self.close()
                raise RuntimeError("chromium did not start")
            time.sleep(0.1)
        port = open(port_file).read().split()[0]
        pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        self._stack = contextlib.ExitStack()
        page = next(p for p in pages if p["type"] == "page")["webSocketDebuggerUrl"]
        self.ws = self._stack.enter_context(connect(page, max_size=None, open_timeout=10))
        self._id = 0
        self.call("Page.enable")

    def call(self, method: str, **params):
        self._id += 1
        self.ws.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            reply = json.loads(self.ws.recv(timeout=120))
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})

    def goto(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def screenshot(self, retries: int = 20) -> np.ndarray:
        """The page as an (H, W, 3) uint8 array (taken again a moment later while the page is
        between two loads: MuJoCo's viewer reloads it when its model arrives)."""
        from PIL import Image

        for _ in range(retries):
            try:
                data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
                return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))
            except RuntimeError as exc:
                if "Not attached" not in str(exc):
                    raise
                time.sleep(0.5)
        raise RuntimeError("the page stayed between two loads")

    def wait_for(self, test, timeout: float = 150.0, every: float = 2.0) -> np.ndarray:
        """Screenshots until ``test(shot)`` holds; the last one (AssertionError after ``timeout`` s)."""
        deadline = time.monotonic() + timeout
        while True:
            shot = self.screenshot()
            if test(shot):
                return shot
            if time.monotonic() > deadline:
                raise AssertionError(f"the page did not show what was expected within {timeout:g} s")
            time.sleep(every)

    def close(self) -> None:
        try:
            if getattr(self, "_stack", None) is not None:
                self._stack.close()
        finally:
            if self.process.poll() is None:
                os.killpg(self.process.pid, 15)
                try:
                    self.process.wait(10)
                except subprocess.TimeoutExpired:
                    os.killpg(self.process.pid, 9)
                    self.process.wait()
            shutil.rmtree(self.profile, ignore_errors=True)


def near(shot: np.ndarray, rgb, tolerance: float = 40.0) -> np.ndarray:
    """Where ``shot``'s pixels are within ``tolerance`` (0-255, per channel) of colour ``rgb``."""
    return (np.abs(shot.astype(int) - np.asarray(rgb, dtype=int)) <= tolerance).all(axis=2)


def free_port() -> int:
    """A port nothing listens on now (the OS's choice)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
