"""Link inertials: the part bodies of a link, summed about the link's centre of mass."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from modkit import geometry as geo
from modkit.assembly.robot import PlacedBody


@dataclass(frozen=True, eq=False)
class LinkInertial:
    """The summed inertial of one link: ``mass`` in kg, ``com`` in m (link frame) and ``inertia``
    in kg m^2, 3x3 about the centre of mass with link-frame axes."""

    mass: float
    com: np.ndarray  # in the link frame
    inertia: np.ndarray  # 3x3 about the com, link-frame axes


def link_inertial(bodies: tuple[PlacedBody, ...]) -> LinkInertial:
    """Sum of each body's trimesh mass properties, moved into the link frame."""
    items = []
    for b in bodies:
        mp = b.body.mass_properties
        R, p = b.in_link[:3, :3], b.in_link[:3, 3]
        items.append((mp.mass, R @ np.array(mp.com) + p, geo.rotate_inertia(mp.inertia_matrix, R)))
    mass = float(sum(m for m, _, _ in items))
    com = np.sum([m * c for m, c, _ in items], axis=0) / mass
    inertia = sum((geo.parallel_axis(I, m, c - com) for m, c, I in items), np.zeros((3, 3)))
    return LinkInertial(mass, com, (inertia + inertia.T) / 2)
