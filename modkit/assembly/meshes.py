"""STL meshes of the catalogue's part bodies, made once per part type."""

from __future__ import annotations

from modkit.assembly.robot import Robot
from modkit.catalogue.shapes import Shape, body_mesh


def stl_bytes(shapes: tuple[Shape, ...]) -> bytes:
    """Binary STL of a part body's primitive ``shapes`` (metres) as one mesh
    (:func:`modkit.catalogue.shapes.body_mesh`: the shipped ones kept, others made)."""
    return body_mesh(shapes)


def robot_meshes(robot: Robot) -> dict[str, bytes]:
    """Mesh name -> binary STL for every part body the robot uses."""
    out = {}
    for b in robot.bodies + robot.connectors:
        if b.mesh_name not in out:
            out[b.mesh_name] = stl_bytes(b.body.shapes)
    return out
