"""Still pictures of a design at its neutral pose, to see what a YAML file made before running it.

One PNG of three panels, rendered offscreen by MuJoCo (EGL or OSMesa, no shadows) and annotated
with matplotlib (without pyplot: a figure of :func:`modkit.report.drawing.figure`, written by
:func:`modkit.report.drawing.png`):

* **perspective**, from the front right and above, on the floor;
* **top**, orthographic, forward to the right and left upwards, in cm from the body's centre;
* **side**, orthographic, seen from the right: forward to the right, height above the floor.

Every panel labels each limb at its foot with its label and the paper's counter-clockwise index
(``R1 (2)``: :mod:`modkit.assembly.limbs`), marks each servo by its derived role (lift, swing,
other; ringed in red when the limb map warns that its role is ambiguous) and each load cell,
and draws the forward arrow. :func:`render_design` returns the PNG in memory with the list of
what it drew; :func:`write_picture` writes it to a file of its own, and a command that writes an
output folder writes the bytes through :class:`modkit.io.outputs.OutputFolder`.
"""

from __future__ import annotations

import copy
import hashlib
import math
import os
import time
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from modkit._version import __version__
from modkit.design.graph import Role
from modkit.errors import ModkitError
from modkit.export.compiler import CompiledRobot  # first: modkit.export picks MuJoCo's GL backend
from modkit.io.outputs import OutputRefused, atomic_path
from modkit.report.drawing import PNG_SIGNATURE, collection_paused, figure, png, png_chunk
from modkit.report.gl import missing_backend
from modkit.signals import signals_held

if TYPE_CHECKING:
    import mujoco

PANEL = (400, 300)  # px, width and height of each rendered panel (the model's offscreen buffer is 640 x 480)
DPI = 100
SOFTWARE = f"modkit {__version__} render"  # the PNG's Software text: how a picture of modkit's is known
SEAL = b"modkit-sha256"  # the key of a picture's last text chunk: the SHA-256 of every byte before it
MAX_PICTURE = 64 << 20  # bytes: a larger file is not a picture of modkit's
PERSPECTIVE = {"elevation": -30.0, "from_front": 0.55, "from_right": 0.85}  # camera direction
MARGIN = 0.035  # m of room around the robot in the orthographic panels, for the labels
MIN_RADIUS = 0.05  # m: the perspective camera frames at least a sphere of this radius
LABEL_OFFSET = 0.03  # m: a limb's label sits this far out from its foot (top view)
ARROW = (0.02, 0.06)  # m: the forward arrow starts this far ahead of the robot and is this long
# m: the room a limb's label takes ahead of its anchor (top view), where it would cover the arrow;
# estimate: "P1 (4)" at 7 pt is 0.3 in, about 3 cm at the top panel's scale of a 30 cm robot
LABEL_ROOM = 0.035
# m either side of the arrow's line where a limb label (about 1.5 cm high at that scale, centred
# on its anchor) would cover it; estimate. The word "forward" moves below the arrow where a label
# covers it above (_clear_word).
ARROW_LANE = (-0.025, 0.025)
ROLE_STYLE = {Role.LIFT: ("^", "#e66101", "lift servo"), Role.SWING: ("D", "#5e3c99", "swing servo"),
              Role.OTHER: ("o", "#8c8c8c", "other servo"), Role.BODY: ("h", "#d95f02", "body servo")}
CELL_STYLE = ("s", "#1b9e77", "load cell")
AMBIGUOUS = "ambiguous-role"  # the limb map's warning code (modkit.assembly.limbs)
_GL_FAILURE: list[str] = []  # why offscreen OpenGL failed in this process, once it has
BACKGROUND = "#f4f4f4"  # behind the robot in the orthographic panels, under their grid


class NoPicture(ModkitError):
    """Why no picture could be rendered (no offscreen OpenGL)."""


@dataclass(frozen=True)
class PictureLabel:
    """One thing drawn on a panel: a limb's label (``kind`` "limb", ``text`` "R1 (2)"), a servo
    (``kind`` its role, ``text`` its name; "ambiguous role" for the red ring round one), a load
    cell (its part) or an end of the forward arrow, at pixel ``xy`` of the rendered panel (from
    its top left corner)."""

    panel: str
    kind: str
    text: str
    xy: tuple[float, float]


