"""MuJoCo writer: the assembled robot as an MjSpec scene.

Built with MuJoCo's own model API (``mujoco.MjSpec``), never from string
templates. One MuJoCo body per link; each part body contributes a visual mesh
(group 2, no contact) and primitive collision geoms (group 3). Robot geoms
collide with the floor only (contype 2 / conaffinity 1 against the floor's
1 / 1), so legs pass through each other: self-collision is not modelled.

Servos (AX-12A, see ``parts/ax12a.yaml`` for every number and its source):

* position actuator, gain ``kp`` (the default compliance slope's equivalent P
  gain), force limited to +- the stall torque; the simulation runtime
  (``modkit.sim.runtime``) replaces it by the control table's compliance model,
  whose gain follows each period's compliance setting;
* joint damping = stall torque / no-load speed: with the torque saturated the
  joint cannot turn faster than the no-load speed, which is how the speed limit
  is enforced (the back-EMF line of a DC motor);
* armature (reflected rotor inertia) and the gearbox's dry friction
  (frictionloss; the runtime adds the catalogue's load-dependent term).

Sensors: per load cell a 3-axis ``force`` sensor at the site between its two
halves (the lower half and the foot form their own welded body); at the IMU
site a gyro, an accelerometer and a world-frame orientation quaternion; per
servo a ``jointpos`` sensor.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from modkit import geometry as geo
from modkit.assembly.inertia import link_inertial
from modkit.assembly.robot import Joint, Link, PlacedBody, Robot
from modkit.catalogue.parts import PartKind
from modkit.catalogue.shapes import ShapeKind

TIMESTEP = 0.002  # s: 10 physics steps per 20 ms control tick (50 Hz)
FLOOR_FRICTION = (1.0, 0.005, 0.0001)  # estimate: rubber on a hard floor
IMPRATIO = 10.0  # MuJoCo docs: elliptic cones with a raised impratio limit slip
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1
COLLISION_GROUP, VISUAL_GROUP = 3, 2


CAMERA_OFFSET = np.array([0.30, -0.60, 0.32])  # m, from the body, looking at it


def _look_at(offset: np.ndarray) -> np.ndarray:
    """Camera rotation (x right, y up, looking along -z) from ``offset`` towards 0."""
    z = geo.unit(offset)
    x = geo.unit(np.cross([0.0, 0.0, 1.0], z))
    return np.column_stack([x, np.cross(z, x), z])


def shape_geom_name(part: str, body: str, index: int) -> str:
    """The name of the collision geom of shape ``index`` of a part instance's body."""
    return f"{part}/{body}/{index}"


def _info(b) -> str:
    loc = getattr(b, "location", None)
    return str(loc) if loc else ""


def shape_geom(g, shape, T: np.ndarray) -> None:
    """Make geom ``g`` the primitive of ``shape`` for a part at pose ``T`` (in g's body).
    A half-sphere becomes the sphere of its dome: only the dome ever meets the floor."""
    Ts = T @ geo.transform(shape.axis_rotation(), shape.pos)
    g.pos = Ts[:3, 3]
    g.quat = geo.quat_from_matrix(Ts[:3, :3])
    if shape.kind is ShapeKind.BOX:
        g.type, g.size = mujoco.mjtGeom.mjGEOM_BOX, [x / 2 for x in shape.size]
    elif shape.kind is ShapeKind.CYLINDER:
        g.type, g.size = mujoco.mjtGeom.mjGEOM_CYLINDER, [shape.size[0], shape.size[1] / 2, 0]
    else:
        g.type, g.size = mujoco.mjtGeom.mjGEOM_SPHERE, [shape.size[0], 0, 0]


def servo_actuator(spec: mujoco.MjSpec, joint: str, servo, name: str, forcerange):
    """A position actuator with the servo's gain on ``joint``, force limited to ``forcerange``."""
    a = spec.add_actuator()
    a.name = name
    a.target = joint
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.set_to_position(kp=servo.kp.value)
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.forcerange = forcerange
    return a


