"""The URDF as modkit wrote it through yourdfpy's model classes until issue 28 (``build_urdf`` and
``urdf_xml`` of modkit/export/urdf.py before it wrote the document with lxml itself), kept only
here: the writer's bytes must stay the ones this writes (tests/export/test_urdf.py)."""

from __future__ import annotations

import numpy as np
import yourdfpy as ydf
from lxml import etree

from modkit import geometry as geo
from modkit.assembly.inertia import link_inertial
from modkit.assembly.robot import Robot
from modkit.catalogue.shapes import ShapeKind


def _geometry(shape) -> ydf.Geometry:
    if shape.kind is ShapeKind.BOX:
        return ydf.Geometry(box=ydf.Box(size=np.array(shape.size)))
    if shape.kind is ShapeKind.CYLINDER:
        return ydf.Geometry(cylinder=ydf.Cylinder(radius=shape.size[0], length=shape.size[1]))
    return ydf.Geometry(sphere=ydf.Sphere(radius=shape.size[0]))


def yourdfpy_urdf(robot: Robot, mesh_dir: str = "meshes") -> ydf.URDF:
    """The robot as a yourdfpy URDF, as modkit built it."""
    materials: dict[str, ydf.Material] = {}
    links, joints = [], []
    for link in robot.links:
        placed = robot.bodies_in(link.name)
        inertial = link_inertial(placed)
        visuals, collisions = [], []
        for p in placed:
            color = p.part_type.file_stem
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


def yourdfpy_urdf_xml(robot: Robot, mesh_dir: str = "meshes") -> bytes:
    """The URDF document as modkit wrote it: yourdfpy's ``write_xml`` and the ``<mujoco>`` element."""
    tree = yourdfpy_urdf(robot, mesh_dir).write_xml()
    mj = etree.SubElement(tree.getroot(), "mujoco")
    etree.SubElement(mj, "compiler", meshdir=mesh_dir, strippath="true", angle="radian",
                     balanceinertia="false", discardvisual="true", fusestatic="false")
    return etree.tostring(tree, xml_declaration=True, pretty_print=True, encoding="utf-8")
