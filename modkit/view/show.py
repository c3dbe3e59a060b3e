"""``modkit view``: a design or a run folder served to the browser until the command is stopped.

A design is shown at its neutral pose, the physics paused: the Studio's Joints panel moves each
servo (to see its role), and Run lets it settle on its feet with every servo holding its neutral
angle. A run folder is replayed (:class:`~modkit.view.player.ReplayPlayer`).
"""

from __future__ import annotations

import contextlib
import copy
from collections.abc import Callable, Iterator

from mujoco.studio import app as studio_app
from mujoco.studio import messages, sim, sim_history, step_control

from modkit.export.compiler import CompiledRobot
from modkit.view.live import LiveView
from modkit.view.panel import PANEL, ModkitPanel, StudioApp
from modkit.view.player import OneModel, ReplayPlayer
from modkit.view.scene import ViewScene
from modkit.view.server import Served, run_until_closed, serving
from modkit.view.target import ViewTarget


def studio_config() -> studio_app.Config:
    """The Studio's panels as ``modkit view`` opens them: its options on the left, the modkit
    panel on the right (the Inspector, with the Joints, beside it)."""
    return studio_app.Config(hosted_guis={PANEL: studio_app.HostedGuiConfig(open=True, dock="right")})


def view(target: ViewTarget, *, host: str = "localhost", port: int = 0, speed: float = 1.0,
         paused: bool = False, at_walk: bool = False, loop: bool = False, labels: bool = True,
         on_ready: Callable[[Served], None] | None = None, verbose: bool = False) -> None:
    """Serve ``target`` until the command is stopped (or the viewer closes): a replay played at
    ``speed`` from its start (from its walk's with ``at_walk``), paused there when ``paused``,
    again and again with ``loop``; a
    design at its neutral pose; the marks with their text when ``labels``. ``on_ready`` hears of
    the viewer's address once it listens."""
    panel = ModkitPanel(target.scene, target.limb_map, target.no_replay, labels,
                        follow=target.replay is not None)
    if target.replay is not None:
        start = target.replay.walk_start if at_walk else None
        sim_plugins: list = [OneModel(), ReplayPlayer(target.replay, speed, not paused, start, loop)]
    else:
        sim_plugins = [OneModel(), step_control.StepControl(), sim_history.SimHistory()]
    with serving(target.model, [StudioApp(studio_config()), panel], sim_plugins, title=target.title,
                 host=host, port=port, verbose=verbose) as served:
        handle = served.handle
        if target.replay is None:
            neutral = 0 if target.model.nkey else None
            handle.dispatch(messages.ResetEvent(key=neutral))  # type: ignore[attr-defined]
            handle.dispatch(messages.RequestPauseEvent(pause_state=sim.PauseState.NORMAL_PAUSED))  # type: ignore[attr-defined]
        if on_ready is not None:
            on_ready(served)
        run_until_closed(served)


@contextlib.contextmanager
def watching(compiled: CompiledRobot, *, host: str = "localhost", port: int = 0, speed: float = 1.0,
             verbose: bool = False) -> Iterator[tuple[Served, LiveView]]:
    """``compiled`` served while the block runs, and the :class:`~modkit.view.live.LiveView`
    watcher that shows a run of it there at ``speed`` times real time (``modkit run --view``). The
    viewer has its own copy of the model: the run's is never touched."""
    model = copy.deepcopy(compiled.model)
    m = compiled.limb_map
    panel = ModkitPanel(ViewScene.of(model, m), m, follow=True)
    with serving(model, [StudioApp(studio_config()), panel], [OneModel()], title=compiled.name,
                 host=host, port=port, verbose=verbose) as served:
        servos, limbs = tuple(s.name for s in m.servos), tuple(l.label for l in m.limbs)
        yield served, LiveView(served, servos, limbs, speed)
