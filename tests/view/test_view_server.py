"""Issue 30: the viewer is served in this process, on this machine only unless asked, and ends
with its block: nothing listens after it, no thread of it is left; a port taken and a host
MuJoCo cannot bind are one message each."""

from __future__ import annotations

import socket
import urllib.request

import pytest
from browser import free_port
from conftest import compiled

from modkit.view.panel import ModkitPanel, StudioApp, limb_rows
from modkit.view.player import OneModel
from modkit.view.scene import ViewScene
from modkit.view.server import ViewerUnavailable, check_host, serving, threads_left
from modkit.view.show import studio_config


def _plugins(robot):
    scene = ViewScene.of(robot.model, robot.limb_map)
    return [StudioApp(studio_config()), ModkitPanel(scene, robot.limb_map)]


def _refused(host: str, port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(2)
        return s.connect_ex((host, port)) != 0


def _other_address() -> str | None:
    """An address of this machine that is not the loopback, if it has one."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.255.255.255", 1))  # no packet is sent: only the route is chosen
            address = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address


def test_the_viewer_serves_its_page_here_only_and_ends_with_its_block():
    robot = compiled("quadruped")
    port = free_port()
    before = set(threads_left())
    with serving(robot.model, _plugins(robot), [OneModel()], title="quadruped", port=port) as served:
        assert served.url == f"http://localhost:{port}/" and not served.public
        page = urllib.request.urlopen(served.url, timeout=10).read().decode()
        assert "<html" in page.lower()
        other = _other_address()
        if other is not None:
            assert _refused(other, port)  # not on this machine's other interfaces
        served.handle.sync()
    assert _refused("127.0.0.1", port)
    assert set(threads_left()) <= before  # the viewer's threads have ended


def test_a_port_in_use_is_one_message():
    robot = compiled("quadruped")
    before = set(threads_left())
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(ViewerUnavailable, match=f"no viewer: .*{port}"):
            with serving(robot.model, _plugins(robot), [OneModel()], title="quadruped", port=port):
                pass
    assert set(threads_left()) <= before


def test_the_hosts_it_can_bind_are_this_machine_or_every_interface():
    assert check_host("localhost") is False and check_host("127.0.0.1") is False
    assert check_host("all") is True and check_host("0.0.0.0") is True and check_host("::") is True
    with pytest.raises(ViewerUnavailable, match="either on this machine only"):
        check_host("192.168.1.7")


def test_the_panels_limb_table_is_the_limb_maps():
    robot = compiled("hexapod")
    rows = limb_rows(robot.limb_map)
    assert [r[0] for r in rows] == [l.label for l in robot.limb_map.limbs]
    assert [r[1] for r in rows] == [str(i) for i in range(1, 7)]
    signs = {s.name: s.sign for s in robot.limb_map.servos}
    lift = robot.limb_map.limbs[0].lift
    assert rows[0][2] == f"{lift} {'+' if signs[lift] > 0 else '-'}"


def test_a_mujoco_without_the_web_viewer_is_one_message(monkeypatch):
    import sys

    for name in ("mujoco.studio", "mujoco.studio.launch_thread", "mujoco.studio.viewer_protocol",
                 "mujoco.studio.web_viewer"):
        monkeypatch.setitem(sys.modules, name, None)  # as MuJoCo 4.0, which has no mujoco.studio
    robot = compiled("quadruped")
    with pytest.raises(ViewerUnavailable, match="has no web viewer .*needs MuJoCo 4.2"):
        with serving(robot.model, [], [], title="quadruped"):
            pass
