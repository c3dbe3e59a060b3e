"""What ``modkit view`` marks on the robot, as ``modkit render`` marks its picture: each limb's
label and paper index at its foot (green in stance, grey in swing while a walk replays), the
servos by role (the picture's colours), the load cells, the forward arrow on the body, the
commanded waypoints on the floor, and the servo that twitches while the twitching replays.

:class:`ViewScene` finds these in a compiled MuJoCo model from its limb map (a
:class:`~modkit.assembly.limbs.LimbMap`, or ``maps.json`` read back); :func:`marks` makes them,
for the robot's present pose, as MuJoCo's decorative geoms (``mjvGeom``), which the web viewer
draws over the model and labels in the browser.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from modkit.assembly.limbs import LimbMap
from modkit.design.graph import Role
from modkit.report.render import CELL_STYLE, ROLE_STYLE
from modkit.report.video import STANCE_RGB, SWING_RGB

FOOT_MARK = 0.008  # m: the radius of a foot's mark (a 24 mm rubber foot's tip is about this)
SERVO_MARK = 0.007  # m: a servo's (an AX-12A is 32 x 50 x 40 mm: the mark sits on its horn's axis)
TWITCH_MARK = 0.013  # m: the twitching servo's mark
CELL_MARK = 0.006  # m: half the side of a load cell's
ARROW = (0.006, 0.08)  # m: the forward arrow's width and length
ARROW_LIFT = 0.03  # m above the body's origin
WAYPOINT = (0.02, 0.001)  # m: a waypoint's radius and half height on the floor
NEUTRAL_RGBA = (0.15, 0.15, 0.15, 1.0)  # a foot's mark when nothing is replayed
ARROW_RGBA = (0.85, 0.1, 0.1, 1.0)
WAYPOINT_RGBA = (0.95, 0.55, 0.1, 0.8)


def _rgba(hex_colour: str) -> tuple[float, float, float, float]:
    h = hex_colour.lstrip("#")
    r, g, b = (int(h[i:i + 2], 16) / 255 for i in (0, 2, 4))
    return (r, g, b, 1.0)


@dataclass(frozen=True)
class LimbMark:
    """A limb as it is marked: its label with its paper index, and its foot's geom."""

    label: str
    text: str  # e.g. "R1 (4)"
    foot_geom: int


@dataclass(frozen=True)
class ServoMark:
    """A servo as it is marked: its joint (the mark sits on its axis) and role's colour."""

    name: str
    joint: int
    role: Role
    text: str  # e.g. "R1 lift +"


@dataclass(frozen=True)
class ViewScene:
    """Where the marks go in one compiled model: the limbs (in the paper's ccw order), the
    servos (in actuator order), the load cells' sites, the root body, and the forward axis in
    the root body's frame."""

    robot: str
    limbs: tuple[LimbMark, ...]
    servos: tuple[ServoMark, ...]
    cell_sites: tuple[int, ...]
    root_body: int
    forward_in_body: tuple[float, float, float]

    @classmethod
    def of(cls, model: mujoco.MjModel, limb_map: LimbMap) -> ViewScene:
        """The scene of ``model``, compiled from the design whose map is ``limb_map``; KeyError
        naming what the model lacks where the two do not belong together."""
        limbs = tuple(LimbMark(l.label, f"{l.label} ({l.ccw_index})", _foot_geom(model, l.foot))
                      for l in limb_map.limbs)
        servos = tuple(ServoMark(s.name, _id(model, mujoco.mjtObj.mjOBJ_JOINT, s.name), s.role,
                                 " ".join(x for x in (s.limb, s.role.value, f"{s.sign:+d}"[0]) if x))
                       for s in limb_map.servos)
        sites = []
        for sensor in limb_map.addresses.forces.values():
            sites.append(int(model.sensor_objid[_id(model, mujoco.mjtObj.mjOBJ_SENSOR, sensor)]))
        root = _root_body(model)
        data = mujoco.MjData(model)
        if model.nkey:
            mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_kinematics(model, data)
        R = data.xmat[root].reshape(3, 3)
        forward = R.T @ np.asarray(limb_map.forward, dtype=float)
        return cls(limb_map.robot, limbs, servos, tuple(sites), root,
                   (float(forward[0]), float(forward[1]), float(forward[2])))


