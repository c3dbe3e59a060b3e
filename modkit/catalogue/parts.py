"""The part catalogue: one YAML file per kit part type in ``parts/``.

Every physical number in a part file is written as ``{value: ..., source: ...}``
so that where it comes from (datasheet, derivation, or "estimate") stays next
to it. Ports carry a frame: a position, an outward normal and a reference
direction, so that a connection and its turn fix the child's pose exactly.

Besides the fixed parts, a catalogue may hold the printed bodies: central bodies built to
order from a family and its arguments, ``printed_ring(ports=6)``, from the data of its
printed-bodies file (``parts/printed.yaml``; :mod:`modkit.catalogue.printed`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from modkit.catalogue.part_type import (
    COLOUR,
    MASS,
    SIZE,
    STEM_SEPARATOR,
    ContactSpec,
    PartBody,
    PartKind,
    PartType,
    Port,
    ServoSpec,
    Sourced,
    file_stem,
    read_sourced,
)
from modkit.catalogue.printed import PRINTED_KEY, PrintedBodies, read_printed_bodies
from modkit.catalogue.shapes import Shape, ShapeKind
from modkit.errors import CatalogueError, Problem, SourceLocation, raise_if_errors
from modkit.io.schema import Range, Reader, choices_text, did_you_mean, name_error, quote
from modkit.io.userfiles import MAX_YAML_BYTES, UserFileError, read_text
from modkit.io.yamlsource import SourceMap, YamlSyntaxError, load_yaml
from modkit.shipped import data_dir

# The part type and its pieces are defined in modkit.catalogue.part_type, below both readers of
# a catalogue's files; this module, the catalogue's public face, names them too.
__all__ = ["BODY_NAMES", "COLOUR", "CONTACT_RANGES", "DIRECTION", "MASS", "MAX_BUILT",
           "MAX_PART_FILES", "MAX_PORTS", "MAX_SHAPES", "POSITION", "SERVO_RANGES", "SIZE",
           "STEM_SEPARATOR", "Catalogue", "ContactSpec", "PartBody", "PartKind", "PartType", "Port",
           "ServoSpec", "Sourced", "default_parts_dir", "file_stem", "load_catalogue"]


# The valid range of every other number in a part file (SI units; MASS, SIZE and COLOUR, which
# the printed-bodies file writes too, are part_type's): wide enough for any kit part, narrow
# enough that a typo (a gain of 1e12) is caught with its line.
POSITION = Range(-1.0, 1.0, "m")  # each coordinate of a point in the part frame
DIRECTION = Range(-100.0, 100.0)  # each coordinate of a direction (normalised after reading)
SERVO_RANGES = {
    "point": POSITION,
    "range": Range(-math.pi, math.pi, "rad"),
    "resolution": Range(0.0, 0.1, "rad", closed_low=False),
    "stall_torque": Range(0.0, 100.0, "N m", closed_low=False),
    "no_load_speed": Range(0.0, 100.0, "rad/s", closed_low=False),
    "kp": Range(0.0, 1000.0, "N m/rad", closed_low=False),
    "damping": Range(0.0, 100.0, "N m s/rad"),
    "armature": Range(0.0, 1.0, "kg m^2"),
    "frictionloss": Range(0.0, 10.0, "N m"),
    "load_friction": Range(0.0, 1.0, "N m per N m of motor torque"),
}
CONTACT_RANGES = {  # MuJoCo's meaning: solref (time constant, damping ratio), solimp (dmin, dmax, width)
    "friction": (Range(0.0, 10.0), Range(0.0, 1.0, "m"), Range(0.0, 1.0, "m")),
    "solref": (Range(0.0, 1.0, "s", closed_low=False), Range(0.0, 10.0, closed_low=False)),
    "solimp": (Range(0.0, 1.0, closed_low=False), Range(0.0, 1.0, closed_low=False),
               Range(0.0, 1.0, "m", closed_low=False)),
}

MAX_PART_FILES = 200
MAX_BUILT = 256  # printed part types a catalogue keeps built; then it starts afresh
MAX_SHAPES = 64  # primitive shapes in one body (the shipped parts use at most 3)

MAX_PORTS = {PartKind.SERVO: 5, PartKind.BODY: 8, PartKind.STRUCTURE: 8,
             PartKind.LOAD_CELL: 2, PartKind.FOOT: 1, PartKind.CONNECTOR: 0}
BODY_NAMES = {PartKind.SERVO: ("case", "horn"), PartKind.LOAD_CELL: ("top", "bottom")}


@dataclass(frozen=True)
class Catalogue:
    """All part types, by name. ``connector`` is the one connector type.

    ``parts`` are the fixed part types of the part files. With ``printed`` (the printed-bodies
    file's data) the catalogue also holds every printed body, named by its family and arguments,
    ``printed_ring(ports=6)``: built the first time it is asked for and kept. They are not part of
    the catalogue's equality (nor of its :func:`modkit.digest.digest`), which compares the part
    files' parts, so that a catalogue's digest is what it was before printed bodies existed."""

    parts: dict = field(default_factory=dict)
    directory: str = ""
    printed: PrintedBodies | None = field(default=None, compare=False)
    _built: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    def __getitem__(self, name: str) -> PartType:
        if name in self.parts:
            return self.parts[name]
        part = self._printed_part(name)
        if part is None:
            raise KeyError(name)
        return part

    def __contains__(self, name: str) -> bool:
        return name in self.parts or self._printed_part(name) is not None

    def printed_parts(self, names) -> tuple[PartType, ...]:
        """The printed bodies among the part types ``names`` (in the order of their canonical
        names, each once): what a digest of a design and this catalogue must add, since the
        catalogue's own digest leaves the printed-bodies data out."""
        built = {self[n].name: self[n] for n in set(names) if n not in self.parts and n in self}
        return tuple(built[n] for n in sorted(built))

    def _printed_part(self, name: str) -> PartType | None:
        """The printed body ``name`` names (any spelling of it), built once; None if it names none."""
        if self.printed is None or not isinstance(name, str):
            return None
        part = self._built.get(name)
        if part is not None:
            return part
        part = self.printed.part_type(name)
        if part is None:
            return None
        part = self._built.get(part.name, part)  # one object for every spelling of one part
        if len(self._built) >= MAX_BUILT:
            self._built.clear()
        self._built[part.name] = self._built[name] = part
        return part

    @property
    def names(self) -> tuple[str, ...]:
        """Every fixed part type's name, the connector's included, and for each printed family
        an example of its use, ``printed_ring(ports=6)`` (its description gives the family's
        arguments and their ranges); sorted. Each of them is a valid part type."""
        examples = self.printed.examples if self.printed is not None else ()
        return tuple(sorted([*self.parts, *examples]))

    @property
    def connector(self) -> PartType:
        """The connector part type, of which every connection is one."""
        return self.parts["connector"]

    def unknown_type_message(self, name: str) -> str:
        """The message for an unknown part type ``name``: for a printed family's name with
        arguments that are not valid, what is wrong with them and how the family is used; else
        the closest valid name, if any is close, and the part types a design may use (every one
        but the connector)."""
        why = self.printed.why_not(name) if self.printed is not None else None
        if why is not None:
            return why
        valid = [n for n in self.names if self[n].kind is not PartKind.CONNECTOR]
        return f"unknown part type '{name}'{did_you_mean(name, valid)}; part types: {choices_text(valid)}"


def default_parts_dir() -> Path:
    """``parts/`` of a source checkout, or the copy installed with the package."""
    return data_dir("parts")


_CATALOGUES: dict = {}


def load_catalogue(directory: str | Path | None = None) -> Catalogue:
    """Read every ``*.yaml`` in ``directory``; raise CatalogueError listing all problems."""
    directory = Path(directory) if directory else default_parts_dir()
    key = str(directory.resolve())
    if key in _CATALOGUES:
        return _CATALOGUES[key]
    problems: list[Problem] = []
    parts: dict[str, PartType] = {}
    if not directory.is_dir():
        raise CatalogueError((Problem("no-catalogue", "not a folder: a catalogue is a folder of "
                                      "part files (*.yaml)", SourceLocation(str(directory))),))
    files = sorted(directory.glob("*.yaml"))
    if len(files) > MAX_PART_FILES:
        raise CatalogueError((Problem("too-many-parts", f"{len(files)} part files in {directory}; a "
                                      f"catalogue may have at most {MAX_PART_FILES}",
                                      SourceLocation(str(directory))),))
    if not files:
        problems.append(Problem("empty-catalogue", f"no part files (*.yaml) in {directory}",
                                SourceLocation(str(directory))))
    printed: PrintedBodies | None = None
    for path in files:
        read = _read_file(path, problems)
        if read is None:
            continue
        if not isinstance(read, PartType):
            if printed is not None:
                problems.append(Problem("duplicate-printed", f"the printed bodies are also described in "
                                        f"{printed.file}; a catalogue has one printed-bodies file",
                                        SourceLocation(str(path), 1, 1)))
            printed = read
            continue
        if read.name in parts:
            problems.append(Problem("duplicate-part", f"part type '{read.name}' is also defined in "
                                    f"{parts[read.name].file}", SourceLocation(str(read.file), 1, 1)))
        parts[read.name] = read
    if printed is not None:
        problems.extend(_printed_name_clashes(parts, printed))
    if "connector" not in parts and not problems:
        problems.append(Problem("no-connector", "the catalogue needs a part named 'connector'",
                                SourceLocation(str(directory))))
    elif "connector" in parts and parts["connector"].kind is not PartKind.CONNECTOR:
        problems.append(Problem("no-connector", f"part 'connector' is a {parts['connector'].kind.value}; "
                                "it must be of kind connector (every connection is one)",
                                SourceLocation(parts["connector"].file, 1, 1)))
    raise_if_errors(problems, CatalogueError)
    catalogue = Catalogue(parts, str(directory), printed)
    _CATALOGUES[key] = catalogue
    return catalogue


def _printed_name_clashes(parts: dict[str, PartType], printed: PrintedBodies) -> list[Problem]:
    """A fixed part named as a printed family, or with the printed parts' file-stem separator in
    its name, would be mistaken for a printed part (or its files for a printed part's)."""
    families = sorted(printed.families)
    return [Problem("duplicate-part", f"part type '{p.name}' is named as a printed family "
                    f"({', '.join(families)}, of {printed.file}) or has '{STEM_SEPARATOR}' in its "
                    "name, as printed parts' files do; rename it", SourceLocation(p.file, 1, 1),
                    subject=p.name)
            for p in parts.values() if p.name in families or STEM_SEPARATOR in p.name]


def _vec(r: Reader, m: dict, path: tuple, key: str, unit_length=False):
    """A 3-vector: a position within :data:`POSITION`, or a direction (made unit length)."""
    v = r.field(m, path, key, "vec3")
    if v is None:
        return None
    valid = DIRECTION if unit_length else POSITION
    if not all([r.check_range(x, valid, path + (key,), f"'{key}' coordinate") for x in v]):
        return None
    v = tuple(float(x) for x in v)
    if unit_length:
        n = math.sqrt(sum(x * x for x in v))
        if n < 1e-9:
            r.problem("zero-vector", f"'{key}' must not be zero", path + (key,))
            return None
        v = tuple(x / n for x in v)
    return v


def _read_shape(r: Reader, raw, path: tuple) -> Shape | None:
    if not r.check_type(raw, "mapping", path, "a shape"):
        return None
    kinds = [k for k in raw if k in ShapeKind._value2member_map_]
    if len(kinds) != 1:
        r.problem("bad-shape", "a shape needs exactly one of: box, cylinder, sphere, hemisphere", path)
        return None
    kind = ShapeKind(kinds[0])
    r.only_keys(raw, path, (kind.value, "pos", "axis"), "a shape")
    pos = _vec(r, raw, path, "pos") if "pos" in raw else (0.0, 0.0, 0.0)
    axis = r.field(raw, path, "axis", "str", default="z", choices=("x", "y", "z"))
    spec = raw[kind.value]
    if kind is ShapeKind.BOX:
        if not r.check_type(spec, "vec3", path + ("box",), "box extents"):
            return None
        size = tuple(spec)
    elif kind is ShapeKind.CYLINDER:
        if not r.check_type(spec, "mapping", path + ("cylinder",), "cylinder"):
            return None
        rad = r.field(spec, path + ("cylinder",), "radius", "number")
        length = r.field(spec, path + ("cylinder",), "length", "number")
        if rad is None or length is None:
            return None
        size = (rad, length)
    else:
        if not r.check_type(spec, "mapping", path + (kind.value,), kind.value):
            return None
        rad = r.field(spec, path + (kind.value,), "radius", "number")
        if rad is None:
            return None
        size = (rad,)
    if not all(x in SIZE for x in size):
        r.problem("bad-shape", f"shape sizes are {', '.join(quote(x) for x in size)}; valid: {SIZE}",
                  path, valid=(str(SIZE),))
        return None
    if pos is None or axis is None:
        return None
    return Shape(kind, tuple(float(x) for x in size), pos, axis)


def _read_file(path: Path, problems: list[Problem]) -> PartType | PrintedBodies | None:
    """One file of a catalogue: a part file, or the printed-bodies file (a mapping of the one
    key ``printed_bodies``); None, with its problems appended to ``problems``, if not valid."""
    file = str(path)
    try:
        data, source = load_yaml(read_text(path, "a part file", MAX_YAML_BYTES), file)
    except (UserFileError, YamlSyntaxError) as exc:
        problems.append(exc.problem)
        return None
    if isinstance(data, dict) and PRINTED_KEY in data:
        return read_printed_bodies(data, source, file, problems)
    return _read_part(data, source, file, problems)


def _read_colour(r: Reader, data: dict) -> list:
    """The part's ``color`` (red, green, blue, opacity, each from 0 to 1); the default grey, with
    a problem, if it is not valid."""
    color = data.get("color", [0.7, 0.7, 0.7, 1.0])
    if not (isinstance(color, list) and len(color) == 4 and all(
            isinstance(c, (int, float)) and not isinstance(c, bool) and c in COLOUR for c in color)):
        r.problem("wrong-type", f"'color' must be a list of 4 numbers from 0 to 1 (red, green, "
                  f"blue, opacity), not {quote(color)}", ("color",))
        color = [0.7, 0.7, 0.7, 1.0]
    return color


def _read_body(r: Reader, bname, raw) -> PartBody | None:
    """The body ``bname`` (its mass and the primitive shapes of its geometry); None, with its
    problems, if not valid."""
    bpath = ("bodies", bname)
    if not r.check_type(raw, "mapping", bpath, f"body '{bname}'"):
        return None
    r.only_keys(raw, bpath, ("mass", "geometry"), f"body '{bname}'")
    if not r.check_name(bname, bpath, "body name", at_key=True):
        return None
    mass = read_sourced(r, raw, bpath, "mass", None, MASS)
    geo = r.field(raw, bpath, "geometry", "mapping") or {}
    gsource = r.field(geo, bpath + ("geometry",), "source", "str") or ""
    raw_shapes = r.field(geo, bpath + ("geometry",), "shapes", "list") or []
    if len(raw_shapes) > MAX_SHAPES:
        r.problem("too-many-shapes", f"body '{bname}' has {len(raw_shapes)} shapes; a body may "
                  f"have at most {MAX_SHAPES}", bpath + ("geometry", "shapes"))
        return None
    read = [_read_shape(r, raw_shape, bpath + ("geometry", "shapes", i))
            for i, raw_shape in enumerate(raw_shapes)]
    shapes = tuple(s for s in read if s is not None)
    if not shapes:
        r.problem("no-shapes", f"body '{bname}' needs at least one shape", bpath)
        return None
    if mass is None:
        return None
    return PartBody(str(bname), mass, shapes, gsource)


def _read_bodies(r: Reader, raw_bodies: dict, kind: PartKind) -> list[PartBody]:
    """The valid bodies of a part of ``kind``, each body's problems reported, and one if the
    part does not have the bodies its kind has (:data:`BODY_NAMES`, else exactly one)."""
    wanted = BODY_NAMES.get(kind)
    if wanted and set(raw_bodies) != set(wanted):
        r.problem("bad-bodies", f"a {kind.value} part has the bodies {', '.join(wanted)}", ("bodies",))
    elif not wanted and len(raw_bodies) != 1:
        r.problem("bad-bodies", f"a {kind.value} part has exactly one body", ("bodies",))
    bodies = []
    for bname, raw in raw_bodies.items():
        body = _read_body(r, bname, raw)
        if body is not None:
            bodies.append(body)
    return bodies


def _read_port(r: Reader, pname, raw, body_names: list[str]) -> Port | None:
    """The port ``pname``: on one of ``body_names``, its position and a frame of a unit normal
    and a reference direction perpendicular to it; None, with its problems, if not valid."""
    ppath = ("ports", pname)
    if not r.check_name(pname, ppath, "port name", at_key=True) or \
            not r.check_type(raw, "mapping", ppath, f"port '{pname}'"):
        return None
    r.only_keys(raw, ppath, ("body", "pos", "normal", "ref"), f"port '{pname}'")
    body = r.field(raw, ppath, "body", "str", choices=body_names)
    pos = _vec(r, raw, ppath, "pos")
    normal = _vec(r, raw, ppath, "normal", unit_length=True)
    ref = _vec(r, raw, ppath, "ref", unit_length=True)
    if None in (body, pos, normal, ref):
        return None
    if abs(float(np.dot(normal, ref))) > 1e-6:
        r.problem("bad-port-frame", f"port '{pname}': 'ref' must be perpendicular to 'normal'",
                  ppath + ("ref",))
        return None
    return Port(str(pname), body, pos, normal, ref)


def _read_ports(r: Reader, raw_ports: dict, kind: PartKind, body_names: list[str]) -> list[Port]:
    """The valid ports of a part of ``kind``, each port's problems reported, and one if it has
    more than its kind may (:data:`MAX_PORTS`)."""
    if len(raw_ports) > MAX_PORTS[kind]:
        r.problem("too-many-ports", f"a {kind.value} part has at most {MAX_PORTS[kind]} ports, "
                  f"not {len(raw_ports)}", ("ports",))
    ports = []
    for pname, raw in raw_ports.items():
        port = _read_port(r, pname, raw, body_names)
        if port is not None:
            ports.append(port)
    return ports


def _read_servo(r: Reader, data: dict, raw_ports: dict) -> ServoSpec | None:
    """A servo's joint (``servo``: its axis, point and range, and the numbers of
    :data:`SERVO_RANGES`); None if any is missing or not valid. A servo also needs a port on its
    horn."""
    raw = r.field(data, (), "servo", "mapping") or {}
    sp = ("servo",)
    axis = _vec(r, raw, sp, "axis", unit_length=True)
    point = read_sourced(r, raw, sp, "point", 3, SERVO_RANGES["point"])
    joint_range = read_sourced(r, raw, sp, "range", 2, SERVO_RANGES["range"])
    scalars = {k: read_sourced(r, raw, sp, k, None, SERVO_RANGES[k]) for k in (
        "resolution", "stall_torque", "no_load_speed", "kp", "damping", "armature", "frictionloss")}
    optional = {k: read_sourced(r, raw, sp, k, None, SERVO_RANGES[k]) for k in ("load_friction",)
                if k in raw}
    r.only_keys(raw, sp, ("axis", "point", "range") + tuple(scalars) + ("load_friction",), "'servo'")
    scalars_read = {k: v for k, v in scalars.items() if v is not None}
    servo = None
    if joint_range is not None and joint_range.value[0] >= joint_range.value[1]:
        r.problem("out-of-range", f"'range' is {list(joint_range.value)}: its lower end must be "
                  "below its upper end", sp + ("range", "value"))
    elif axis is not None and point is not None and joint_range is not None \
            and len(scalars_read) == len(scalars):
        servo = ServoSpec(axis, point, joint_range, **scalars_read,
                          **{k: v for k, v in optional.items() if v is not None})
    if raw_ports and not any(isinstance(p, dict) and p.get("body") == "horn"
                             for p in raw_ports.values()):
        r.problem("no-horn-port", "a servo needs at least one port on its 'horn' body", ("ports",))
    return servo


def _read_contact(r: Reader, data: dict) -> ContactSpec | None:
    """A foot's ``contact`` (friction, solref, solimp); None if any is missing or not valid."""
    raw = r.field(data, (), "contact", "mapping") or {}
    friction, solref, solimp = (read_sourced(r, raw, ("contact",), k, n, CONTACT_RANGES[k])
                                for k, n in (("friction", 3), ("solref", 2), ("solimp", 3)))
    if friction is not None and solref is not None and solimp is not None:
        return ContactSpec(friction, solref, solimp)
    return None


def _read_kind_data(r: Reader, data: dict, kind: PartKind, raw_ports: dict,
                    body_names: list[str]) -> dict:
    """What a part of ``kind`` needs besides bodies and ports, as :class:`PartType`'s keyword
    arguments: a servo's joint, a load cell's sensing body and site, a central body's IMU, a
    foot's contact, the connector's length (each left out, or None, if not valid)."""
    extra: dict = {}
    if kind is PartKind.SERVO:
        servo = _read_servo(r, data, raw_ports)
        if servo is not None:
            extra["servo"] = servo
    if kind is PartKind.LOAD_CELL:
        raw = r.field(data, (), "sensor", "mapping") or {}
        extra["sensor_body"] = r.field(raw, ("sensor",), "body", "str", choices=body_names)
        extra["sensor_site"] = _vec(r, raw, ("sensor",), "site")
    if kind is PartKind.BODY:
        raw = r.field(data, (), "imu", "mapping") or {}
        extra["imu_body"] = r.field(raw, ("imu",), "body", "str", choices=body_names)
        extra["imu_site"] = _vec(r, raw, ("imu",), "pos")
    if kind is PartKind.FOOT:
        contact = _read_contact(r, data)
        if contact is not None:
            extra["contact"] = contact
    if kind is PartKind.CONNECTOR:
        extra["length"] = read_sourced(r, data, (), "length", None, SIZE)
    return extra


def _read_part(data, source: SourceMap, file: str, problems: list[Problem]) -> PartType | None:
    """The part type a part file's ``data`` describes; None, with its problems, if not valid."""
    r = Reader(source, problems)
    before = len(problems)
    if not r.check_type(data, "mapping", (), "a part file"):
        return None
    r.only_keys(data, (), ("name", "kind", "description", "color", "bodies", "servo", "sensor",
                           "imu", "contact", "ports", "length"), "a part file")
    name = r.field(data, (), "name", "str")
    kind_text = r.field(data, (), "kind", "str", choices=[k.value for k in PartKind])
    description = r.field(data, (), "description", "str", default="")
    color = _read_colour(r, data)
    if name is not None and not r.check_name(name, ("name",), "the part's name"):
        name = None
    if kind_text is None or name is None:
        return None
    kind = PartKind(kind_text)
    raw_bodies = r.field(data, (), "bodies", "mapping") or {}
    bodies = _read_bodies(r, raw_bodies, kind)
    # every well-named body, also one with another problem: a port on it gets no second message
    body_names = [str(b) for b in raw_bodies if not name_error(b, "")]
    raw_ports = r.field(data, (), "ports", "mapping", default={}) or {}
    ports = _read_ports(r, raw_ports, kind, body_names)
    extra = _read_kind_data(r, data, kind, raw_ports, body_names)
    if len(problems) > before:
        return None
    red, green, blue, opacity = (float(c) for c in color)
    return PartType(name=name, kind=kind, description=description,
                    color=(red, green, blue, opacity), bodies=tuple(bodies), ports=tuple(ports),
                    file=file, **extra)