def _add_geoms(body_spec, placed: PlacedBody, meshes: set[str], visual: bool = True) -> None:
    pt = placed.part_type
    T = placed.in_link
    if visual:
        g = body_spec.add_geom()
        g.name = f"{placed.part}/{placed.body.name}/visual"
        g.type = mujoco.mjtGeom.mjGEOM_MESH
        g.meshname = placed.mesh_name
        meshes.add(placed.mesh_name)
        g.pos = T[:3, 3]
        g.quat = geo.quat_from_matrix(T[:3, :3])
        g.contype = g.conaffinity = 0
        g.group = VISUAL_GROUP
        g.rgba = pt.color
        g.info = _info(placed)
    for i, s in enumerate(placed.body.shapes):
        g = body_spec.add_geom()
        g.name = shape_geom_name(placed.part, placed.body.name, i)
        shape_geom(g, s, T)
        g.contype, g.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY
        g.group = COLLISION_GROUP
        g.rgba = [*pt.color[:3], 0.5]
        g.info = _info(placed)
        if pt.kind is PartKind.FOOT and pt.contact is not None:
            g.friction = pt.contact.friction.value
            g.solref = pt.contact.solref.value
            g.solimp = [*pt.contact.solimp.value, 0.5, 2]
            g.condim = 3  # friction: the larger of foot and floor (MuJoCo's default mixing)


@dataclass(frozen=True)
class SceneNames:
    """The names :func:`build_spec` gave the elements that others look up, so that nothing
    downstream builds a name again (the compiler turns them into ids: ``ModelIndex``)."""

    floor: str
    root_body: str
    actuators: dict[str, str]  # servo -> its position actuator
    joints: dict[str, str]  # servo -> its hinge
    forces: dict[str, str]  # load cell part -> its 3-axis force sensor
    imu: dict[str, str]  # "gyro", "accelerometer", "orientation" -> the IMU's sensor
    feet: dict[str, str]  # foot part -> its first collision shape, the rubber half-sphere


def _new_spec(name: str) -> mujoco.MjSpec:
    """An empty scene called ``name`` with the simulation options (radians, the physics
    timestep, implicit-fast integration, elliptic cones) and the offscreen rendering's."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.meshdir = "meshes"
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.visual.quality.shadowsize = 1024
    spec.visual.quality.offsamples = 0
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    spec.stat.extent = 0.6
    spec.stat.center = [0, 0, 0.1]
    return spec


def _add_floor(spec: mujoco.MjSpec) -> mujoco.MjsGeom:
    """The floor, a checkered plane with the floor's friction, and the sun above it."""
    tex = spec.add_texture()
    tex.name = "grid"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    tex.builtin = mujoco.mjtBuiltin.mjBUILTIN_CHECKER
    tex.rgb1, tex.rgb2 = [0.82, 0.84, 0.86], [0.70, 0.72, 0.75]
    tex.width = tex.height = 256
    mat = spec.add_material()
    mat.name = "floor"
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    mat.texrepeat = [8, 8]
    mat.reflectance = 0.0

    floor = spec.worldbody.add_geom()
    floor.name = "floor"
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [0, 0, 0.05]
    floor.material = "floor"
    floor.friction = FLOOR_FRICTION
    floor.contype = floor.conaffinity = 1
    light = spec.worldbody.add_light()
    light.name = "sun"
    light.pos = [0, 0, 3]
    light.dir = [0, 0, -1]
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.castshadow = False  # shadows cost most of the offscreen render time on a CPU
    return floor


def _add_hinge(b: mujoco.MjsBody, j: Joint) -> None:
    """Servo joint ``j``'s hinge on body ``b``: its axis, range, damping, armature and dry
    friction."""
    servo = j.servo
    hinge = b.add_joint()
    hinge.name = j.name
    hinge.type = mujoco.mjtJoint.mjJNT_HINGE
    hinge.axis = j.axis
    hinge.range = servo.range.value
    hinge.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    hinge.damping = [servo.damping.value, 0.0, 0.0]  # MuJoCo 4: linear term first
    hinge.armature = servo.armature.value
    hinge.frictionloss = servo.frictionloss.value
    hinge.info = str(j.location or "")


