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


@dataclass(frozen=True)
class _FootPath:
    """A foot and what lies between it and the body: the servos (body first) and the load cell
    nearest the foot (None without one)."""

    foot: str
    servos: tuple[str, ...]
    cell: str | None


def _foot_paths(robot: Robot, locations: dict) -> tuple[list[_FootPath], dict[str, list[str]],
                                                        dict[str, list[str]], list[Problem]]:
    """Each foot's path to the body; the feet each servo moves and each load cell carries; a
    warning for a foot without a load cell and an error for a servo that moves no foot."""
    problems = []
    owners: dict[str, list[str]] = {}
    carried: dict[str, list[str]] = {}  # load cell -> the feet whose paths it is on
    paths = []
    for foot in robot.feet:
        path = robot.link_path(robot.bodies_of(foot)[0].link)
        servos = [j.name for j in path if j.revolute]
        for s in servos:
            owners.setdefault(s, []).append(foot)
        cells = [j.part for j in path if not j.revolute]
        if not cells:
            problems.append(Problem("foot-without-load-cell", f"foot '{foot}' has no load cell "
                                    "between it and the body: its limb gets no force feedback",
                                    locations[foot], subject=foot, severity=Severity.WARNING))
        paths.append(_FootPath(foot, tuple(servos), cells[-1] if cells else None))
        for c in cells:
            carried.setdefault(c, []).append(foot)
    for s in robot.servos:
        if s not in owners:
            problems.append(Problem("limb-without-foot", f"servo '{s}' leads to no foot: every "
                                    "limb needs a foot at its end", locations[s], subject=s))
    return paths, owners, carried, problems


def _foot_velocities(robot: Robot, servos, contact: np.ndarray, f: np.ndarray,
                     left: np.ndarray) -> dict[str, tuple[float, float, float]]:
    """Each servo's column of the foot Jacobian, v_j = a_j x (p_foot - p_j), as its vertical,
    forward and lateral parts (m/rad)."""
    velocity = {}
    for s in servos:
        point, axis = robot.joint_world(robot.joint(s))
        v = np.cross(axis, contact - point)
        velocity[s] = (float(v @ UP), float(v @ f), float(v @ left))
    return velocity


def _derived_lift_swing(own: list[str], velocity: dict) -> tuple[str | None, str | None]:
    """The lift and swing servos the geometry chooses among a limb's ``own`` servos: each the one
    that moves the foot most that way of those that move it mostly that way; failing a swing
    servo, the other with the largest forward share, if at least :data:`SWING_MIN_SHARE`."""
    lift, swing = _dominant(own, velocity, 0), _dominant(own, velocity, 1)
    if swing is None:
        share = {s: abs(velocity[s][1]) / max(float(np.linalg.norm(velocity[s])), 1e-12)
                 for s in own if s != lift}
        swing = max((s for s in share if share[s] >= SWING_MIN_SHARE),
                    key=lambda s: share[s], default=None)
    return lift, swing


def _own_servo_roles(own: list[str], velocity: dict, label: str,
                     overrides: dict) -> dict[str, ServoRole]:
    """The role and sign of each of limb ``label``'s ``own`` servos: derived from the foot's
    motion, then as the design's overrides set them."""
    lift, swing = _derived_lift_swing(own, velocity)
    roles = {}
    for s in own:
        role = Role.LIFT if s == lift else Role.SWING if s == swing else Role.OTHER
        component = {Role.LIFT: 0, Role.SWING: 1}.get(role, int(np.argmax(np.abs(velocity[s]))))
        sign = 1 if velocity[s][component] >= 0 else -1
        o = overrides.get(s)
        if o is not None:
            role = o.role or role
            sign = o.sign or sign
        roles[s] = ServoRole(s, label, role, sign, o is not None, velocity[s])
    return roles


def _limb_role_problems(path: _FootPath, label: str, roles: dict[str, ServoRole],
                        chosen_by_role: dict, velocity: dict, overrides: dict,
                        locations: dict) -> list[Problem]:
    """For the lift and then the swing role of limb ``label``: an error if several servos have
    it, a warning if none does, or if the one that does has it ambiguously (and no override
    confirms it)."""
    problems = []
    for role, chosen in chosen_by_role.items():
        n = sum(1 for s in path.servos if s in roles and roles[s].role is role)
        if n > 1:
            problems.append(Problem("duplicate-role", f"limb {label} has {n} {role.value} servos "
                                    "after the design's overrides; it needs exactly one",
                                    locations[path.foot], subject=label))
        elif chosen is None and path.servos:
            problems.append(Problem(f"no-{role.value}", f"limb {label} (foot '{path.foot}') has no "
                                    f"{role.value} servo: none of its servos moves the foot "
                                    f"mostly {'vertically' if role is Role.LIFT else 'forward'}"
                                    " at the neutral pose", locations[path.foot], subject=label,
                                    severity=Severity.WARNING))
        elif chosen is not None and not (chosen in overrides and overrides[chosen].role):
            ambiguous = _ambiguous_role(chosen, role, label, velocity[chosen], locations[chosen])
            if ambiguous is not None:
                problems.append(ambiguous)
    return problems


