"""Static stability at the neutral pose: can the robot stand, and lift each foot, without tipping?

A robot at rest stands when the ground projection ``c`` of its centre of mass lies inside the
support polygon, the convex hull ``H`` of the contact points of its feet on the floor. The
**static stability margin** is the signed distance from ``c`` to the boundary of ``H``:

    s = +min_e d(c, e)    if c is inside H (d to the nearest edge e)
    s = -d(c, H)          if c is outside (the distance to the nearest point of H)

in metres, positive inside. Fewer than three feet, or feet on one line, span no area: then ``s``
is minus the distance to the segment (or point) they span, never positive (zero when ``c`` lies
on it exactly: balanced on a knife's edge, which any disturbance tips). With no foot at all it is
``-inf``.

Lifting a limb takes its foot out of the polygon; the margin of the remaining feet says whether
the robot can lift that foot without tipping. Each margin gets one of three verdicts
(:func:`verdict`): **stable** above ``EDGE``, **tips** below ``-EDGE``, and **on the edge** in
between: the centre of mass on the line between two feet, as a symmetric quadruped's is when it
lifts one foot; it balances there, and any push or motion of its legs tips it one way or the
other. A robot *can step* unless lifting each of its limbs tips it. The analysis is static and at the
neutral pose: the limbs do not move, the lifted foot is taken just off the floor, and nothing
accelerates. A dynamic gait (a trot, which lifts two diagonal feet at once) can walk with
negative static margins; a robot none of whose feet can be lifted statically (a tripod) cannot
take the one-foot-at-a-time steps that twitch learning and the Tegotae controller begin from.

The geometry (:func:`support_hull`, :func:`support_margin`) takes plain arrays; :func:`analyse`
gets them from an assembled :class:`~modkit.assembly.robot.Robot` and its limb map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from modkit.assembly.limbs import UP, LimbMap, feet_symmetry
from modkit.assembly.robot import FOOT_GAP, Robot
from modkit.errors import Problem, Severity, SourceLocation

COLLINEAR = 1e-12  # m^2: twice the area of a triangle of feet below which its corner is on a line
# m: a margin this near zero is on the edge. The masses are estimates (10 % more in one of the
# quadruped's limbs moves its centre of mass 3 mm), and a step moves it too (a swing of 0.3 rad,
# 1.5 mm): within this, which way the robot leans is not the model's to say. FOOT_GAP's 2 mm.
EDGE = FOOT_GAP


class Verdict(str, Enum):
    """What a static margin says (the module docstring): stable, on the edge, or tips over."""

    STABLE = "stable"
    ON_THE_EDGE = "on the edge"
    TIPS = "tips"


def verdict(margin: float) -> Verdict:
    """The :class:`Verdict` of a static ``margin`` in m: stable above ``EDGE``, tips below ``-EDGE``."""
    if margin > EDGE:
        return Verdict.STABLE
    return Verdict.TIPS if margin < -EDGE else Verdict.ON_THE_EDGE


@dataclass(frozen=True)
class LiftedLimb:
    """The static margin (m) of the robot with limb ``label``'s foot lifted, the others down."""

    label: str
    foot: str
    margin: float

    @property
    def verdict(self) -> Verdict:
        """Whether lifting this foot leaves the robot stable, on the edge, or tips it (:func:`verdict`)."""
        return verdict(self.margin)


@dataclass(frozen=True)
class FloatingFoot:
    """A foot that does not touch the floor at the neutral pose: ``height`` m above the lowest."""

    label: str
    foot: str
    height: float


@dataclass(frozen=True)
class StabilityReport:
    """What a design's neutral pose says about standing and stepping (see the module docstring):
    the ground projection of the centre of mass (world x, y in m), the margin with every foot
    down and with each limb lifted in turn (R1..Rk, L1..Lk or P1..Pn), the feet off the floor,
    the servos of no limb, how its limbs are labelled (:attr:`LimbMap.labelling`: ``sides`` or
    ``radial``) and the symmetry its feet have (``sides``: mirror, ``radial``: rotational, None:
    neither; the limb map's rule)."""

    robot: str
    com: tuple[float, float]
    neutral_margin: float
    lifted: tuple[LiftedLimb, ...]
    floating_feet: tuple[FloatingFoot, ...]
    limbless_servos: tuple[str, ...]
    labelling: str
    symmetry: str | None

    @property
    def liftable(self) -> tuple[str, ...]:
        """The labels of the limbs whose foot can be lifted with a margin to spare (``stable``)."""
        return tuple(l.label for l in self.lifted if l.verdict is Verdict.STABLE)

    @property
    def on_the_edge(self) -> tuple[str, ...]:
        """The labels of the limbs whose lifting leaves the centre of mass on an edge."""
        return tuple(l.label for l in self.lifted if l.verdict is Verdict.ON_THE_EDGE)

    @property
    def stands(self) -> bool:
        """Whether the robot does not tip over with every foot down."""
        return verdict(self.neutral_margin) is not Verdict.TIPS

    @property
    def can_step(self) -> bool:
        """Whether one foot at least can be lifted without tipping (stable or on the edge)."""
        return any(l.verdict is not Verdict.TIPS for l in self.lifted)

    def margins_text(self) -> str:
        """Each lifted margin in mm, ``R1: +12 mm, R2: -5 mm (tips), ...``."""
        said = lambda l: "" if l.verdict is Verdict.STABLE else f" ({l.verdict.value})"
        return ", ".join(f"{l.label}: {millimetres(l.margin)}{said(l)}" for l in self.lifted)

    def to_dict(self) -> dict:
        """The report as JSON-ready data, lengths in mm (``None`` for a margin of no support)."""
        mm = lambda x: round(x * 1000, 1) if math.isfinite(x) else None
        return {"com_mm": [mm(x) for x in self.com], "neutral_margin_mm": mm(self.neutral_margin),
                "lifted_margin_mm": {l.label: mm(l.margin) for l in self.lifted},
                "liftable": list(self.liftable), "on_the_edge": list(self.on_the_edge),
                "can_step": self.can_step,
                "floating_feet_mm": {f.label: mm(f.height) for f in self.floating_feet},
                "limbless_servos": list(self.limbless_servos), "labelling": self.labelling,
                "symmetry": self.symmetry}