def _add_link_body(spec: mujoco.MjSpec, link: Link, joints: dict[str, Joint],
                   bodies: dict[str, mujoco.MjsBody]) -> mujoco.MjsBody:
    """Link ``link``'s body, without its inertia and geoms: the root's in the world with a free
    joint, any other's in its parent joint's parent body, hanging from a hinge if a servo's."""
    if link.parent_joint is None:
        b = spec.worldbody.add_body()
        b.pos = link.world[:3, 3]
        b.quat = geo.quat_from_matrix(link.world[:3, :3])
        fj = b.add_freejoint()
        fj.name = "root"
    else:
        j = joints[link.name]
        b = bodies[j.parent].add_body()
        b.pos = j.origin[:3, 3]
        b.quat = geo.quat_from_matrix(j.origin[:3, :3])
        b.info = str(j.location or "")
        if j.revolute:
            _add_hinge(b, j)
    b.name = link.name
    return b


def _set_inertia(b: mujoco.MjsBody, placed: tuple[PlacedBody, ...]) -> None:
    """Body ``b``'s explicit mass, centre of mass and inertia: those of its ``placed`` bodies."""
    inertial = link_inertial(placed)
    b.explicitinertial = True
    b.mass = inertial.mass
    b.ipos = inertial.com
    I = inertial.inertia
    b.fullinertia = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]


def _add_links(spec: mujoco.MjSpec, robot: Robot) -> tuple[dict[str, mujoco.MjsBody], set[str]]:
    """One body per link, parent before child, with its inertia and geoms; the bodies by link
    name and the names of the meshes their visual geoms use."""
    meshes: set[str] = set()
    bodies: dict[str, mujoco.MjsBody] = {}  # link -> its body in the spec
    joints = {j.child: j for j in robot.joints}
    for link in list(robot.links):
        b = _add_link_body(spec, link, joints, bodies)
        placed = robot.bodies_in(link.name)
        _set_inertia(b, placed)
        for p in placed:
            _add_geoms(b, p, meshes)
        bodies[link.name] = b
    return bodies, meshes


def _add_imu_site(root: mujoco.MjsBody, robot: Robot) -> mujoco.MjsSite:
    """The IMU's site on the root body, where the root part's catalogue entry puts it."""
    body_part = robot.catalogue[robot.design.part(robot.root_part).part_type]
    imu_body = next(p for p in robot.bodies_of(robot.root_part) if p.body.name == body_part.imu_body)
    imu = root.add_site()
    imu.name = f"{robot.root_part}.imu"
    imu.pos = geo.apply(imu_body.in_link, body_part.imu_site)
    imu.size = [0.006, 0, 0]
    imu.rgba = [0.9, 0.1, 0.1, 1]
    imu.group = 4
    return imu


def _add_tracking_camera(root: mujoco.MjsBody) -> None:
    """The camera ``track``, following the root body from :data:`CAMERA_OFFSET`."""
    cam = root.add_camera()
    cam.name = "track"
    cam.mode = mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM
    cam.pos = CAMERA_OFFSET
    cam.quat = geo.quat_from_matrix(_look_at(CAMERA_OFFSET))
    cam.fovy = 45


def _add_load_cells(spec: mujoco.MjSpec, robot: Robot,
                    bodies: dict[str, mujoco.MjsBody]) -> dict[str, str]:
    """Each load cell's site on its sensing link and its 3-axis force sensor there; the
    sensors' names by cell."""
    forces: dict[str, str] = {}
    for cell in robot.load_cells:
        site = bodies[robot.sensing_link(cell)].add_site()
        site.name = f"{cell}.site"
        site.size = [0.004, 0, 0]
        site.group = 4
        s = spec.add_sensor()
        s.name = f"{cell}.force"
        s.type = mujoco.mjtSensor.mjSENS_FORCE
        s.objtype = mujoco.mjtObj.mjOBJ_SITE
        s.objname = site.name
        forces[cell] = s.name
    return forces