@dataclass(frozen=True)
class DesignPicture:
    """A rendered picture of a design: the PNG, its size in pixels, what was drawn on it, the
    panels' names and size, and how long the rendering took (s)."""

    design: str
    png: bytes = field(repr=False)
    width: int
    height: int
    labels: tuple[PictureLabel, ...]
    panels: tuple[str, ...]
    panel_size: tuple[int, int]
    render_time: float

    def drawn(self, panel: str, kind: str | None = None) -> list[PictureLabel]:
        """What was drawn on ``panel``, only of ``kind`` if given."""
        return [l for l in self.labels if l.panel == panel and kind in (None, l.kind)]


@dataclass(frozen=True)
class _Projection:
    """How world points map to the pixels of a panel: the camera (the mean of MuJoCo's two
    eyes), orthographic or perspective, and the half height of its frustum."""

    pos: np.ndarray
    forward: np.ndarray
    up: np.ndarray
    orthographic: bool
    half_height: float  # m (orthographic) or at the near plane (perspective)
    near: float
    size: tuple[int, int]

    @property
    def right(self) -> np.ndarray:
        return np.cross(self.forward, self.up)

    def pixels(self, points) -> np.ndarray:
        """Pixel coordinates (from the top left) of world ``points`` (N x 3)."""
        p = np.atleast_2d(np.asarray(points, dtype=float)) - self.pos
        x, y, z = p @ self.right, p @ self.up, p @ self.forward
        if not self.orthographic:
            x, y = x * self.near / z, y * self.near / z
        w, h = self.size
        half_w = self.half_height * w / h
        return np.column_stack([(x + half_w) / (2 * half_w) * w,
                                (self.half_height - y) / (2 * self.half_height) * h])


@dataclass(frozen=True)
class _View(_Projection):
    """A rendered panel ``name``, its image and the geom at each of its pixels, with its
    projection."""

    name: str
    image: np.ndarray  # RGB, or RGBA with a transparent background (orthographic)
    segmentation: np.ndarray  # the geom id drawn at each pixel, -1 for none


def _heading_deg(v: np.ndarray) -> float:
    return math.degrees(math.atan2(float(v[1]), float(v[0])))


def _robot_box(model: mujoco.MjModel, data: mujoco.MjData, visual_group: int) -> np.ndarray:
    """The corners (N x 3) of the world-aligned boxes around every visible robot geom."""
    corners = []
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == 0 or model.geom_group[g] != visual_group:
            continue
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        R = data.geom_xmat[g].reshape(3, 3)
        corners.append(data.geom_xpos[g] + (centre + signs * half) @ R.T)
    return np.concatenate(corners) if corners else np.zeros((1, 3))


def _soften_lights(model: mujoco.MjModel) -> None:
    """Dimmer, slanted light than the walk video's, so that faces seen straight on (the top
    panel looks down the sun's direction) keep their colours instead of washing out to white."""
    head = model.vis.headlight
    head.ambient[:], head.diffuse[:], head.specular[:] = [0.3] * 3, [0.35] * 3, [0.05] * 3
    if model.nlight:
        model.light_diffuse[:] = 0.45
        model.light_specular[:] = 0.05
        model.light_dir[:] = np.array([0.35, 0.25, -0.9]) / np.linalg.norm([0.35, 0.25, -0.9])


