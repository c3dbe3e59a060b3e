"""URDF writer: the robot as a small frozen description of its URDF (:func:`build_urdf`), written
as a document with lxml (:func:`urdf_xml`).

Links carry the same inertials as the MJCF (one per link, summed from the part
bodies), visual meshes by relative path (``meshes/<part type>.<body>.stl``) and the
primitive collision shapes. Servo joints are ``revolute`` with the AX-12A
limits; the load cell's two halves are joined by a ``fixed`` joint. The root
link floats (URDF has no floating joint; consumers add one). A ``<mujoco>``
extension element tells MuJoCo's URDF importer where the meshes are.

The document is, byte for byte, the one yourdfpy 0.0.60's ``URDF.write_xml`` wrote from the same
model until issue 28 (tests/export/test_urdf.py compares the two for every shipped design), written
without importing yourdfpy and trimesh, which cost 0.7-0.9 s of CPU in every run: the elements in
yourdfpy's order (a link's inertial, visuals, collisions; a joint's parent, child, origin, axis,
limit, dynamics; the materials after the joints), only the elements a model has (no axis, limit or
dynamics in a fixed joint, no colour in a visual's reference to a material), every number as
Python's ``str`` writes it (the shortest text that reads back to the same float; a vector's numbers
as one numpy array's, so that a vector of integers stays integers) and every rotation as URDF's
roll, pitch and yaw (:func:`rpy`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from lxml import etree

from modkit import geometry as geo
from modkit.assembly.inertia import LinkInertial, link_inertial
from modkit.assembly.robot import Robot
from modkit.catalogue.shapes import Shape, ShapeKind

# trimesh.transformations' threshold below which cos(pitch) counts as zero: at a pitch of
# +-90 degrees roll and yaw turn about one axis and the roll takes the whole turn
GIMBAL_LOCK = np.finfo(float).eps * 4.0


@dataclass(frozen=True)
class Box:
    """A box: its full extents along x, y and z (m)."""

    size: tuple[float, float, float]


@dataclass(frozen=True)
class Cylinder:
    """A cylinder along its origin's z axis: radius and length (m)."""

    radius: float
    length: float


@dataclass(frozen=True)
class Sphere:
    """A sphere (m); the catalogue's hemisphere is written as the whole sphere."""

    radius: float


@dataclass(frozen=True)
class Mesh:
    """A mesh file, by its path relative to the URDF."""

    filename: str


Geometry = Box | Cylinder | Sphere | Mesh


@dataclass(frozen=True, eq=False)
class Visual:
    """One part body's mesh, where it sits in its link (4x4), coloured by the robot's material
    of its part type."""

    name: str
    origin: np.ndarray
    mesh: Mesh
    material: str


@dataclass(frozen=True, eq=False)
class Collision:
    """One primitive collision shape and where it sits in its link (4x4)."""

    name: str
    origin: np.ndarray
    geometry: Box | Cylinder | Sphere


@dataclass(frozen=True)
class Material:
    """A part type's colour: red, green, blue and opacity, each from 0 to 1."""

    name: str
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True, eq=False)
class UrdfLink:
    """A link: its summed inertial (the MJCF's too), its visuals and its collision shapes."""

    name: str
    inertial: LinkInertial
    visuals: tuple[Visual, ...]
    collisions: tuple[Collision, ...]


@dataclass(frozen=True)
class Limit:
    """A revolute joint's limits: stall torque (N m), no-load speed (rad/s) and range (rad)."""

    effort: float
    velocity: float
    lower: float
    upper: float


@dataclass(frozen=True)
class Dynamics:
    """A revolute joint's viscous damping (N m s/rad) and dry friction (N m)."""

    damping: float
    friction: float


@dataclass(frozen=True, eq=False)
class UrdfJoint:
    """A joint: ``revolute`` (a servo's, with its axis, limit and dynamics) or ``fixed`` (inside a
    load cell); ``origin`` is the child link's frame in the parent's (4x4)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray | None = None
    limit: Limit | None = None
    dynamics: Dynamics | None = None


@dataclass(frozen=True, eq=False)
class UrdfRobot:
    """What the URDF document says: the links (root first), the joints, the materials."""

    name: str
    links: tuple[UrdfLink, ...]
    joints: tuple[UrdfJoint, ...]
    materials: tuple[Material, ...]


def _geometry(shape: Shape) -> Box | Cylinder | Sphere:
    if shape.kind is ShapeKind.BOX:
        return Box(shape.size)  # type: ignore[arg-type]  # a box's size has its three extents
    if shape.kind is ShapeKind.CYLINDER:
        return Cylinder(shape.size[0], shape.size[1])
    return Sphere(shape.size[0])


def _link(robot: Robot, name: str, mesh_dir: str, materials: dict[str, Material]) -> UrdfLink:
    """The link ``name``; each part type's material is added to ``materials`` when first seen."""
    placed = robot.bodies_in(name)
    visuals, collisions = [], []
    for p in placed:
        color = p.part_type.file_stem  # a printed part's name has signs no other name has
        materials.setdefault(color, Material(color, p.part_type.color))
        visuals.append(Visual(f"{p.part}/{p.body.name}", p.in_link,
                              Mesh(f"{mesh_dir}/{p.mesh_name}.stl"), color))
        for i, s in enumerate(p.body.shapes):
            collisions.append(Collision(f"{p.part}/{p.body.name}/{i}",
                                        p.in_link @ geo.transform(s.axis_rotation(), s.pos),
                                        _geometry(s)))
    return UrdfLink(name, link_inertial(placed), tuple(visuals), tuple(collisions))


