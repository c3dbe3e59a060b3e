"""Parts that overlap in space at the neutral pose, found by MuJoCo's collision detection.

Every part body (and every connector) becomes a free body of its own in a
throw-away model, so that MuJoCo tests all pairs, also those that would sit in
one rigid link of the robot. Pairs that touch by construction, the bodies of
one part and parts joined by a connection, are not reported.
"""

from __future__ import annotations

import mujoco

from modkit.assembly.robot import PlacedBody, Robot
from modkit.errors import Problem
from modkit.export.mjcf import shape_geom

PENETRATION_TOLERANCE = 0.5e-3  # m: deeper than this counts as an overlap


def _shape_geom(body, shape, T) -> None:
    g = body.add_geom()
    shape_geom(g, shape, T)  # a half-sphere is tested as its whole sphere: conservative
    g.contype = g.conaffinity = 1
    g.margin = 0.0


def find_overlaps(robot: Robot) -> list[Problem]:
    """One problem per pair of parts that interpenetrate at the neutral pose."""
    spec = mujoco.MjSpec()
    spec.option.gravity = [0, 0, 0]
    owners: list[PlacedBody] = []
    for i, placed in enumerate(robot.bodies + robot.connectors):
        b = spec.worldbody.add_body()
        b.name = f"b{i}"
        b.add_freejoint()
        b.mass = 1.0
        b.inertia = [1e-3, 1e-3, 1e-3]
        b.explicitinertial = True
        for s in placed.body.shapes:
            _shape_geom(b, s, placed.world)
        owners.append(placed)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    joined = set()
    for c in robot.design.connections:
        name = f"{c.a}~{c.b}"
        joined |= {frozenset((c.a.part, c.b.part)), frozenset((name, c.a.part)),
                   frozenset((name, c.b.part))}
    seen = set()
    problems = []
    for k in range(data.ncon):
        con = data.contact[k]
        if con.dist > -PENETRATION_TOLERANCE:
            continue
        a = owners[model.geom_bodyid[con.geom1] - 1]
        b = owners[model.geom_bodyid[con.geom2] - 1]
        pair = frozenset((a.part, b.part))
        if a.part == b.part or pair in joined or pair in seen:
            continue
        seen.add(pair)
        first, second = sorted((a, b), key=lambda p: p.part)
        where = first.location or second.location
        problems.append(Problem(
            "overlap", f"parts '{first.part}' and '{second.part}' overlap by "
            f"{-con.dist * 1000:.1f} mm at the neutral pose; change a turn or a port so they "
            "do not collide", where, subject=f"{first.part}+{second.part}"))
    return problems