def _add_imu_sensors(spec: mujoco.MjSpec, robot: Robot, imu: mujoco.MjsSite) -> dict[str, str]:
    """The gyro, accelerometer and world-frame orientation at the IMU site; their names by kind."""
    imu_sensors: dict[str, str] = {}
    for name, kind in (("gyro", mujoco.mjtSensor.mjSENS_GYRO),
                       ("accelerometer", mujoco.mjtSensor.mjSENS_ACCELEROMETER),
                       ("orientation", mujoco.mjtSensor.mjSENS_FRAMEQUAT)):
        s = spec.add_sensor()
        s.name = f"{robot.root_part}.{name}"
        s.type = kind
        s.objtype = mujoco.mjtObj.mjOBJ_SITE
        s.objname = imu.name
        imu_sensors[name] = s.name
    return imu_sensors


def _add_servos(spec: mujoco.MjSpec, robot: Robot) -> None:
    """Each servo's position actuator, force limited to its stall torque and commanded within
    its range, and its ``jointpos`` sensor."""
    for j in robot.revolute_joints:
        servo = j.servo
        a = servo_actuator(spec, j.name, servo, j.name,
                           [-servo.stall_torque.value, servo.stall_torque.value])
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.ctrlrange = servo.range.value
        a.info = str(j.location or "")
        s = spec.add_sensor()
        s.name = f"{j.name}.position"
        s.type = mujoco.mjtSensor.mjSENS_JOINTPOS
        s.objtype = mujoco.mjtObj.mjOBJ_JOINT
        s.objname = j.name


def _add_meshes(spec: mujoco.MjSpec, meshes: set[str], mesh_files: dict[str, bytes]) -> None:
    """The ``meshes`` the geoms use, by name, with their STL bytes as in-memory assets."""
    for name in sorted(meshes):
        m = spec.add_mesh()
        m.name = name
        m.file = f"{name}.stl"
    spec.assets = {f"{name}.stl": mesh_files[name] for name in sorted(meshes)}


def _add_neutral_key(spec: mujoco.MjSpec, robot: Robot) -> None:
    """The keyframe ``neutral``: the root link where assembly put it, every joint and control at 0."""
    key = spec.add_key()
    key.name = "neutral"
    root_world = robot.links[0].world
    n_hinge = len(robot.revolute_joints)
    key.qpos = [*root_world[:3, 3], *geo.quat_from_matrix(root_world[:3, :3]), *([0.0] * n_hinge)]
    key.ctrl = [0.0] * n_hinge


def build_spec(robot: Robot, mesh_files: dict[str, bytes]) -> tuple[mujoco.MjSpec, SceneNames]:
    """The MuJoCo scene of ``robot`` and the names of its elements; ``mesh_files`` maps mesh
    name to STL bytes."""
    spec = _new_spec(robot.design.name)
    floor = _add_floor(spec)
    bodies, meshes = _add_links(spec, robot)
    root = bodies[robot.links[0].name]
    imu = _add_imu_site(root, robot)
    _add_tracking_camera(root)
    forces = _add_load_cells(spec, robot, bodies)
    imu_sensors = _add_imu_sensors(spec, robot, imu)
    _add_servos(spec, robot)
    _add_meshes(spec, meshes, mesh_files)
    _add_neutral_key(spec, robot)
    servos = [j.name for j in robot.revolute_joints]
    feet = {f: shape_geom_name(f, robot.bodies_of(f)[0].body.name, 0) for f in robot.feet}
    return spec, SceneNames(floor.name, root.name, {s: s for s in servos}, {s: s for s in servos},
                            forces, imu_sensors, feet)