def build_urdf(robot: Robot, mesh_dir: str = "meshes") -> UrdfRobot:
    """The robot's URDF: per link its summed inertial, mesh visuals below ``mesh_dir`` and
    primitive collisions (a hemisphere as a sphere); servo joints revolute with their range, stall
    torque, no-load speed, damping and friction; each load cell's two halves joined by a fixed joint."""
    materials: dict[str, Material] = {}
    links = tuple(_link(robot, link.name, mesh_dir, materials) for link in robot.links)
    joints = []
    for j in robot.joints:
        if j.revolute:
            servo = j.servo
            lo, hi = servo.range.value
            joints.append(UrdfJoint(
                j.name, "revolute", j.parent, j.child, j.origin, np.asarray(j.axis, dtype=float),
                Limit(servo.stall_torque.value, servo.no_load_speed.value, lo, hi),
                Dynamics(servo.damping.value, servo.frictionloss.value)))
        else:
            joints.append(UrdfJoint(j.name, "fixed", j.parent, j.child, j.origin))
    return UrdfRobot(robot.design.name, links, tuple(joints), tuple(materials.values()))


def rpy(rotation) -> tuple[float, float, float]:
    """URDF's roll, pitch and yaw of a rotation matrix (3x3, or the rotation of a 4x4), angles
    about the fixed x, y and z axes: R = Rz(yaw) Ry(pitch) Rx(roll). Computed as trimesh's
    ``euler_from_matrix`` (static axes ``sxyz``) computes them, operation for operation, so that
    the text is the one yourdfpy wrote: at a pitch of +-90 degrees (gimbal lock) the yaw is 0 and
    the roll takes the whole turn about x."""
    M = np.asarray(rotation, dtype=np.float64)[:3, :3]
    cos_pitch = np.sqrt(M[0, 0] * M[0, 0] + M[1, 0] * M[1, 0])
    if cos_pitch > GIMBAL_LOCK:
        return (np.arctan2(M[2, 1], M[2, 2]), np.arctan2(-M[2, 0], cos_pitch),
                np.arctan2(M[1, 0], M[0, 0]))
    return np.arctan2(-M[1, 2], M[1, 1]), np.arctan2(-M[2, 0], cos_pitch), 0.0


def _numbers(values) -> str:
    """A vector's numbers, as the elements of one numpy array (all integers stay integers)."""
    return " ".join(map(str, np.asarray(values)))


def _origin(parent: etree._Element, pose: np.ndarray) -> None:
    etree.SubElement(parent, "origin", xyz=_numbers(pose[:3, 3]), rpy=" ".join(map(str, rpy(pose))))


def _geometry_element(parent: etree._Element, geometry: Geometry) -> None:
    element = etree.SubElement(parent, "geometry")
    if isinstance(geometry, Box):
        etree.SubElement(element, "box", size=_numbers(geometry.size))
    elif isinstance(geometry, Cylinder):
        etree.SubElement(element, "cylinder", radius=str(geometry.radius), length=str(geometry.length))
    elif isinstance(geometry, Sphere):
        etree.SubElement(element, "sphere", radius=str(geometry.radius))
    else:
        etree.SubElement(element, "mesh", filename=geometry.filename)


def _link_element(parent: etree._Element, link: UrdfLink) -> None:
    element = etree.SubElement(parent, "link", name=link.name)
    inertial = etree.SubElement(element, "inertial")
    _origin(inertial, geo.translation(link.inertial.com))
    etree.SubElement(inertial, "mass", value=str(link.inertial.mass))
    I = link.inertial.inertia
    etree.SubElement(inertial, "inertia", ixx=str(I[0, 0]), ixy=str(I[0, 1]), ixz=str(I[0, 2]),
                     iyy=str(I[1, 1]), iyz=str(I[1, 2]), izz=str(I[2, 2]))
    for visual in link.visuals:
        v = etree.SubElement(element, "visual", name=visual.name)
        _geometry_element(v, visual.mesh)
        _origin(v, visual.origin)
        etree.SubElement(v, "material", name=visual.material)
    for collision in link.collisions:
        c = etree.SubElement(element, "collision", name=collision.name)
        _geometry_element(c, collision.geometry)
        _origin(c, collision.origin)


def _joint_element(parent: etree._Element, joint: UrdfJoint) -> None:
    element = etree.SubElement(parent, "joint", name=joint.name, type=joint.type)
    etree.SubElement(element, "parent", link=joint.parent)
    etree.SubElement(element, "child", link=joint.child)
    _origin(element, joint.origin)
    if joint.axis is not None:
        etree.SubElement(element, "axis", xyz=_numbers(joint.axis))
    if joint.limit is not None:
        limit = joint.limit
        etree.SubElement(element, "limit", effort=str(limit.effort), velocity=str(limit.velocity),
                         lower=str(limit.lower), upper=str(limit.upper))
    if joint.dynamics is not None:
        etree.SubElement(element, "dynamics", damping=str(joint.dynamics.damping),
                         friction=str(joint.dynamics.friction))


def urdf_xml(urdf: UrdfRobot, mesh_dir: str = "meshes") -> bytes:
    """The URDF document, with a ``<mujoco>`` element for MuJoCo's importer."""
    root = etree.Element("robot", name=urdf.name)
    for link in urdf.links:
        _link_element(root, link)
    for joint in urdf.joints:
        _joint_element(root, joint)
    for material in urdf.materials:
        m = etree.SubElement(root, "material", name=material.name)
        etree.SubElement(m, "color", rgba=_numbers(material.rgba))
    mj = etree.SubElement(root, "mujoco")
    etree.SubElement(mj, "compiler", meshdir=mesh_dir, strippath="true", angle="radian",
                     balanceinertia="false", discardvisual="true", fusestatic="false")
    return etree.tostring(etree.ElementTree(root), xml_declaration=True, pretty_print=True,
                          encoding="utf-8")