class _Camera:
    """MuJoCo's offscreen renderer over a private copy of the model, posed at the neutral keyframe."""

    def __init__(self, compiled: CompiledRobot, size: tuple[int, int]):
        import mujoco  # after modkit.export, which chose the offscreen backend

        self.model = copy.deepcopy(compiled.model)  # the orthographic panels change vis.global_.fovy
        _soften_lights(self.model)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key("neutral").id)
        mujoco.mj_forward(self.model, self.data)
        self.size = size
        self._reading = 0  # how this MuJoCo reads an orthographic fovy (_frame_orthographic)
        if _GL_FAILURE:  # MuJoCo aborts the process when a context is made again after a failure
            raise NoPicture(_GL_FAILURE[0])
        backend = getattr(getattr(mujoco, "GLContext", None), "__module__", "")
        if backend == "mujoco.glfw" and not os.environ.get("DISPLAY"):
            _GL_FAILURE.append("no picture: MuJoCo chose its windowed OpenGL backend (GLFW), having "
                               "been imported before modkit.export set MUJOCO_GL=egl, and there is "
                               "no display; set MUJOCO_GL=egl or MUJOCO_GL=osmesa")
            raise NoPicture(_GL_FAILURE[0])
        missing = missing_backend()
        if missing:  # no context tried: nothing to remember in _GL_FAILURE
            raise NoPicture(f"no picture: {missing}")
        try:
            self.renderer = mujoco.Renderer(self.model, size[1], size[0])
        except Exception as exc:  # GL backends fail with many types; the message is what matters
            _GL_FAILURE.append(f"no picture: no offscreen OpenGL ({type(exc).__name__}: {exc}); set "
                               "MUJOCO_GL=egl or MUJOCO_GL=osmesa (Debian libosmesa6)")
            raise NoPicture(_GL_FAILURE[0]) from None

    def projection(self, lookat, azimuth: float, elevation: float, distance: float,
                   ortho_height: float | None = None) -> _Projection:
        """Set the scene from a free camera, nothing rendered yet, and return how it projects;
        orthographic when ``ortho_height`` (m) is given, with the floor hidden."""
        import mujoco

        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = lookat
        cam.azimuth, cam.elevation, cam.distance = azimuth, elevation, distance
        option = mujoco.MjvOption()
        r = self.renderer
        if ortho_height is not None:
            cam.orthographic = 1
            option.geomgroup[0] = 0  # the floor
            self._frame_orthographic(cam, option, ortho_height)
        else:
            r.update_scene(self.data, cam, scene_option=option)
        left, right = r.scene.camera[0], r.scene.camera[1]  # the two eyes; a mono image is their mean
        pos = (np.array(left.pos) + np.array(right.pos)) / 2
        return _Projection(pos, np.array(left.forward), np.array(left.up), bool(left.orthographic),
                           (left.frustum_top - left.frustum_bottom) / 2, float(left.frustum_near),
                           self.size)

    def view(self, name: str, lookat, azimuth: float, elevation: float, distance: float,
             ortho_height: float | None = None) -> _View:
        """Render panel ``name`` from a free camera (:meth:`projection`); orthographic when
        ``ortho_height`` (m) is given, with the floor hidden and the background transparent (an
        RGBA image)."""
        frame = self.projection(lookat, azimuth, elevation, distance, ortho_height)
        r = self.renderer
        image = r.render().copy()
        r.enable_segmentation_rendering()
        try:
            segmentation = r.render()[..., 0].copy()  # geom ids, -1 where nothing is
        finally:
            r.disable_segmentation_rendering()
        if ortho_height is not None:
            image = np.dstack([image, np.where(segmentation < 0, 0, 255).astype(np.uint8)])
        return _View(name=name, image=image, segmentation=segmentation,
                     **{f.name: getattr(frame, f.name) for f in fields(_Projection)})

    def _frame_orthographic(self, cam, option, height: float) -> None:
        """Update the scene from the orthographic ``cam`` with a frustum ``height`` m high.

        MuJoCo has read a free orthographic camera's ``vis.global_.fovy`` two ways: up to 4.1 as
        the frustum's height in metres, from 4.2 as an angle in degrees that frames that height at
        the camera's distance (half height = distance tan(fovy / 2)). The scene's own frustum says
        which reading this MuJoCo makes, so the picture is framed right on either."""
        readings = [height,  # the height itself (MuJoCo 4.0, 4.1)
                    2 * math.degrees(math.atan(height / 2 / cam.distance))]  # an angle (4.2)
        order = [self._reading, 1 - self._reading]  # the one that framed the last panel first
        got = []
        for i in order:
            self.model.vis.global_.fovy = readings[i]
            self.renderer.update_scene(self.data, cam, scene_option=option)
            eye = self.renderer.scene.camera[0]
            got.append(float(eye.frustum_top - eye.frustum_bottom))
            if math.isclose(got[-1], height, rel_tol=1e-4):
                self._reading = i
                return
        raise NoPicture(f"no picture: this MuJoCo's orthographic camera frames neither way modkit "
                        f"knows (asked for {height:.4f} m, got {got[0]:.4g} and {got[1]:.4g} m)")

    def close(self) -> None:
        """Free the renderer's GL context, and the renderer now: one still referenced when the
        interpreter ends (by an interrupt's traceback) is freed without the GIL, a fatal error."""
        self.renderer.close()
        del self.renderer


