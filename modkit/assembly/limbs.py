"""The limb/sensor map, derived from the assembled robot's geometry.

One limb per foot: the servos on the path from the body to that foot, and the
load cell on that path. Each servo's role comes from the kinematic Jacobian of
the foot's ground-contact point at the neutral pose, column by column:

    v_j = a_j x (p_foot - p_j)          (foot velocity per rad of servo j)

split into its vertical, forward and lateral parts. The servo with the largest
vertical part among those whose vertical part dominates is the limb's
**lift** servo, its sign the sign of that part (positive lift raises the
foot); likewise the **swing** servo for the forward part (positive swing moves
the foot forward). A limb that points along the forward axis (front and rear
limbs of radial designs) has no servo whose motion is mostly forward; there the
other servo with the largest forward part becomes the swing servo, provided
that part is at least ``SWING_MIN_SHARE`` of its motion. Everything else is
**other**.

A derived lift or swing servo whose own part (vertical, forward) is less than
``AMBIGUOUS_RATIO`` times the largest of the other two is reported as a warning
(``ambiguous-role``, with the three parts in mm/rad): e.g. a swing servo that moves
its foot mostly sideways pushes the robot sideways as much as it walks it. A
servo override that sets the role confirms it, and silences the warning.

Labels follow the feet's symmetry, seen from above (with the forward axis f and up z, left is
z x f; feet match where they lie within ``SYMMETRY_TOLERANCE`` of each other):

- **radial**, P1..Pn counter-clockwise, P1 the foot nearest the forward axis (the one
  counter-clockwise of it where two are as near), when a turn by 360/n degrees about the
  body's centre maps the n >= 3 feet onto each other (a starfish, however far its feet sit off
  their radial lines);
- **sides**, R1..Rk and L1..Lk front to back, when the mirror image about the forward axis maps
  them onto each other, none within ``SIDE_TOLERANCE`` of the axis;
- for a design with neither symmetry (a shorter leg, a missing one), sides when every foot lies
  clearly on one side and both sides have as many, radial otherwise. ``ccw_index`` is the paper's
numbering: counter-clockwise from above, starting just after straight behind,
so a quadruped gets 1 = R2, 2 = R1, 3 = L1, 4 = L2.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from modkit.assembly.robot import Robot
from modkit.design.graph import Role
from modkit.errors import Problem, Severity, raise_if_errors

SIDE_TOLERANCE = 0.01  # m: a foot closer than this to the forward axis is on neither side
SYMMETRY_TOLERANCE = 0.015  # m: feet this near match, for the labels (estimate: 1/3 of a 46 mm offset)
SWING_MIN_SHARE = 0.25  # fraction of a servo's foot motion that must be forward to swing
AMBIGUOUS_RATIO = 1.2  # a lift (swing) servo's vertical (forward) part must beat each other part by this
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class ServoRole:
    """What a servo does for its limb: lift or swing its foot, with the sign that makes a
    positive angle raise it or move it forward (derived from the foot's Jacobian, or the
    design's override)."""

    name: str
    limb: str | None
    role: Role
    sign: int
    overridden: bool
    foot_velocity: tuple[float, float, float]  # (vertical, forward, lateral) m/rad


GRAVITY = 9.81  # m/s^2: MuJoCo's default, which the MJCF writer keeps (the runtime reads the model's)


@dataclass(frozen=True)
class LoadCellMap:
    """A load cell and its place in the graph. Its MuJoCo ``force`` sensor reads, in the site
    frame, the force between the two halves; the ground's normal reaction on the foot at rest
    is ``-up_sign * reading[up_axis] + mass_below * g`` (the sensor does not carry the
    half-cell and foot hanging below it). ``limb`` is the limb whose path from the body to its
    foot it sits on (None where it carries several limbs, in a body or a spine), ``to_foot``
    how far it is from that foot's ground contact at the neutral pose (m)."""

    part: str
    up_axis: int  # which axis of the sensor site points most nearly up at the neutral pose
    up_sign: int
    mass_below: float  # kg of robot below the sensing plane
    limb: str | None = None
    to_foot: float = 0.0

    def normal_force(self, reading, g: float = GRAVITY) -> float:
        """The ground's normal reaction on the foot, N, from one force ``reading`` (3 values)."""
        return float(-self.up_sign * reading[self.up_axis] + self.mass_below * g)


@dataclass(frozen=True)
class Limb:
    """One limb: a foot, the servos on its path from the body, its lift and swing servos, its
    load cell, and its labels (R1..Rk/L1..Lk or P1..Pn, and the paper's ccw index)."""

    label: str
    ccw_index: int
    foot: str
    foot_position: tuple[float, float, float]  # world, neutral pose, standing
    servos: tuple[str, ...]  # body to foot
    lift: str | None
    swing: str | None
    load_cell: LoadCellMap | None


@dataclass(frozen=True)
class Addresses:
    """Where things are in the compiled MuJoCo model (filled by the compiler from what the MJCF
    writer made)."""

    actuators: dict = field(default_factory=dict)  # servo -> actuator id
    qpos: dict = field(default_factory=dict)  # servo -> qpos address
    sensors: dict = field(default_factory=dict)  # sensor name -> (adr, dim)
    forces: dict = field(default_factory=dict)  # load cell part -> its force sensor's name
    imu: dict = field(default_factory=dict)  # "gyro", "accelerometer", "orientation" -> name


@dataclass(frozen=True)
class LimbMap:
    """The limb/sensor map of a robot, derived from its graph and geometry (see the module's
    docstring), with where its servos and sensors are in the compiled MuJoCo model."""

    robot: str
    forward: tuple[float, float, float]
    labelling: str  # "sides" or "radial"
    limbs: tuple[Limb, ...]  # sorted by ccw_index
    servos: tuple[ServoRole, ...]  # in actuator order
    mass: float
    weight: float
    addresses: Addresses = field(default_factory=Addresses)
    cells: tuple[LoadCellMap, ...] = ()  # every load cell: the limbs' own (limb order), then the others

    def limb(self, label: str) -> Limb:
        """The limb labelled ``label`` (e.g. ``R1``)."""
        return next(l for l in self.limbs if l.label == label)

    @property
    def load_cells(self) -> tuple[LoadCellMap, ...]:
        """Every load cell the controller reads: each limb's own (the one nearest its foot), in
        limb order, then every other cell of the robot (a second one in a limb, one in the
        body), in the order of :attr:`cells`."""
        own = tuple(l.load_cell for l in self.limbs if l.load_cell is not None)
        return own + tuple(c for c in self.cells if c not in own)

    @property
    def body_motors(self) -> tuple[int, ...]:
        """The motor indices (actuator order) of the body servos: those of no limb (a spine's)."""
        return tuple(i for i, s in enumerate(self.servos) if s.role is Role.BODY)

    @property
    def cell_labels(self) -> tuple[str, ...]:
        """A name per load cell of :attr:`load_cells`: its limb's label for a limb's own cell,
        the limb's label and the cell's own name for another cell in a limb ("L1 thigh_cell"),
        else the cell's part name."""
        own = {l.load_cell.part: l.label for l in self.limbs if l.load_cell is not None}
        return tuple(own.get(c.part) or (f"{c.limb} {c.part.rsplit('.', 1)[-1]}" if c.limb else c.part)
                     for c in self.load_cells)

    def own_cells(self) -> tuple[tuple[int, ...], ...]:
        """Per limb (limb order), the indices in :attr:`load_cells` of the cells on its own
        path (its own first): where eq. (8) takes the sign of the limb's row of K."""
        cells = self.load_cells
        return tuple(tuple(sorted((i for i, c in enumerate(cells) if c.limb == l.label
                                   or (l.load_cell is not None and c.part == l.load_cell.part)),
                                  key=lambda i: cells[i].to_foot)) for l in self.limbs)

    def require_drivable(self, location=None) -> None:
        """Raise DesignError unless every limb has a lift and a swing servo and a load cell,
        which twitch learning and the Tegotae controller need."""
        problems = [Problem("not-drivable", f"limb {l.label} (foot '{l.foot}') has no {what}: "
                            "twitch learning and the Tegotae controller need a lift servo, a "
                            "swing servo and a load cell in every limb", location, subject=l.label)
                    for l in self.limbs for what, have in (("lift servo", l.lift),
                                                           ("swing servo", l.swing),
                                                           ("load cell", l.load_cell))
                    if have is None]
        if not self.limbs:
            problems.append(Problem("not-drivable", "the robot has no limbs", location))
        raise_if_errors(problems)

    def servo(self, name: str) -> ServoRole:
        """The role of the servo named ``name``."""
        return next(s for s in self.servos if s.name == name)

    def to_dict(self) -> dict:
        """The map as JSON-ready data (the body of ``maps.json``)."""
        d = asdict(self)
        for s in d["servos"]:
            s["role"] = s["role"].value if isinstance(s["role"], Role) else s["role"]
        d["addresses"]["sensors"] = {k: list(v) for k, v in self.addresses.sensors.items()}
        return d

    @classmethod
    def from_dict(cls, d: dict) -> LimbMap:
        """The map again from :meth:`to_dict`'s data."""
        limbs = tuple(Limb(**{**l, "foot_position": tuple(l["foot_position"]),
                              "servos": tuple(l["servos"]),
                              "load_cell": LoadCellMap(**l["load_cell"]) if l["load_cell"] else None})
                      for l in d["limbs"])
        cells = tuple(LoadCellMap(**c) for c in d.get("cells", ()))
        servos = tuple(ServoRole(**{**s, "role": Role(s["role"]),
                                    "foot_velocity": tuple(s["foot_velocity"])})
                       for s in d["servos"])
        a = d.get("addresses", {})
        addresses = Addresses(a.get("actuators", {}), a.get("qpos", {}),
                              {k: tuple(v) for k, v in a.get("sensors", {}).items()},
                              a.get("forces", {}), a.get("imu", {}))
        return cls(d["robot"], tuple(d["forward"]), d["labelling"], limbs, servos, d["mass"],
                   d["weight"], addresses, cells)


def _maps_onto(points: np.ndarray, image: np.ndarray) -> bool:
    """Whether ``image`` (n, 2) is ``points`` (n, 2) again, in some order, foot by foot."""
    distance = np.linalg.norm(image[:, None, :] - points[None, :, :], axis=2)
    nearest = np.argmin(distance, axis=1)
    return (len(set(nearest.tolist())) == len(points)
            and bool(np.all(distance[np.arange(len(points)), nearest] < SYMMETRY_TOLERANCE)))


def feet_symmetry(plan: np.ndarray) -> str | None:
    """"radial" or "sides" for feet at ``plan`` (n, 2: forward, left from the body's centre)
    with the symmetry of the module's docstring, None for neither."""
    n = len(plan)
    if n >= 3:
        c, s = math.cos(2 * math.pi / n), math.sin(2 * math.pi / n)
        if _maps_onto(plan, plan @ np.array([[c, s], [-s, c]])):
            return "radial"
    if n and np.all(np.abs(plan[:, 1]) > SIDE_TOLERANCE) and _maps_onto(plan, plan * [1.0, -1.0]):
        return "sides"
    return None


def _labels(robot: Robot, feet: list[str]) -> tuple[str, dict, dict]:
    f = robot.forward()
    left = np.cross(UP, f)
    origin = robot.links[0].world[:3, 3]
    pos = {foot: robot.lowest_point(foot) - origin for foot in feet}
    fwd = {k: float(p @ f) for k, p in pos.items()}
    lat = {k: float(p @ left) for k, p in pos.items()}
    angle = {k: math.atan2(lat[k], fwd[k]) for k in feet}
    ccw_key = {k: (a if a < math.pi - 1e-9 else -math.pi) for k, a in angle.items()}
    ccw = {k: i + 1 for i, k in enumerate(sorted(feet, key=lambda k: (ccw_key[k], k)))}
    lefts = [k for k in feet if lat[k] > SIDE_TOLERANCE]
    rights = [k for k in feet if lat[k] < -SIDE_TOLERANCE]
    symmetry = feet_symmetry(np.array([[fwd[k], lat[k]] for k in feet]).reshape(-1, 2))
    if symmetry == "sides" or (symmetry is None and feet and len(lefts) == len(rights)
                               and len(lefts) + len(rights) == len(feet)):
        labels = {}
        for side, group in (("L", lefts), ("R", rights)):
            for i, k in enumerate(sorted(group, key=lambda k: (-fwd[k], k))):
                labels[k] = f"{side}{i + 1}"
        return "sides", labels, ccw
    if not feet:  # nothing to label (derive_limb_map reports a design without feet)
        return "radial", {}, ccw
    first = min(feet, key=lambda k: (abs(angle[k]), -angle[k], k))  # nearest the forward axis
    order = sorted(feet, key=lambda k: ((angle[k] - angle[first]) % (2 * math.pi), k))
    return "radial", {k: f"P{i + 1}" for i, k in enumerate(order)}, ccw


def derive_limb_map(robot: Robot) -> tuple[LimbMap, list[Problem]]:
    """The limb/sensor map of ``robot`` and the problems found while deriving it."""
    problems: list[Problem] = []
    f = robot.forward()
    left = np.cross(UP, f)
    locations = {p.name: p.location for p in robot.design.parts}
    overrides = {o.servo: o for o in robot.design.overrides}
    feet = list(robot.feet)
    if not feet:
        problems.append(Problem("no-feet", "the design has no foot: nothing to walk on",
                                robot.design.location))
    labelling, labels, ccw = _labels(robot, feet)
    owners: dict[str, list[str]] = {}
    carried: dict[str, list[str]] = {}  # load cell -> the feet whose paths it is on
    limb_of: dict[str, str] = {}
    raw_limbs = []
    for foot in feet:
        path = robot.link_path(robot.bodies_of(foot)[0].link)
        servos = [j.name for j in path if j.revolute]
        for s in servos:
            owners.setdefault(s, []).append(foot)
        cells = [j.part for j in path if not j.revolute]
        if not cells:
            problems.append(Problem("foot-without-load-cell", f"foot '{foot}' has no load cell "
                                    "between it and the body: its limb gets no force feedback",
                                    locations[foot], subject=foot, severity=Severity.WARNING))
        raw_limbs.append((foot, servos, cells[-1] if cells else None))
        for c in cells:
            carried.setdefault(c, []).append(foot)
    for s in robot.servos:
        if s not in owners:
            problems.append(Problem("limb-without-foot", f"servo '{s}' leads to no foot: every "
                                    "limb needs a foot at its end", locations[s], subject=s))
    roles: dict[str, ServoRole] = {}
    limbs = []
    for foot, servos, cell in raw_limbs:
        label = labels[foot]
        contact = robot.lowest_point(foot)
        own = [s for s in servos if len(owners[s]) == 1]
        velocity = {}
        for s in servos:
            point, axis = robot.joint_world(robot.joint(s))
            v = np.cross(axis, contact - point)
            velocity[s] = (float(v @ UP), float(v @ f), float(v @ left))
        lift, swing = _dominant(own, velocity, 0), _dominant(own, velocity, 1)
        if swing is None:
            share = {s: abs(velocity[s][1]) / max(float(np.linalg.norm(velocity[s])), 1e-12)
                     for s in own if s != lift}
            swing = max((s for s in share if share[s] >= SWING_MIN_SHARE),
                        key=lambda s: share[s], default=None)
        for s in servos:
            if len(owners[s]) > 1:
                continue
            role = Role.LIFT if s == lift else Role.SWING if s == swing else Role.OTHER
            component = {Role.LIFT: 0, Role.SWING: 1}.get(role, int(np.argmax(np.abs(velocity[s]))))
            sign = 1 if velocity[s][component] >= 0 else -1
            o = overrides.get(s)
            if o is not None:
                role = o.role or role
                sign = o.sign or sign
            roles[s] = ServoRole(s, label, role, sign, o is not None, velocity[s])
            limb_of[s] = label
        lift = next((s for s in servos if s in roles and roles[s].role is Role.LIFT), None)
        swing = next((s for s in servos if s in roles and roles[s].role is Role.SWING), None)
        for role, chosen in ((Role.LIFT, lift), (Role.SWING, swing)):
            n = sum(1 for s in servos if s in roles and roles[s].role is role)
            if n > 1:
                problems.append(Problem("duplicate-role", f"limb {label} has {n} {role.value} servos "
                                        "after the design's overrides; it needs exactly one",
                                        locations[foot], subject=label))
            elif chosen is None and servos:
                problems.append(Problem(f"no-{role.value}", f"limb {label} (foot '{foot}') has no "
                                        f"{role.value} servo: none of its servos moves the foot "
                                        f"mostly {'vertically' if role is Role.LIFT else 'forward'}"
                                        " at the neutral pose", locations[foot], subject=label,
                                        severity=Severity.WARNING))
            elif chosen is not None and not (chosen in overrides and overrides[chosen].role):
                ambiguous = _ambiguous_role(chosen, role, label, velocity[chosen], locations[chosen])
                if ambiguous is not None:
                    problems.append(ambiguous)
        load = None if cell is None else _cell_map(robot, cell, label, contact)
        x, y, z = (float(c) for c in contact)
        limbs.append(Limb(label, ccw[foot], foot, (x, y, z), tuple(servos), lift, swing, load))
    for s in robot.servos:
        if s not in roles:  # it moves several feet (a spine) or none (an error above)
            o = overrides.get(s)
            roles[s] = ServoRole(s, None, Role.BODY, (o.sign if o else None) or 1, o is not None,
                                 (0.0, 0.0, 0.0))
            if o is not None and o.role not in (None, Role.BODY):
                problems.append(Problem("body-servo-role", f"servo '{s}' moves {len(owners.get(s, []))} "
                                        f"feet, so it belongs to no limb and is a body servo: it cannot "
                                        f"be a {o.role.value} servo", o.location, subject=s,
                                        valid=(Role.BODY.value,)))
    for s, o in overrides.items():
        if o.role is Role.BODY and s in limb_of:
            problems.append(Problem("body-servo-role", f"servo '{s}' is in limb {limb_of[s]}: the "
                                    "body role is for servos of no limb (a spine's); a limb's servo "
                                    "lifts, swings or does neither", o.location, subject=s,
                                    valid=(Role.LIFT.value, Role.SWING.value, Role.OTHER.value)))
    mass = robot.total_mass
    fx, fy, fz = (float(c) for c in f)
    own_maps = {l.load_cell.part: l.load_cell for l in limbs if l.load_cell is not None}
    all_cells = tuple(own_maps.get(c) or (
        _cell_map(robot, c, labels[carried[c][0]], robot.lowest_point(carried[c][0]))
        if len(carried.get(c, ())) == 1 else _cell_map(robot, c, None, None)) for c in robot.load_cells)
    limb_map = LimbMap(robot.design.name, (fx, fy, fz), labelling,
                       tuple(sorted(limbs, key=lambda l: l.ccw_index)),
                       tuple(roles[s] for s in robot.servos), mass, mass * GRAVITY, cells=all_cells)
    return limb_map, problems


def _cell_map(robot: Robot, cell: str, limb: str | None, contact: np.ndarray | None) -> LoadCellMap:
    """Load cell ``cell``'s map: its up axis at the neutral pose, the mass below it, its
    ``limb`` and its distance to that limb's foot ``contact`` (0 without one)."""
    sensing = robot.sensing_link(cell)
    site = robot.link(sensing).world
    up = site[:3, :3].T @ UP
    up_axis = int(np.argmax(np.abs(up)))
    below = robot.subtree(sensing)
    mass_below = sum(float(b.body.mass.value) for b in robot.bodies + robot.connectors if b.link in below)
    to_foot = 0.0 if contact is None else float(np.linalg.norm(site[:3, 3] - contact))
    return LoadCellMap(cell, up_axis, 1 if up[up_axis] > 0 else -1, mass_below, limb, to_foot)


def _ambiguous_role(servo: str, role: Role, label: str, velocity, location) -> Problem | None:
    """A warning when ``servo``, derived as its limb's ``role`` servo, moves the foot (``velocity``:
    vertical, forward, lateral, m/rad) less than AMBIGUOUS_RATIO times as much that way as in
    another; else None."""
    up, forward, lateral = (abs(float(x)) * 1000 for x in velocity)
    parts = {"vertically": up, "forward": forward, "sideways": lateral}
    own = "vertically" if role is Role.LIFT else "forward"
    other = max((k for k in parts if k != own), key=lambda k: parts[k])
    if parts[own] >= AMBIGUOUS_RATIO * parts[other]:
        return None
    how = f"mostly {other}" if parts[other] > parts[own] else f"almost as much {other} as {own}"
    square_to = "level" if role is Role.LIFT else "square to the forward axis"
    return Problem("ambiguous-role", f"servo '{servo}' is limb {label}'s {role.value} servo, but at "
                   f"the neutral pose it moves the foot {forward:.0f} mm/rad forward, {lateral:.0f} "
                   f"sideways and {up:.0f} up: {how}, so its role is ambiguous; a servo moves its foot "
                   f"square to its axis and to the line from the axis to the foot, so make both "
                   f"{square_to}, or confirm the role with servos: {{{servo}: {{role: {role.value}}}}}",
                   location, subject=servo, severity=Severity.WARNING)


def _dominant(servos: list[str], velocity: dict, component: int) -> str | None:
    """The servo that moves the foot most along ``component`` (0 up, 1 forward) of those that
    move it mostly that way, or None."""
    mostly = [s for s in servos
              if np.argmax(np.abs(velocity[s])) == component and abs(velocity[s][component]) > 1e-6]
    return max(mostly, key=lambda s: abs(velocity[s][component]), default=None)


def with_addresses(limb_map: LimbMap, addresses: Addresses) -> LimbMap:
    """``limb_map`` with the model's ``addresses`` (filled in by the compiler)."""
    return replace(limb_map, addresses=addresses)