def millimetres(margin: float) -> str:
    """A margin in m as signed whole millimetres (``+62 mm``, ``0 mm``), ``no support`` for ``-inf``."""
    if not math.isfinite(margin):
        return "no support"
    mm = round(margin * 1000)
    return f"{mm:+d} mm" if mm else "0 mm"


def support_hull(feet) -> np.ndarray:
    """The convex hull of the points ``feet`` (n, 2), counter-clockwise, without repeated or
    collinear vertices (Andrew's monotone chain): (k, 2) with k = 0 for no feet, 1 for feet at
    one point, 2 for feet on one line (its two ends), otherwise k >= 3 corners of a polygon."""
    points = np.unique(np.asarray(feet, dtype=float).reshape(-1, 2), axis=0)  # sorted by x, then y
    if len(points) < 3:
        return points

    def half(ordered) -> list:
        chain: list = []
        for p in ordered:
            while len(chain) >= 2 and _cross(chain[-1] - chain[-2], p - chain[-2]) <= COLLINEAR:
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(points), half(points[::-1])
    hull = np.array(lower[:-1] + upper[:-1])
    return hull if len(hull) >= 3 else np.array([points[0], points[-1]])


def support_margin(feet, com) -> float:
    """The static stability margin (m) of a centre of mass projected to ``com`` (2,) over feet on
    the floor at ``feet`` (n, 2): the signed distance to the nearest edge of their convex hull,
    positive inside; minus the distance to the hull when outside, or when the hull has no area
    (fewer than three feet, or all on one line); ``-inf`` for no feet (the module docstring)."""
    hull = support_hull(feet)
    c = np.asarray(com, dtype=float).reshape(2)
    if len(hull) == 0:
        return -math.inf
    if len(hull) == 1:
        return -float(np.linalg.norm(c - hull[0]))
    if len(hull) == 2:
        return -_segment_distance(c, hull[0], hull[1])
    edges = list(zip(hull, np.roll(hull, -1, axis=0)))
    distance = min(_segment_distance(c, a, b) for a, b in edges)
    inside = all(_cross(b - a, c - a) > 0.0 for a, b in edges)  # left of every ccw edge
    return distance if inside else -distance


def _cross(u, v) -> float:
    """The z part of the cross product of two plane vectors."""
    return float(u[0] * v[1] - u[1] * v[0])