@collection_paused()
def render_design(compiled: CompiledRobot, panel: tuple[int, int] = PANEL) -> DesignPicture:
    """The picture of ``compiled`` at its neutral pose: perspective, top and side panels of
    ``panel`` pixels each, annotated (see the module docstring), the garbage collector paused
    meanwhile (:func:`modkit.report.drawing.collection_paused`). Raise :class:`NoPicture`
    without an offscreen OpenGL backend."""
    start = time.perf_counter()
    m = compiled.limb_map
    f = np.array(m.forward, dtype=float)
    with signals_held():  # PyOpenGL's ctypes calls turn a Ctrl-C raised inside them into an ArgumentError
        camera = _Camera(compiled, panel)
        try:
            views, arrow, origin = _views(camera, compiled)
        finally:
            camera.close()
    points = _points(compiled, camera.data)
    ambiguous = {w.subject for w in compiled.warnings if w.code == AMBIGUOUS}
    png, labels, size = _annotate(compiled, views, points, arrow, origin, f, ambiguous)
    return DesignPicture(m.robot, png, size[0], size[1], tuple(labels), tuple(v.name for v in views),
                         panel, time.perf_counter() - start)


def _label_front(compiled: CompiledRobot, origin, f, left) -> float:
    """How far ahead of ``origin`` (m along ``f``) the top view's limb labels that lie in the
    forward arrow's lane (``ARROW_LANE``) reach (:func:`_limb_labels` puts a label
    ``LABEL_OFFSET`` out from its foot, reading forward when the foot points forward), so that the
    arrow starts beyond them; -inf when none does (a front foot on or near a ring's forward axis
    has one)."""
    reach = -math.inf
    for limb in compiled.limb_map.limbs:
        out = np.asarray(limb.foot_position, dtype=float) - origin
        out[2] = 0.0
        anchor = out + out / (np.linalg.norm(out) or 1.0) * LABEL_OFFSET
        if out @ f > 0.4 * np.linalg.norm(out) and ARROW_LANE[0] < anchor @ left < ARROW_LANE[1]:
            reach = max(reach, float(anchor @ f) + LABEL_ROOM)
    return reach


def _views(camera: _Camera, compiled: CompiledRobot) -> tuple[list[_View], np.ndarray, np.ndarray]:
    """The three panels framed round the robot and the forward arrow ahead of it; the arrow's
    ends and the body's centre on the floor (world points)."""
    from modkit.export.mjcf import VISUAL_GROUP

    f = np.array(compiled.limb_map.forward, dtype=float)
    left = np.cross([0.0, 0.0, 1.0], f)
    data = camera.data
    box = _robot_box(camera.model, data, VISUAL_GROUP)
    root = data.xpos[compiled.index.root_body].copy()
    origin = np.array([root[0], root[1], 0.0])  # the body's centre, on the floor
    fwd, lat = (box - origin) @ f, (box - origin) @ left
    ahead = max(float(fwd.max()), _label_front(compiled, origin, f, left)) + ARROW[0]
    arrow = np.array([origin + f * ahead, origin + f * (ahead + ARROW[1])])
    centre = origin + f * (fwd.min() + ahead + ARROW[1]) / 2 + left * (lat.min() + lat.max()) / 2
    height = float(box[:, 2].max())
    views = [_perspective(camera, box, centre, f, left), _top(camera, centre, left, fwd, lat, ahead),
             _side(camera, centre, left, fwd, ahead, height)]
    return views, arrow, origin


