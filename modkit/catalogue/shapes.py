"""Primitive shapes of the part catalogue, as meshes and as mass properties.

A part body is a union of non-overlapping primitives (boxes, cylinders,
spheres, half-spheres). Meshes are made with trimesh; mass properties come from
trimesh's integration over the closed mesh, scaled to the body's mass.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from enum import Enum
from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from modkit import geometry as geo
from modkit.catalogue import derived
from modkit.signals import signals_held

if TYPE_CHECKING:  # imported where a mesh is made: reading a catalogue needs none of it (0.5 s)
    import trimesh


def _trimesh():
    """trimesh, imported with Ctrl-C and SIGTERM held: its import swallows a KeyboardInterrupt
    (:mod:`modkit.signals`)."""
    with signals_held():
        import trimesh
    return trimesh


@cache
def _axis_transform(axis: str) -> np.ndarray:
    """The 4x4 transform that turns a shape's own z axis onto ``axis`` (a quarter turn about y
    for x, about -x for y: to the bit the matrices trimesh's ``rotation_matrix`` gives)."""
    if axis == "z":
        return np.eye(4)
    angle, about = {"x": (np.pi / 2, (0, 1, 0)), "y": (-np.pi / 2, (1, 0, 0))}[axis]
    return geo.transform(geo.axis_angle(about, angle))


class ShapeKind(str, Enum):
    """The kind of a part body's primitive shape: box, cylinder, sphere or hemisphere."""

    BOX = "box"
    CYLINDER = "cylinder"
    SPHERE = "sphere"
    HEMISPHERE = "hemisphere"  # flat face at z = 0, dome towards -z


@dataclass(frozen=True)
class Shape:
    """One primitive, placed in its part's frame.

    ``size``: box full extents (x, y, z); cylinder (radius, length); sphere and
    hemisphere (radius,). ``axis`` is the cylinder axis.
    """

    kind: ShapeKind
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: str = "z"

    def axis_rotation(self) -> np.ndarray:
        """The 3x3 rotation that turns the shape's own z axis onto ``axis`` (identity for ``z``)."""
        return _axis_transform(self.axis)[:3, :3]

    def mesh(self) -> trimesh.Trimesh:
        """The shape as a trimesh mesh in its part's frame (metres): a cylinder of 32 sections, a
        sphere or hemisphere from an icosphere."""
        trimesh = _trimesh()

        if self.kind is ShapeKind.BOX:
            m = trimesh.creation.box(extents=self.size)
        elif self.kind is ShapeKind.CYLINDER:
            m = trimesh.creation.cylinder(radius=self.size[0], height=self.size[1], sections=32)
            m.apply_transform(_axis_transform(self.axis))
        else:
            m = trimesh.creation.icosphere(subdivisions=3, radius=self.size[0])
            if self.kind is ShapeKind.HEMISPHERE:
                v = m.vertices.copy()
                v[:, 2] = np.minimum(v[:, 2], 0.0)  # flatten the upper half onto z = 0
                m = trimesh.Trimesh(v, m.faces, process=True)
        m.apply_translation(self.pos)
        return m

    def lowest_point(self, T: np.ndarray) -> float:
        """Lowest world z of this shape when its part sits at pose ``T``."""
        R, p = T[:3, :3], T[:3, 3]
        centre = R @ np.asarray(self.pos) + p
        if self.kind is ShapeKind.BOX:
            half = np.asarray(self.size) / 2
            return float(centre[2] - np.abs(R[2, :]) @ half)
        if self.kind is ShapeKind.CYLINDER:
            r, h = self.size
            a = R @ self.axis_rotation()[:, 2]
            return float(centre[2] - abs(a[2]) * h / 2 - r * np.sqrt(max(0.0, 1 - a[2] ** 2)))
        if self.kind is ShapeKind.SPHERE:
            return float(centre[2] - self.size[0])
        # hemisphere: the dome (towards -z of the part) reaches r below its centre
        # whenever it faces down at all; otherwise the rim circle is lowest
        r = self.size[0]
        a_z = R[2, 2]
        if a_z >= 0.0:
            return float(centre[2] - r)
        return float(centre[2] - r * np.sqrt(max(0.0, 1 - a_z**2)))


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia about the centre of mass (part frame)."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]

    @property
    def inertia_matrix(self) -> np.ndarray:
        """The inertia about the centre of mass as a 3x3 array (kg m^2, part-frame axes)."""
        return np.array(self.inertia)


def union_mesh(shapes: tuple[Shape, ...]) -> trimesh.Trimesh:
    """The meshes of ``shapes`` concatenated into one trimesh mesh (not merged: a part body's
    primitives are meant not to overlap)."""
    trimesh = _trimesh()

    mesh = trimesh.util.concatenate([s.mesh() for s in shapes])
    # trimesh annotates the result as any Geometry; from meshes (or none) it is a Trimesh
    assert isinstance(mesh, trimesh.Trimesh)
    return mesh


def _vec3(v) -> tuple[float, float, float]:
    x, y, z = v
    return float(x), float(y), float(z)


def shapes_key(shapes: tuple[Shape, ...]) -> str:
    """SHA-256 (hex) of a body's shapes, each its kind, size, position and axis: what its mesh
    and mass properties are kept under (:mod:`modkit.catalogue.derived`)."""
    text = json.dumps([[s.kind.value, list(s.size), list(s.pos), s.axis] for s in shapes])
    return hashlib.sha256(text.encode()).hexdigest()


@cache
def body_mesh(shapes: tuple[Shape, ...]) -> bytes:
    """Binary STL of a part body's ``shapes`` as one mesh: the shipped catalogue's kept one
    (:mod:`modkit.catalogue.derived`), else made now (:func:`computed_mesh`)."""
    stored = derived.stored_mesh(shapes_key(shapes))
    return stored if stored is not None else computed_mesh(shapes)


def computed_mesh(shapes: tuple[Shape, ...]) -> bytes:
    """Binary STL of :func:`union_mesh` (trimesh)."""
    data = union_mesh(shapes).export(file_type="stl")
    assert isinstance(data, bytes)  # trimesh types every export's result; an STL is bytes
    return data


@cache
def mass_properties(shapes: tuple[Shape, ...], mass: float) -> MassProperties:
    """Mass properties of the union of ``shapes`` at total ``mass`` (uniform density): the
    shipped catalogue's kept ones (:mod:`modkit.catalogue.derived`), else computed now."""
    stored = derived.stored_mass_properties(shapes_key(shapes), mass)
    if stored is not None:
        return MassProperties(float(mass), *stored)
    return computed_mass_properties(shapes, mass)


def computed_mass_properties(shapes: tuple[Shape, ...], mass: float) -> MassProperties:
    """Mass properties of the union of ``shapes`` at total ``mass``, from trimesh's integration
    over the closed mesh."""
    mesh = union_mesh(shapes)
    volume = float(mesh.volume)
    if volume <= 0:
        raise ValueError("shapes enclose no volume")
    mesh.density = mass / volume
    com = np.asarray(mesh.center_mass, dtype=float)
    inertia = np.asarray(mesh.moment_inertia, dtype=float)  # about the centre of mass
    inertia = (inertia + inertia.T) / 2
    return MassProperties(float(mass), _vec3(com), tuple(_vec3(row) for row in inertia))