def _segment_distance(p, a, b) -> float:
    """Distance from point ``p`` to the segment from ``a`` to ``b`` (all (2,))."""
    ab = b - a
    t = float(np.clip((p - a) @ ab / max(float(ab @ ab), 1e-24), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def centre_of_mass(robot: Robot) -> np.ndarray:
    """World centre of mass (3,) of ``robot`` at its neutral pose: every part body's and
    connector's mass at its own centre of mass (the mass properties the MJCF writer's link
    inertials sum, :func:`modkit.assembly.inertia.link_inertial`)."""
    total, moment = 0.0, np.zeros(3)
    for b in robot.bodies + robot.connectors:
        mp = b.body.mass_properties
        total += mp.mass
        moment += mp.mass * (b.world[:3, :3] @ np.asarray(mp.com) + b.world[:3, 3])
    return moment / total


def analyse(robot: Robot, limb_map: LimbMap) -> StabilityReport:
    """The :class:`StabilityReport` of ``robot`` at its neutral pose; ``limb_map`` is its derived
    limb map (:func:`modkit.assembly.limbs.derive_limb_map`), whose limbs name the feet. A foot
    more than ``FOOT_GAP`` above the lowest carries no weight: it is in no support polygon."""
    com = centre_of_mass(robot)[:2]
    limbs = limb_map.limbs
    ground = min((l.foot_position[2] for l in limbs), default=0.0)
    height = {l.label: l.foot_position[2] - ground for l in limbs}
    down = [l for l in limbs if height[l.label] <= FOOT_GAP]
    plan = lambda chosen: np.array([l.foot_position[:2] for l in chosen]).reshape(-1, 2)
    lifted = tuple(LiftedLimb(l.label, l.foot,
                              support_margin(plan([d for d in down if d.label != l.label]), com))
                   for l in sorted(limbs, key=_reading_order))
    floating = tuple(FloatingFoot(l.label, l.foot, height[l.label]) for l in limbs
                     if height[l.label] > FOOT_GAP)
    limbless = tuple(s.name for s in limb_map.servos if s.limb is None)
    f = np.asarray(limb_map.forward)
    left = np.cross(UP, f)
    origin = robot.links[0].world[:3, 3]
    around = np.array([[(np.asarray(l.foot_position) - origin) @ f,
                        (np.asarray(l.foot_position) - origin) @ left] for l in limbs]).reshape(-1, 2)
    x, y = (float(v) for v in com)
    return StabilityReport(limb_map.robot, (x, y), support_margin(plan(down), com), lifted,
                           floating, limbless, limb_map.labelling, feet_symmetry(around))


def _reading_order(limb) -> tuple:
    """R1, R2, .., L1, L2, .. or P1, P2, ..: the order in which people read the labels."""
    side, number = limb.label[:1], limb.label[1:]
    return ({"R": 0, "L": 1}.get(side, 2), int(number) if number.isdigit() else 0, limb.label)


def stability_problem(report: StabilityReport, location: SourceLocation | None,
                      severity: Severity = Severity.WARNING) -> Problem | None:
    """The problem, at the design's ``location``, of a robot that cannot step: ``tips-at-rest``
    when it tips over with every foot down (then no foot can be lifted either), ``cannot-step``
    when lifting any one foot tips it; None for a robot that can step. As an error (``severity``)
    it is why ``modkit run`` and ``walk`` refuse the design."""
    if not report.lifted or report.can_step:
        return None
    margins = f"static margins with each limb lifted: {report.margins_text()}"
    if not report.stands:
        code, what = "tips-at-rest", (f"{report.robot} tips over standing still: its centre of mass "
                                      "is outside the support polygon of its feet at the neutral "
                                      f"pose (static margin {millimetres(report.neutral_margin)}; "
                                      f"{margins})")
    else:
        code, what = "cannot-step", (f"{report.robot} cannot step: lifting any one foot tips it "
                                     f"over ({margins})")
    why = ("; twitch learning and the Tegotae controller start from lifting one foot while the others "
           "stand, so add a limb or move the feet until three or more stay around the centre of mass")
    if severity is Severity.ERROR:
        why += " (`modkit walk --fixed GAIT` walks a hard-coded gait anyway); nothing was learned or written"
    else:
        why += "; `modkit run` and `walk` refuse it, but for a hard-coded gait (`walk --fixed`)"
    return Problem(code, what + why, location, subject=report.robot, severity=severity)


def stability_lines(report: StabilityReport) -> list[str]:
    """What ``modkit show`` prints of the report: the margins with every foot down and with each
    limb lifted, the limbs that can be lifted, the labels' symmetry, and the feet off the floor and
    the servos of no limb when there are any."""
    n = len(report.lifted)
    liftable = ", ".join(report.liftable) or "none"
    can = f"  can lift without tipping: {liftable} ({len(report.liftable)} of {n})"
    if report.on_the_edge:
        can += (f"; on the edge (the centre of mass on the line between two feet): "
                f"{', '.join(report.on_the_edge)}")
    elif not report.can_step:
        can += ": it cannot step"
    lines = ["stability (centre of mass inside the feet's support polygon, mm to its nearest edge):",
             f"  all feet down: {millimetres(report.neutral_margin)}"
             + ("" if report.stands else f" ({Verdict.TIPS.value})"),
             f"  lifted {report.margins_text()}", can]
    symmetry = {"sides": "mirror-symmetric about the forward axis",
                "radial": f"rotational symmetry: a turn by {360 / max(n, 1):g} degrees maps the feet "
                          "onto each other",
                None: "the feet have neither mirror nor rotational symmetry"}[report.symmetry]
    how = ("by sides, R1..Rk and L1..Lk front to back" if report.labelling == "sides" else
           "radial, P1..Pn counter-clockwise from the front")
    lines.append(f"labels: {how} ({symmetry})")
    if report.floating_feet:
        lines.append("feet off the floor at the neutral pose: " + ", ".join(
            f"{f.label} ({f.foot}) {f.height * 1000:.1f} mm up" for f in report.floating_feet))
    if report.limbless_servos:
        lines.append("servos of no limb (body servos, driven from the limbs' phases while walking; "
                     f"--hold-body holds them at 0): {', '.join(report.limbless_servos)}")
    return lines


def stability_problems(report: StabilityReport, location: SourceLocation | None) -> list[Problem]:
    """The warnings of the report (for ``modkit validate`` and ``show``): one, at the design's
    ``location``, when the robot cannot step (:func:`stability_problem`), else none."""
    problem = stability_problem(report, location)
    return [] if problem is None else [problem]