def _perspective(camera: _Camera, box, centre, f, left) -> _View:
    """From the front right and above, far enough away that the robot fills the panel."""
    p = PERSPECTIVE
    towards = -(f * p["from_front"] - left * p["from_right"])  # the camera looks this way
    azimuth = _heading_deg(towards)
    points = np.vstack([box, [[centre[0], centre[1], 0.0]]])
    lookat = (points.min(axis=0) + points.max(axis=0)) / 2
    radius = max(float(np.linalg.norm(points - lookat, axis=1).max()), MIN_RADIUS)
    half_fov = math.radians(camera.model.vis.global_.fovy) / 2
    distance = sphere = radius / math.sin(half_fov)  # the whole bounding sphere in view
    for _ in range(2):  # closer, towards the tightest fit of the box's corners (nothing rendered)
        frame = camera.projection(lookat, azimuth, p["elevation"], distance)
        px = frame.pixels(points)
        w, h = frame.size
        spread = max(np.abs(px[:, 0] - w / 2).max() / (w / 2), np.abs(px[:, 1] - h / 2).max() / (h / 2))
        # apparent size goes as 1 / distance: aim at 85 % of the panel, never nearer than half
        # the sphere's distance (where the near corners would pass the camera)
        distance = float(np.clip(distance * spread / 0.85, sphere / 2, sphere)) \
            if np.isfinite(spread) else sphere
    return camera.view("perspective", lookat, azimuth, p["elevation"], distance)


def _top(camera: _Camera, centre, left, fwd, lat, ahead) -> _View:
    """Straight down, forward to the right: the image's up is the robot's left."""
    w, h = camera.size
    span_f = ahead + ARROW[1] - float(fwd.min()) + 2 * MARGIN
    span_l = float(lat.max() - lat.min()) + 2 * MARGIN + 2 * LABEL_OFFSET
    ortho = max(span_l, span_f * h / w)
    return camera.view("top", centre, _heading_deg(left), -90.0, 1.0 + 2 * ortho, ortho)  # above it all


def _side(camera: _Camera, centre, left, fwd, ahead, height) -> _View:
    """From the right, level: forward to the right, up upwards; room below the floor for labels."""
    w, h = camera.size
    span_f = ahead + ARROW[1] - float(fwd.min()) + 2 * MARGIN
    below = 0.06  # m under the floor for two rows of limb labels
    span_z = height + below + MARGIN
    ortho = max(span_z, span_f * h / w)
    mid = (height + MARGIN - below) / 2
    lookat = np.array([centre[0], centre[1], mid])
    return camera.view("side", lookat, _heading_deg(left), 0.0, 1.0 + 2 * ortho, ortho)


@dataclass(frozen=True)
class _Points:
    """World points to mark: per limb its label and foot contact point, per servo its axis point
    and role, per load cell its force site."""

    feet: list  # (label text, point)
    servos: list  # (name, role, point)
    cells: list  # (name, point)


def _points(compiled: CompiledRobot, data: mujoco.MjData) -> _Points:
    m, model = compiled.limb_map, compiled.model
    feet = [(f"{l.label} ({l.ccw_index})", np.array(l.foot_position)) for l in m.limbs]
    servos = [(s.name, s.role, data.xanchor[compiled.index.joints[s.name]].copy()) for s in m.servos]
    cells = []
    for cell, sensor in compiled.index.names.forces.items():
        site = model.sensor_objid[model.sensor(sensor).id]
        cells.append((cell, data.site_xpos[site].copy()))
    return _Points(feet, servos, cells)