def _limb(robot: Robot, path: _FootPath, label: str, ccw_index: int, owners: dict,
          overrides: dict, locations: dict) -> tuple[Limb, dict[str, ServoRole], list[Problem]]:
    """The limb of ``path``'s foot, the roles of its own servos (those that move no other foot)
    and the problems of its lift and swing roles."""
    f = robot.forward()
    left = np.cross(UP, f)
    contact = robot.lowest_point(path.foot)
    own = [s for s in path.servos if len(owners[s]) == 1]
    velocity = _foot_velocities(robot, path.servos, contact, f, left)
    roles = _own_servo_roles(own, velocity, label, overrides)
    lift = next((s for s in path.servos if s in roles and roles[s].role is Role.LIFT), None)
    swing = next((s for s in path.servos if s in roles and roles[s].role is Role.SWING), None)
    problems = _limb_role_problems(path, label, roles, {Role.LIFT: lift, Role.SWING: swing},
                                   velocity, overrides, locations)
    load = None if path.cell is None else _cell_map(robot, path.cell, label, contact)
    x, y, z = (float(c) for c in contact)
    return (Limb(label, ccw_index, path.foot, (x, y, z), path.servos, lift, swing, load), roles,
            problems)


def _body_servo_roles(robot: Robot, roles: dict[str, ServoRole], owners: dict,
                      overrides: dict) -> tuple[dict[str, ServoRole], list[Problem]]:
    """The body role of each servo of no limb (it moves several feet, a spine's, or none), its
    sign as overridden; an error where an override gives one another role."""
    body: dict[str, ServoRole] = {}
    problems = []
    for s in robot.servos:
        if s not in roles:  # it moves several feet (a spine) or none (an error above)
            o = overrides.get(s)
            body[s] = ServoRole(s, None, Role.BODY, (o.sign if o else None) or 1, o is not None,
                                (0.0, 0.0, 0.0))
            if o is not None and o.role not in (None, Role.BODY):
                problems.append(Problem("body-servo-role", f"servo '{s}' moves {len(owners.get(s, []))} "
                                        f"feet, so it belongs to no limb and is a body servo: it cannot "
                                        f"be a {o.role.value} servo", o.location, subject=s,
                                        valid=(Role.BODY.value,)))
    return body, problems


def _limb_servos_made_body(overrides: dict, limb_of: dict[str, str]) -> list[Problem]:
    """An error for each override that gives a limb's servo the body role."""
    return [Problem("body-servo-role", f"servo '{s}' is in limb {limb_of[s]}: the "
                    "body role is for servos of no limb (a spine's); a limb's servo "
                    "lifts, swings or does neither", o.location, subject=s,
                    valid=(Role.LIFT.value, Role.SWING.value, Role.OTHER.value))
            for s, o in overrides.items() if o.role is Role.BODY and s in limb_of]


def _cell_maps(robot: Robot, limbs: list[Limb], labels: dict,
               carried: dict[str, list[str]]) -> tuple[LoadCellMap, ...]:
    """Every load cell's map, in the robot's order: a limb's own cell as its limb has it, a
    cell that carries one foot on that foot's limb, any other on none."""
    own_maps = {l.load_cell.part: l.load_cell for l in limbs if l.load_cell is not None}
    return tuple(own_maps.get(c) or (
        _cell_map(robot, c, labels[carried[c][0]], robot.lowest_point(carried[c][0]))
        if len(carried.get(c, ())) == 1 else _cell_map(robot, c, None, None)) for c in robot.load_cells)


def derive_limb_map(robot: Robot) -> tuple[LimbMap, list[Problem]]:
    """The limb/sensor map of ``robot`` and the problems found while deriving it."""
    problems: list[Problem] = []
    locations = {p.name: p.location for p in robot.design.parts}
    overrides = {o.servo: o for o in robot.design.overrides}
    feet = list(robot.feet)
    if not feet:
        problems.append(Problem("no-feet", "the design has no foot: nothing to walk on",
                                robot.design.location))
    labelling, labels, ccw = _labels(robot, feet)
    paths, owners, carried, found = _foot_paths(robot, locations)
    problems += found
    roles: dict[str, ServoRole] = {}
    limb_of: dict[str, str] = {}
    limbs = []
    for path in paths:
        limb, own_roles, found = _limb(robot, path, labels[path.foot], ccw[path.foot], owners,
                                       overrides, locations)
        roles.update(own_roles)
        limb_of.update((s, limb.label) for s in own_roles)
        problems += found
        limbs.append(limb)
    body_roles, found = _body_servo_roles(robot, roles, owners, overrides)
    roles.update(body_roles)
    problems += found + _limb_servos_made_body(overrides, limb_of)
    mass = robot.total_mass
    fx, fy, fz = (float(c) for c in robot.forward())
    limb_map = LimbMap(robot.design.name, (fx, fy, fz), labelling,
                       tuple(sorted(limbs, key=lambda l: l.ccw_index)),
                       tuple(roles[s] for s in robot.servos), mass, mass * GRAVITY,
                       cells=_cell_maps(robot, limbs, labels, carried))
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