def _id(model: mujoco.MjModel, kind, name: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise KeyError(f"the model has no {kind.name[6:].lower()} {name!r}")
    return int(i)


def _foot_geom(model: mujoco.MjModel, foot: str) -> int:
    """The first geom of the foot part (the MJCF writer names a part's geoms ``<part>/<body>/<i>``)."""
    prefix = foot + "/"
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
        if name.startswith(prefix):
            return g
    raise KeyError(f"the model has no geom of the foot {foot!r}")


def _root_body(model: mujoco.MjModel) -> int:
    """The robot's root: the body of its free joint (the world's first child otherwise)."""
    for j in range(model.njnt):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.jnt_bodyid[j])
    return 1 if model.nbody > 1 else 0


@dataclass(frozen=True)
class Moment:
    """What the marks show besides the pose: each limb's foot in stance (None: no walk is
    replayed), the twitching servo and its direction (None: none twitches), the waypoints
    (x, y, m) and how many are reached."""

    stance: tuple[bool, ...] | None = None
    twitch: tuple[int, int] | None = None
    waypoints: tuple[tuple[float, float], ...] = ()
    reached: int = 0


def marks(scene: ViewScene, data: mujoco.MjData, moment: Moment = Moment(),
          labels: bool = True) -> list[mujoco.MjvGeom]:
    """The decorative geoms of ``scene`` at the pose of ``data`` (its kinematics computed), as
    ``moment`` says; without ``labels``, the marks without their text."""
    out = []
    for i, limb in enumerate(scene.limbs):
        colour = NEUTRAL_RGBA if moment.stance is None else \
            (*STANCE_RGB, 1.0) if moment.stance[i] else (*SWING_RGB, 1.0)
        out.append(_sphere(data.geom_xpos[limb.foot_geom], FOOT_MARK, colour, limb.text if labels else ""))
    for k, servo in enumerate(scene.servos):
        twitching = moment.twitch is not None and moment.twitch[0] == k
        text = ""
        if twitching and labels:
            text = f"twitch {servo.name} {'+' if moment.twitch[1] > 0 else '-'}"  # type: ignore[index]
        out.append(_sphere(data.xanchor[servo.joint], TWITCH_MARK if twitching else SERVO_MARK,
                           _rgba(ROLE_STYLE[servo.role][1]), text))
    for site in scene.cell_sites:
        g = mujoco.MjvGeom()
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_BOX, np.full(3, CELL_MARK), data.site_xpos[site],
                            data.site_xmat[site], np.array(_rgba(CELL_STYLE[1])))
        out.append(g)
    R = data.xmat[scene.root_body].reshape(3, 3)
    ahead = R @ np.asarray(scene.forward_in_body)
    ahead[2] = 0.0  # along the floor, as the walk's speed is measured
    norm = float(np.linalg.norm(ahead))
    if norm > 1e-9:
        start = data.xpos[scene.root_body] + np.array([0.0, 0.0, ARROW_LIFT])
        g = mujoco.MjvGeom()
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                            np.array(ARROW_RGBA))
        mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, ARROW[0], start, start + ahead / norm * ARROW[1])
        g.label = "forward" if labels else ""
        out.append(g)
    for k, (x, y) in enumerate(moment.waypoints):
        reached = k < moment.reached
        colour = (*STANCE_RGB, 0.8) if reached else WAYPOINT_RGBA
        g = mujoco.MjvGeom()
        size = np.array([WAYPOINT[0], WAYPOINT[0], WAYPOINT[1]])
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_CYLINDER, size,
                            np.array([x, y, WAYPOINT[1]]), np.eye(3).ravel(), np.array(colour))
        g.label = f"waypoint {k + 1}" if labels else ""
        out.append(g)
    return out


def _sphere(pos, radius: float, rgba, text: str) -> mujoco.MjvGeom:
    g = mujoco.MjvGeom()
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_SPHERE, np.full(3, radius), np.asarray(pos, dtype=float),
                        np.eye(3).ravel(), np.array(rgba, dtype=float))
    g.label = text
    return g