def _annotate(compiled: CompiledRobot, views: list[_View], points: _Points, arrow, origin, f,
              ambiguous: set) -> tuple[bytes, list[PictureLabel], tuple[int, int]]:
    """The panels as one figure with labels, markers, the forward arrow and a legend; the PNG,
    what was drawn, and the figure's size in pixels. The figure is drawn once by Agg and its
    pixels (opaque: RGB) written by :func:`modkit.report.drawing.png`, with the picture's text
    and resolution."""
    from matplotlib.lines import Line2D

    w, h = views[0].size
    width_in, height_in = 3 * w / DPI + 1.2, h / DPI + 1.3
    fig = figure(width_in, height_in, dpi=DPI)
    axes = fig.subplots(1, 3)
    fig.subplots_adjust(left=0.04, right=0.99, top=0.82, bottom=0.2, wspace=0.18)
    labels: list[PictureLabel] = []
    for ax, view in zip(axes, views):
        _panel(ax, view, points, arrow, origin, f, ambiguous, labels)
    m = compiled.limb_map
    cells = len(points.cells)
    fig.suptitle(f"{m.robot}: {_count(len(m.limbs), 'limb')}, {_count(len(m.servos), 'servo')}, "
                 f"{_count(cells, 'load cell')}, {m.mass:.2f} kg, at the neutral pose (every "
                 "servo at 0)", fontsize=10)
    shown = [r for r in ROLE_STYLE if r is not Role.BODY or any(s.role is r for s in m.servos)]
    handles = [Line2D([], [], ls="", marker=ROLE_STYLE[r][0], color=ROLE_STYLE[r][1],
                      markeredgecolor="white", markersize=7, label=ROLE_STYLE[r][2]) for r in shown]
    handles.append(Line2D([], [], ls="", marker=CELL_STYLE[0], color=CELL_STYLE[1],
                          markeredgecolor="white", markersize=7, label=CELL_STYLE[2]))
    if ambiguous:
        handles.append(Line2D([], [], ls="", marker="o", markerfacecolor="none",
                              markeredgecolor="red", markersize=11,
                              label="role ambiguous (modkit validate says why)"))
    handles.append(Line2D([], [], color="k", lw=1.5, label="forward"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False,
               title="limb label (paper index: counter-clockwise from the rear, seen from above)",
               title_fontsize=8)
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    text = {"Software": SOFTWARE, "Comment": picture_comment(compiled)}
    return _sealed(png(pixels, text, dpi=DPI)), labels, (pixels.shape[1], pixels.shape[0])


def _seal_chunk(body: bytes) -> bytes:
    return png_chunk(b"tEXt", SEAL + b"\x00" + hashlib.sha256(body).hexdigest().encode("ascii"))


def _sealed(data: bytes) -> bytes:
    """The PNG ``data`` with a last text chunk, before IEND, holding the SHA-256 of all that comes
    before it: what tells a picture modkit wrote from one an editor saved again, text chunks and all."""
    body, end = data[:-12], data[-12:]
    if end[4:8] != b"IEND":
        raise ValueError("not a whole PNG: it does not end with IEND")
    return body + _seal_chunk(body) + end


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


def _panel(ax, view: _View, points: _Points, arrow, origin, f, ambiguous: set,
           labels: list[PictureLabel]) -> None:
    """One panel: its image, in cm for the orthographic ones, with everything drawn on it."""
    w, h = view.size
    ortho = view.orthographic
    if ortho:  # axes in cm from the body's centre (top) or above the floor (side)
        right_0 = float((view.pos - origin) @ view.right)
        up_0 = float((view.pos - origin) @ view.up)
        half_w = view.half_height * w / h
        extent = [100 * (right_0 - half_w), 100 * (right_0 + half_w),
                  100 * (up_0 - view.half_height), 100 * (up_0 + view.half_height)]
        ax.set_facecolor(BACKGROUND)
        ax.imshow(view.image, extent=extent, interpolation="bilinear", zorder=1)  # over the grid

        def to_axes(px):
            px = np.atleast_2d(px)
            return np.column_stack([extent[0] + px[:, 0] / w * (extent[1] - extent[0]),
                                    extent[3] - px[:, 1] / h * (extent[3] - extent[2])])

        ax.tick_params(labelsize=7)
        ax.set_xlabel("forward (cm from the body's centre)", fontsize=8)
        ax.set_ylabel("left (cm)" if view.name == "top" else "height (cm)", fontsize=8)
        ax.grid(color="#d9d9d9", lw=0.5)
        ax.set_axisbelow(True)
    else:
        ax.imshow(view.image, interpolation="bilinear")
        ax.set_xticks([])
        ax.set_yticks([])

        def to_axes(px):
            return np.atleast_2d(px)

    titles = {"perspective": "perspective, from the front right",
              "top": "top: forward to the right, left up", "side": "side, from the right"}
    ax.set_title(titles.get(view.name, view.name), fontsize=9)

    def place(kind, text, world):
        px = view.pixels(world)[0]
        labels.append(PictureLabel(view.name, kind, text, (float(px[0]), float(px[1]))))
        return to_axes(px)[0]

    for name, role, p in points.servos:
        marker, colour, _ = ROLE_STYLE[role]
        x, y = place(role.value, name, p)
        ax.plot(x, y, ls="", marker=marker, color=colour, markeredgecolor="white", markersize=6,
                markeredgewidth=0.8, zorder=3)
        if name in ambiguous:
            place("ambiguous role", name, p)
            ax.plot(x, y, ls="", marker="o", markerfacecolor="none", markeredgecolor="red",
                    markersize=12, markeredgewidth=1.5, zorder=3)
    for name, p in points.cells:
        x, y = place("load cell", name, p)
        ax.plot(x, y, ls="", marker=CELL_STYLE[0], color=CELL_STYLE[1], markeredgecolor="white",
                markersize=6, markeredgewidth=0.8, zorder=3)
    (x0, y0), (x1, y1) = (place("forward", "forward", p) for p in arrow)
    ax.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=4,
                arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.5, "mutation_scale": 12})
    word = ax.annotate("forward", ((x0 + x1) / 2, (y0 + y1) / 2), xytext=(0, 4),
                       textcoords="offset points", fontsize=7, ha="center", va="bottom", zorder=4)
    _limb_labels(ax, view, points, origin, f, place)
    (x_lo, y_hi), (x_hi, y_lo) = to_axes([[0, 0], [w, h]])
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(y_lo, y_hi)
    _clear_word(ax, word)


