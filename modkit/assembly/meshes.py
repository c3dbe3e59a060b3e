"""STL meshes of the catalogue's part bodies, made once per part type."""

from __future__ import annotations

from modkit.assembly.robot import Robot
from modkit.catalogue.shapes import body_mesh


def robot_meshes(robot: Robot) -> dict[str, bytes]:
    """Mesh name -> binary STL for every part body the robot uses."""
    out = {}
    for b in robot.bodies + robot.connectors:
        if b.mesh_name not in out:
            out[b.mesh_name] = body_mesh(b.body.shapes)  # the shipped ones kept, others made
    return out
