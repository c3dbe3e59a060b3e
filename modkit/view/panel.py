"""The viewer side of ``modkit view``: the marks drawn over the robot (:mod:`modkit.view.scene`),
kept on the pose the browser shows, and the "modkit" panel beside the Studio's own: the limb
table (as ``modkit show`` prints it), and for a replay its timeline (play, pause, speed, a
slider to scrub), the stage and time, the limbs' phases and which feet are in stance.

Also the Studio application as modkit runs it (:class:`StudioApp`): MuJoCo Studio's own,
except that it writes no settings file into the user's home (``~/.mujoco.ini``) on its own.
"""

from __future__ import annotations

import mujoco
from mujoco.studio import app as studio_app
from mujoco.studio import messages, plugin, ux
from mujoco.studio.dear_imgui import dear_imgui as imgui

from modkit.assembly.limbs import LimbMap
from modkit.view.player import SPEEDS, ReplayControl, ReplayStatus
from modkit.view.scene import Moment, ViewScene, marks

PANEL = "modkit"


class StudioApp(studio_app.App):
    """MuJoCo Studio's application without its unasked writes of ``~/.mujoco.ini`` (a moved
    window, a theme chosen, the end of a session): View > Save Config still saves it."""

    def build_gui(self) -> None:
        """The Studio's interface, its wish to save its layout dropped first."""
        imgui.GetIO().WantSaveIniSettings = False
        super().build_gui()

    @messages.handler(priority=messages.Priority.INTERNAL)
    def _on_exit(self, _: messages.ExitEvent) -> None:
        pass

    @messages.handler(priority=messages.Priority.INTERNAL)
    def _on_theme(self, event: plugin.ThemeEvent) -> None:
        if event.theme != self.theme:  # type: ignore[has-type]
            self.theme = event.theme
            ux.setup_theme(self.theme)


def limb_rows(limb_map: LimbMap) -> list[tuple[str, ...]]:
    """A row per limb: its label, its paper (ccw) index, its lift and swing servos with their
    signs, and its load cell."""
    sign = {s.name: f"{s.sign:+d}"[0] for s in limb_map.servos}
    rows: list[tuple[str, ...]] = []
    for l in limb_map.limbs:
        rows.append((l.label, str(l.ccw_index), f"{l.lift} {sign.get(l.lift, '')}" if l.lift else "-",
                     f"{l.swing} {sign.get(l.swing, '')}" if l.swing else "-",
                     l.load_cell.part if l.load_cell else "-"))
    return rows


class ModkitPanel(plugin.ViewerPlugin):
    """The marks of ``scene`` on the shown pose, and the panel of ``limb_map`` (with a replay's
    timeline when the simulation side plays one: it sends :class:`ReplayStatus`); with
    ``follow``, the camera tracks the robot's body (a walk leaves the free camera's view)."""

    def __init__(self, scene: ViewScene, limb_map: LimbMap, note: str | None = None, labels: bool = True,
                 follow: bool = False):
        self.scene, self.rows, self.note = scene, limb_rows(limb_map), note
        self.status: ReplayStatus | None = None
        self.labels, self.follow = labels, follow
        self.app: studio_app.App | None = None

    @messages.handler
    def _on_app(self, event: studio_app.InitEvent) -> None:
        self.app = event.app

    def remark(self) -> None:
        """The marks again, on the viewer's present pose."""
        moment = self.status.moment if self.status is not None else Moment()
        self.viewer.extra_geoms[:] = marks(self.scene, self.viewer.data, moment, self.labels)

    @messages.handler(priority=messages.Priority.LIBRARY)
    def _on_state(self, _: messages.StateSnapshot) -> None:
        self.remark()  # after the viewer's own handler has set the pose (CRITICAL)

    @messages.handler(priority=messages.Priority.LOWEST)
    def _on_post_model(self, _: messages.PostModelEvent) -> None:
        """After the Studio's own (which aligns its camera on the model)."""
        self.viewer.vis_options.label = int(mujoco.mjtLabel.mjLABEL_SELECTION)  # geoms' own labels: ours
        if self.follow:
            camera = self.viewer.camera
            camera.type = int(mujoco.mjtCamera.mjCAMERA_TRACKING)
            camera.trackbodyid, camera.fixedcamid = self.scene.root_body, -1
            if self.app is not None:
                self.app.ux_state.camera_index = ux.TRACKING_CAMERA_IDX
        self.remark()

    @messages.handler
    def _on_replay(self, status: ReplayStatus) -> None:
        self.status = status
        self.remark()

    @messages.handler
    def _on_build_gui(self, _: messages.BuildGuiEvent) -> None:
        self.submit_hosted_gui(PANEL, self._build, description="modkit: the limb map and the replay")

    def _build(self) -> None:
        imgui.TextUnformatted(f"{self.scene.robot}: {len(self.rows)} limbs, {len(self.scene.servos)} servos")
        if self.note:
            imgui.TextWrapped(self.note)
        changed, labels = imgui.Checkbox("labels", self.labels)
        if changed:
            self.labels = labels
            self.remark()
        if self.status is not None:
            self._timeline(self.status)
        imgui.SeparatorText("limbs (paper index): lift, swing servo (sign), load cell")
        for label, ccw, lift, swing, cell in self.rows:
            imgui.TextWrapped(f"{label} ({ccw}): {lift}, {swing}, {cell}")
        imgui.SeparatorText("marks")
        imgui.TextWrapped("feet: green in stance, grey in swing; servos: lift orange, swing purple, "
                          "other grey; load cells green; the forward arrow red")

    def _timeline(self, s: ReplayStatus) -> None:
        if s.live:
            pace = "as fast as it steps" if s.speed <= 0 else f"{s.speed:g}x real time"
            imgui.TextUnformatted(f"live, {pace}")
            imgui.TextWrapped(s.caption)
            return
        if imgui.Button("pause" if s.playing else "play"):
            self.viewer.send_to_sim(ReplayControl(playing=not s.playing))
        for k, speed in enumerate(SPEEDS):
            if k % 4:
                imgui.SameLine()
            if imgui.RadioButton(f"{speed:g}x", abs(s.speed - speed) < 1e-9):
                self.viewer.send_to_sim(ReplayControl(speed=speed))
        changed, clock = imgui.SliderFloat("s", s.clock, s.start, max(s.end, s.start + 1e-3), "%.2f")
        if changed:
            self.viewer.send_to_sim(ReplayControl(seek=clock, playing=False))
        imgui.TextWrapped(s.caption)