def _clear_word(ax, word) -> None:
    """The forward arrow's ``word`` above the arrow, or below it where a limb's label covers it
    there (a front foot's label beside the arrow); above if it is covered both ways."""
    renderer = ax.figure.canvas.get_renderer()
    others = [t.get_window_extent(renderer) for t in ax.texts if t is not word and t.get_text()]
    for offset, va in (((0, 4), "bottom"), ((0, -4), "top")):
        word.xyann = offset
        word.set_va(va)
        box = word.get_window_extent(renderer)
        if not any(box.overlaps(o) for o in others):
            return
    word.xyann = (0, 4)
    word.set_va("bottom")


def _limb_labels(ax, view: _View, points: _Points, origin, f, place) -> None:
    """Each limb's label by its foot: out from the body (top), below it (perspective), or under
    the floor in rows that do not overlap (side)."""
    box = {"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "#707070", "lw": 0.5,
           "alpha": 0.85}
    if view.name == "side":
        rows: list[float] = []  # the right end (px) of the last label in each row
        for text, p in sorted(points.feet, key=lambda t: float(t[1] @ f)):
            u = view.pixels(p)[0][0]
            row = next((i for i, end in enumerate(rows) if u - 22 > end), None)
            if row is None:
                rows.append(-math.inf)
                row = len(rows) - 1
            rows[row] = u + 22
            at = np.array([p[0], p[1], -0.012 - 0.022 * row])
            x, y = place("limb", text, at)
            ax.text(x, y, text, fontsize=7, ha="center", va="center", bbox=box, zorder=5)
        return
    for text, p in points.feet:
        out = p - origin
        out[2] = 0.0
        out = out / (np.linalg.norm(out) or 1.0)
        if view.name == "top":
            x, y = place("limb", text, p + out * LABEL_OFFSET)
            ha = "left" if out @ f > 0.4 else "right" if out @ f < -0.4 else "center"
            ax.text(x, y, text, fontsize=7, ha=ha, va="center", bbox=box, zorder=5)
        else:  # below the foot
            x, y = place("limb", text, p)
            ax.annotate(text, (x, y), xytext=(0, -9), textcoords="offset points", fontsize=7,
                        ha="center", va="top", bbox=box, zorder=5)


