"""URDF writer, through yourdfpy's model classes.

Links carry the same inertials as the MJCF (one per link, summed from the part
bodies), visual meshes by relative path (``meshes/<part type>.<body>.stl``) and the
primitive collision shapes. Servo joints are ``revolute`` with the AX-12A
limits; the load cell's two halves are joined by a ``fixed`` joint. The root
link floats (URDF has no floating joint; consumers add one). A ``<mujoco>``
extension element tells MuJoCo's URDF importer where the meshes are.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from modkit import geometry as geo
from modkit.assembly.inertia import link_inertial
from modkit.assembly.robot import Robot
from modkit.catalogue.shapes import ShapeKind
from modkit.signals import signals_held

if TYPE_CHECKING:  # imported where a URDF is built: unpickling a compiled robot needs none of it (0.4 s)
    import yourdfpy


def _yourdfpy():
    """yourdfpy, imported with Ctrl-C and SIGTERM held: it imports trimesh, whose import swallows a
    KeyboardInterrupt (:mod:`modkit.signals`)."""
    with signals_held():
        import yourdfpy
    return yourdfpy


def _geometry(shape) -> yourdfpy.Geometry:
    ydf = _yourdfpy()
    if shape.kind is ShapeKind.BOX:
        return ydf.Geometry(box=ydf.Box(size=np.array(shape.size)))
    if shape.kind is ShapeKind.CYLINDER:
        return ydf.Geometry(cylinder=ydf.Cylinder(radius=shape.size[0],
                                                  length=shape.size[1]))
    return ydf.Geometry(sphere=ydf.Sphere(radius=shape.size[0]))


def build_urdf(robot: Robot, mesh_dir: str = "meshes") -> yourdfpy.URDF:
    """The robot as a yourdfpy URDF: per link its summed inertial, mesh visuals below ``mesh_dir``
    and primitive collisions (a hemisphere as a sphere); servo joints revolute with their range, stall
    torque, no-load speed, damping and friction; each load cell's two halves joined by a fixed joint."""
    ydf = _yourdfpy()
    materials: dict[str, yourdfpy.Material] = {}
    links, joints = [], []
    for link in robot.links:
        placed = robot.bodies_in(link.name)
        inertial = link_inertial(placed)
        visuals, collisions = [], []
        for p in placed:
            color = p.part_type.file_stem  # a printed part's name has signs no other name has
            materials.setdefault(color, ydf.Material(
                name=color, color=ydf.Color(rgba=np.array(p.part_type.color))))
            visuals.append(ydf.Visual(
                name=f"{p.part}/{p.body.name}", origin=p.in_link,
                geometry=ydf.Geometry(mesh=ydf.Mesh(filename=f"{mesh_dir}/{p.mesh_name}.stl")),
                material=ydf.Material(name=color)))
            for i, s in enumerate(p.body.shapes):
                collisions.append(ydf.Collision(
                    name=f"{p.part}/{p.body.name}/{i}",
                    origin=p.in_link @ geo.transform(s.axis_rotation(), s.pos),
                    geometry=_geometry(s)))
        links.append(ydf.Link(
            name=link.name,
            inertial=ydf.Inertial(origin=geo.translation(inertial.com), mass=inertial.mass,
                                       inertia=inertial.inertia),
            visuals=visuals, collisions=collisions))
    for j in robot.joints:
        if j.revolute:
            servo = j.servo
            lo, hi = servo.range.value
            joints.append(ydf.Joint(
                name=j.name, type="revolute", parent=j.parent, child=j.child, origin=j.origin,
                axis=np.asarray(j.axis, dtype=float),
                limit=ydf.Limit(effort=servo.stall_torque.value,
                                     velocity=servo.no_load_speed.value, lower=lo, upper=hi),
                dynamics=ydf.Dynamics(damping=servo.damping.value,
                                           friction=servo.frictionloss.value)))
        else:
            joints.append(ydf.Joint(name=j.name, type="fixed", parent=j.parent,
                                         child=j.child, origin=j.origin))
    model = ydf.Robot(name=robot.design.name, links=links, joints=joints,
                      materials=list(materials.values()))
    return ydf.URDF(robot=model, build_scene_graph=False, load_meshes=False,
                    filename_handler=ydf.filename_handler_null)


def urdf_xml(urdf: yourdfpy.URDF, mesh_dir: str = "meshes") -> bytes:
    """The URDF document, with a ``<mujoco>`` element for MuJoCo's importer."""
    tree = urdf.write_xml()
    root = tree.getroot()
    mj = etree.SubElement(root, "mujoco")
    etree.SubElement(mj, "compiler", meshdir=mesh_dir, strippath="true", angle="radian",
                     balanceinertia="false", discardvisual="true", fusestatic="false")
    return etree.tostring(tree, xml_declaration=True, pretty_print=True, encoding="utf-8")
