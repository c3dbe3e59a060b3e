"""What a part type is: its kind, bodies and ports, and its servo, load-cell, IMU, contact or
connector data, every number with where it comes from (:class:`Sourced`); and the reading of
such a number, ``{value: ..., source: ...}``, with the ranges of those that both catalogue files
write.

Both readers of a catalogue's files build on this module: the part files'
(:mod:`modkit.catalogue.parts`, whose public face re-exports these names) and the printed-bodies
file's (:mod:`modkit.catalogue.printed`), which the first calls for that one file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum
from typing import Generic, TypeVar, overload

import numpy as np

from modkit.catalogue.shapes import MassProperties, Shape, mass_properties
from modkit.io.schema import NAME, Range, Reader


class PartKind(str, Enum):
    """What a kit part is: a servo, the connector, a load cell, a foot, a central body (the one
    with the IMU) or a passive structural part."""

    SERVO = "servo"
    CONNECTOR = "connector"
    LOAD_CELL = "load_cell"
    FOOT = "foot"
    BODY = "body"
    STRUCTURE = "structure"


# The ranges of the numbers both catalogue files write (SI units): wide enough for any kit part,
# narrow enough that a typo (a mass in grams) is caught with its line.
MASS = Range(1e-4, 10.0, "kg")  # 0.1 g to 10 kg
SIZE = Range(1e-4, 1.0, "m")  # 0.1 mm to 1 m: shape extents, radii, lengths; connector length
COLOUR = Range(0.0, 1.0)

STEM_SEPARATOR = "--"  # in a printed part's file stem, before each argument

_V = TypeVar("_V", float, tuple[float, ...])  # a number, or a vector of numbers


@dataclass(frozen=True)
class Sourced(Generic[_V]):
    """A number (or tuple of numbers) and where it comes from."""

    value: _V
    source: str


@dataclass(frozen=True)
class Port:
    """A connector site on a part: frame axes z = normal (outward), x = ref."""

    name: str
    body: str
    pos: tuple[float, float, float]
    normal: tuple[float, float, float]
    ref: tuple[float, float, float]

    def frame(self) -> np.ndarray:
        """4x4 pose of the port frame in the part frame."""
        from modkit.geometry import frame_from_normal_ref, transform

        return transform(frame_from_normal_ref(self.normal, self.ref), self.pos)


@dataclass(frozen=True)
class PartBody:
    """A rigid piece of a part; servos and load cells have two."""

    name: str
    mass: Sourced[float]
    shapes: tuple[Shape, ...]
    geometry_source: str

    @property
    def mass_properties(self) -> MassProperties:
        """Mass (kg), centre of mass (m) and inertia (kg m^2) of this body in its part's frame, its
        shapes at uniform density; cached."""
        return mass_properties(self.shapes, float(self.mass.value))


@dataclass(frozen=True)
class ServoSpec:
    """The revolute joint of a servo: horn relative to case about ``axis``."""

    axis: tuple[float, float, float]
    point: Sourced[tuple[float, ...]]
    range: Sourced[tuple[float, ...]]
    resolution: Sourced[float]
    stall_torque: Sourced[float]
    no_load_speed: Sourced[float]
    kp: Sourced[float]
    damping: Sourced[float]
    armature: Sourced[float]
    frictionloss: Sourced[float]
    load_friction: Sourced[float] = Sourced(0.0, "not given: no load-dependent friction")


@dataclass(frozen=True)
class ContactSpec:
    """A foot's MuJoCo contact parameters, each with its source: ``friction`` (sliding, torsional
    in m, rolling in m), ``solref`` (time constant in s, damping ratio) and ``solimp`` (dmin, dmax,
    width in m)."""

    friction: Sourced[tuple[float, ...]]
    solref: Sourced[tuple[float, ...]]
    solimp: Sourced[tuple[float, ...]]


@dataclass(frozen=True)
class PartType:
    """One kit part type as its part file describes it: kind, bodies and ports, and what its kind
    needs: ``servo`` (a servo), ``sensor_body`` and ``sensor_site`` (a load cell), ``imu_body`` and
    ``imu_site`` (a central body), ``contact`` (a foot), ``length`` (the connector)."""

    name: str
    kind: PartKind
    description: str
    color: tuple[float, float, float, float]
    bodies: tuple[PartBody, ...]
    ports: tuple[Port, ...]
    file: str
    servo: ServoSpec | None = None
    sensor_body: str | None = None  # load cell: the body below the sensing plane
    sensor_site: tuple[float, float, float] | None = None
    imu_body: str | None = None
    imu_site: tuple[float, float, float] | None = None
    contact: ContactSpec | None = None
    length: Sourced[float] | None = None  # connector only

    @property
    def mass(self) -> float:
        """Mass of all the part's bodies together, in kg."""
        return sum(float(b.mass.value) for b in self.bodies)

    def port(self, name: str) -> Port:
        """The port called ``name``; raise KeyError if the part has none."""
        for p in self.ports:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def port_names(self) -> tuple[str, ...]:
        """The part's port names, in the order its part file lists them."""
        return tuple(p.name for p in self.ports)

    @property
    def file_stem(self) -> str:
        """The name as file and model element names spell it (:func:`file_stem`)."""
        return file_stem(self.name)

    def body(self, name: str) -> PartBody:
        """The body called ``name`` (e.g. a servo's ``case`` or ``horn``); raise KeyError if none is."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)


def file_stem(name: str) -> str:
    """A part type's ``name`` as file and model element names spell it: a name
    (:data:`modkit.io.schema.NAME`) as it is; a printed part's, ``printed_ring(ports=6,
    radius=0.072)``, in letters, digits, '_' and '-' only: ``printed_ring--ports-6--radius-0p072``
    (each argument after :data:`STEM_SEPARATOR` as name-value, its '.' spelt 'p', a '-' 'm',
    any other sign '_'). No fixed part's name has the separator
    (:func:`modkit.catalogue.parts.load_catalogue`)."""
    if NAME.fullmatch(name):
        return name
    spelt = lambda text: re.sub(r"[^A-Za-z0-9_]", "_", text.strip().replace(".", "p").replace("-", "m"))
    family, _, rest = name.partition("(")
    arguments = [a.partition("=") for a in rest.rstrip().removesuffix(")").split(",") if a.strip()]
    return STEM_SEPARATOR.join([spelt(family), *(f"{spelt(k)}-{spelt(v)}" for k, _, v in arguments)])


@overload
def read_sourced(r: Reader, m: dict, path: tuple, key: str, n: None,
                 valid) -> Sourced[float] | None:
    """A number (``n`` is None)."""


@overload
def read_sourced(r: Reader, m: dict, path: tuple, key: str, n: int,
                 valid) -> Sourced[tuple[float, ...]] | None:
    """A vector of ``n`` numbers."""


def read_sourced(r: Reader, m: dict, path: tuple, key: str, n: int | None,
                 valid) -> Sourced[float] | Sourced[tuple[float, ...]] | None:
    """Read ``{value, source}``; ``n`` is the vector length, None for a scalar; ``valid`` the
    :class:`Range` of the value (or of each element, or a tuple of one per element)."""
    raw = r.field(m, path, key, "mapping")
    if raw is None:
        return None
    r.only_keys(raw, path + (key,), ("value", "source"), f"'{key}'")
    source = r.field(raw, path + (key,), "source", "str")
    if "value" not in raw:
        r.problem("missing-field", f"'{key}' needs a 'value'", path + (key,))
        return None
    value = raw["value"]
    vpath = path + (key, "value")
    if n is None:
        if not r.check_type(value, "number", vpath, f"'{key}' value") or \
                not r.check_range(value, valid, vpath, f"'{key}'"):
            return None
        return Sourced(float(value), source or "")
    if not (isinstance(value, list) and len(value) == n and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        r.problem("wrong-type", f"'{key}' value must be a list of {n} numbers", vpath)
        return None
    ranges = valid if isinstance(valid, tuple) else (valid,) * n
    if not all([r.check_range(v, w, vpath, f"'{key}' element {i + 1}")
                for i, (v, w) in enumerate(zip(value, ranges))]):
        return None
    return Sourced(tuple(float(v) for v in value), source or "")