def picture_digest(compiled: CompiledRobot) -> str:
    """A hash of what a picture of ``compiled`` shows: the design (flattened) and, of each part
    type it uses and the connector, the geometry, ports, joint axis, masses and colour, but not
    the servo dynamics nor any note of sources. A picture whose digest differs from its design's
    is stale. The numbers are the catalogue's and the design's as read, so the digest does not
    depend on the machine."""
    import json
    from dataclasses import asdict

    from modkit.design.dsl import design_to_yaml

    robot = compiled.robot
    used = sorted({p.part_type for p in robot.design.parts} | {robot.catalogue.connector.name})
    shown = {}
    for name in used:
        pt = robot.catalogue[name]
        shown[name] = {
            "kind": pt.kind.value, "color": list(pt.color),
            "bodies": [{"name": b.name, "mass": b.mass.value,
                        "shapes": [{**asdict(sh), "kind": sh.kind.value} for sh in b.shapes]}
                       for b in pt.bodies],
            "ports": [asdict(port) for port in pt.ports],
            "joint": [list(pt.servo.axis), list(pt.servo.point.value)] if pt.servo else None,
            "sites": [pt.sensor_site, pt.imu_site], "length": pt.length.value if pt.length else None}
    text = json.dumps({"design": design_to_yaml(robot.design), "parts": shown}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def picture_text(path: str | Path) -> dict[str, str]:
    """The text chunks (``tEXt``: Software, Comment, ...) of the PNG at ``path``; {} if it is
    not a regular file holding a PNG."""
    path = Path(path)
    if path.is_symlink() or not path.is_file():
        return {}
    with open(path, "rb") as file:
        data = file.read(1 << 16)  # modkit writes its text before the image data
    if not data.startswith(PNG_SIGNATURE):
        return {}
    texts, at = {}, len(PNG_SIGNATURE)
    while at + 8 <= len(data):
        size, kind = int.from_bytes(data[at:at + 4], "big"), data[at + 4:at + 8]
        if kind == b"IDAT":
            break
        if kind == b"tEXt":
            key, _, value = data[at + 8:at + 8 + size].partition(b"\x00")
            texts[key.decode("latin-1")] = value.decode("latin-1")
        at += 12 + size
    return texts


def is_modkit_picture(path: str | Path) -> bool:
    """Whether ``path`` is a regular file (not a link) holding a PNG that modkit rendered (its
    Software text says so); :func:`is_unedited_picture` says whether it is still as written."""
    return picture_text(path).get("Software", "").startswith("modkit ")


def is_unedited_picture(path: str | Path) -> bool:
    """Whether ``path`` is a regular file (not a link) holding a picture modkit rendered, byte for
    byte as written: it ends with the seal (:func:`_sealed`) of all that comes before it."""
    path = Path(path)
    if path.is_symlink() or not path.is_file() or path.stat().st_size > MAX_PICTURE:
        return False
    data = path.read_bytes()
    tail = len(_seal_chunk(b"")) + 12  # the seal and IEND
    if len(data) <= len(PNG_SIGNATURE) + tail or not data.startswith(PNG_SIGNATURE):
        return False
    body = data[:-tail]
    return data[-tail:] == _seal_chunk(body) + data[-12:] and data[-8:-4] == b"IEND" \
        and is_modkit_picture(path)


def picture_comment(compiled: CompiledRobot) -> str:
    """The Comment text of ``compiled``'s picture: the design's name and :func:`picture_digest`."""
    return f"modkit design {compiled.name} {picture_digest(compiled)}"


def check_picture_path(path: str | Path) -> Path:
    """``path`` as a place :func:`write_picture` may write: a ``.png`` name where nothing is, or
    a picture modkit rendered; raise :class:`OutputRefused` if not. Changes nothing."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise OutputRefused(path, "is not the name of a .png file; give -o FILE.png, or a folder")
    if path.is_dir():
        raise OutputRefused(path, "is a folder; give -o FILE.png, or the folder to hold <name>.png")
    if (path.exists() or path.is_symlink()) and not is_unedited_picture(path):
        raise OutputRefused(path, "is there already and is not a picture modkit rendered, or was "
                            "changed since (an edit, or an older modkit's picture); move it "
                            "elsewhere, or choose another name")
    return path


def write_picture(picture: DesignPicture, path: str | Path) -> Path:
    """Write ``picture`` to ``path`` (checked by :func:`check_picture_path`; its folders are
    made) through a temporary file renamed into place; return the path."""
    path = check_picture_path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        tmp.write_bytes(picture.png)
    return path
