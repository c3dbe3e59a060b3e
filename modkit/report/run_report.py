"""``report.md`` of a walk or run, read like a results section: the design's picture, where each
limb is, what emerged (the gait named, how quickly it locked, speed, straightness, duty factors)
or why the walk failed, what fell short and why, the figures, the learning (eq. (7) and what it
means, the two twitch directions, K of eq. (8)) and the parameters and versions; and the summary
table the command line prints. Everything here reads the walk's ``summary.json`` document, so the
report and the table say what the file holds."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from modkit import controller
from modkit.export.compiler import CompiledRobot
from modkit.io.outputs import OutputFolder
from modkit.io.schema import and_list
from modkit.report.tables import counted, markdown_table, span
from modkit.sim.learning import LearningResult


def _fmt(x, unit="", digits=1, scale=1.0):
    """A number of the summary table: ``x * scale`` with ``digits`` decimals and ``unit``;
    "not converged" for None, "straight (inf)" for an infinite radius."""
    if x is None:
        return "not converged"
    if isinstance(x, float) and math.isinf(x):
        return "straight (inf)"
    return f"{x * scale:.{digits}f}{unit}"


def _degrees(phi: float) -> int:
    """A phase (rad) as whole degrees in [0, 360), as the table shows it."""
    return round(math.degrees(phi)) % 360


def _phase_text(phases: dict) -> str:
    """Each limb's final phase minus the first limb's, in degrees: "R2 0, R1 180, ..."."""
    return ", ".join(f"{limb} {_degrees(p)}" for limb, p in phases.items())


def _gait_text(doc: dict) -> str:
    """The gait's name and notation: "trot (R1L2)(R2L1)", or "(R1)(R2L1L2) (no named gait)"; a
    gait named for the order its groups step in (wave, ring wave, star) says the order too:
    "star (P1)(P2)(P3)(P4)(P5), stepping P1, P3, P5, P2, P4"."""
    name = doc.get("gait_name")
    if not name:
        return f"{doc['gait']} (no named gait)"
    if name in ("wave", "ring wave", "star") and doc.get("groups") and doc.get("relative_phases"):
        order = controller.gait.stepping_order(doc["groups"], doc["relative_phases"])
        return f"{name} {doc['gait']}, stepping {', '.join(''.join(g) for g in order)}"
    return f"{name} {doc['gait']}"


def summary_rows(doc: dict) -> list[tuple[str, str]]:
    """The (label, value) rows of a complete walk's summary table: gait (named), phases (deg),
    convergence time (s), speed (cm/s), radius of curvature and distance (m), duty factors,
    coefficients, sigma, simulated and wall time."""
    return [
        ("gait", _gait_text(doc)),
        ("phases (deg)", _phase_text(doc["relative_phases"])),
        ("convergence time", _fmt(doc["convergence_time"], " s")),
        ("speed (forward)", _fmt(doc["speed"], " cm/s", 2, 100)),
        ("speed (sideways)", _fmt(doc.get("sideways_speed", 0.0), " cm/s", 2, 100)),
        ("crab angle", _crab_text(doc)),
        ("yaw rate", _fmt(doc.get("yaw_rate", 0.0), " deg/s", 1)),
        ("radius of curvature", _fmt(doc["radius_of_curvature"] if doc["radius_of_curvature"]
                                     is not None else math.inf, " m")),
        ("start to end", _fmt(doc["distance"], " m", 2)),
        *([("cost of transport", f"{doc['cost_of_transport']:.3g} (the servos' mechanical work over "
            "weight x distance)")] if doc.get("cost_of_transport") is not None else []),
        *_command_rows(doc),
        ("duty factors", ", ".join(f"{l} {100 * d:.0f} %" for l, d in doc["duty_factors"].items())),
        ("coefficients", doc["coefficients"]),
        ("sigma", f"{doc['sigma']:.3g}"),
        ("simulated / wall time", f"{doc['simulated_time']:.0f} s / {doc['wall_time']:.1f} s"),
    ]


def _crab_text(doc: dict) -> str:
    """A walk's crab angle (degrees) as the summary table says it: which side of the forward
    axis; none for a body that hardly moves (a turn in place), whose direction is noise."""
    angle, moved = doc.get("crab_angle", 0.0), math.hypot(doc["speed"], doc.get("sideways_speed", 0.0))
    if moved < SLOW_SPEED:
        return f"- (it hardly moved: {100 * moved:.2f} cm/s)"
    if abs(angle) < 0.05:
        return "0.0 deg (along the forward axis)"
    return f"{angle:+.1f} deg (to the {'left' if angle > 0 else 'right'} of the forward axis)"


def _command_rows(doc: dict) -> list[tuple[str, str]]:
    """The summary rows of a commanded direction (:meth:`Command.measures`), if there was one."""
    command = doc.get("command")
    if not command:
        return []
    if "waypoints" in command:
        done = [w for w in doc["waypoints"] if w["reached_at"] is not None]
        return [("waypoints reached", f"{len(done)} of {len(doc['waypoints'])}"
                 + (f", the last at {done[-1]['reached_at']:.0f} s" if done else "")),
                ("path length", _fmt(doc["path_length"], " m", 2)),
                ("end, from the start", _fmt(doc["end_from_start"], " m", 2))]
    rows = [("command", f"heading {command['heading']:g} deg" if command["heading"] is not None
             else f"turn {command['turn']} in place")]
    if "heading_error" in doc:
        rows += [("heading error", _fmt(doc["heading_error"], " deg", 1)),
                 ("speed along the command", _fmt(doc["speed_along_command"], " cm/s", 2, 100)),
                 ("drift across it", _fmt(doc["drift"], " cm/s", 2, 100))]
    return rows


def failure_text(doc: dict) -> str:
    """What happened to a failed walk, and when (the reason says when)."""
    return doc["failure"]["reason"]


# What the report calls good or short (estimates, stated in the report's words where used)
QUICK_CYCLES = 5.0  # converged within this many cycles of the drive: quickly
SLOW_CYCLES = 15.0  # beyond this: slowly
STRAIGHT_TURN = math.radians(10)  # heading turned less than this over the walk: straight
CURVED_TURN = math.radians(45)  # more than this: walks in a curve
BARELY_LIFTS = 0.95  # duty factor above which a foot hardly leaves the ground
MOSTLY_AIRBORNE = 0.25  # duty factor below which a foot hardly carries any load
SLOW_SPEED = 0.01  # m/s: slower than this hardly walks
CRAB = 5.0  # degrees: a walk this far off its forward axis is said, in the report, to crab
CRABS = 15.0  # degrees: and this far, it falls short (as a commanded walk's OFF_HEADING)
OFF_HEADING = 15.0  # degrees: a commanded walk further off its heading than this misses it (issue 13's bar)
SLOW_TURN = 5.0  # degrees/s: a commanded turn slower than this hardly turns
LINEAR_R = 0.9  # the two twitch directions' weights correlate at least this much: a linear response
DIFFERENT_R = 0.5  # below this they differ
NEAR_TIE = 1.05  # eq. (7) won by less than this factor: a near tie
WEAK_OWN = 0.1  # a limb's own entry of the normalised K below this: its own foot hardly feeds back
SLIP = 0.01  # m: feet that slid further than this while twitching


def _limb_places(compiled: CompiledRobot) -> dict[str, str]:
    """Each limb's place on the body in words, from its label or (radial designs) its foot."""
    from modkit.report.figures import foot_layout, locations

    labels = [l.label for l in compiled.limb_map.limbs]
    return locations(labels, foot_layout(compiled))


def _named(labels, places: dict[str, str]) -> str:
    """A group of limbs located: "R1 (front right) with L2 (rear left)"; "A, B and C together"."""
    named = [f"{l} ({places[l]})" if places.get(l) else l for l in labels]
    return " with ".join(named) if len(named) == 2 else and_list(named) + " together"


def _group_lags(doc: dict) -> list[float]:
    """The gaps (rad) between the gait's groups' mean phases, round the circle in phase order."""
    phases = doc["relative_phases"]
    means = sorted(float(controller.circular_mean(np.array([phases[l] for l in g]))) for g in doc["groups"])
    return [float(np.mod(b - a, 2 * math.pi)) for a, b in zip(means, means[1:] + [means[0] + 2 * math.pi])]


def _spacing_text(lags: list[float]) -> str:
    """How far apart in phase a gait's groups are (``lags``, rad, from :func:`_group_lags`): one
    figure when every gap rounds to it, else every gap in turn round the cycle."""
    degrees = [round(math.degrees(x)) for x in lags]
    if len(set(degrees)) == 1:
        return f"the groups {degrees[0]}° apart in phase"
    return (f"the groups {and_list([f'{d}°' for d in degrees])} apart in phase, one gap after the other "
            "round the cycle")


def _nearest_gait_text(doc: dict) -> str:
    """Which named gait the phases came near, if one is within a quarter cycle
    (``controller.gait.NEAR_NAMED_GAIT``), and what kept them from it."""
    tolerance = math.degrees(doc["settings"]["gait_tolerance"])
    phases = doc["relative_phases"]
    ring = doc.get("ring", False)
    names = list(dict.fromkeys(g.name for g in controller.named_gaits(list(phases), ring)))
    if not names:
        return "This body has no named gait to compare with."
    match = controller.closest_named_gait(phases, within=math.inf, ring=ring)
    if match is None:  # phases that are no numbers (NaN)
        return "Its phases match no named gait of this body."
    notation = "".join("(" + "".join(g) + ")" for g in match.groups)
    if match.error > controller.gait.NEAR_NAMED_GAIT:
        near = math.degrees(controller.gait.NEAR_NAMED_GAIT)
        off = (f"{match.furthest[0]} and {match.furthest[1]} would move together in it but ended "
               f"{math.degrees(match.apart):.0f}° apart" if match.furthest is not None
               and match.apart >= match.spacing_error else
               f"its groups' spacing is {math.degrees(match.spacing_error):.0f}° off")
        return (f"It is near no named gait of this body ({and_list(names)}; near: within {near:.0f}°, a "
                f"quarter cycle): the nearest, the {match.name} {notation}, is "
                f"{math.degrees(match.error):.0f}° off ({off}).")
    if match.furthest is not None and math.degrees(match.apart) > tolerance:
        a, b = match.furthest
        why = (f"{a} and {b} would move together in it, but ended {math.degrees(match.apart):.0f}° "
               f"apart (limbs within {tolerance:.0f}° of each other form a group)")
    elif math.degrees(match.spacing_error) > tolerance:
        degrees = math.degrees(match.spacing_error)
        why = (f"its groups would step in this order, each {360 / len(match.groups):.0f}° after the one "
               f"before, but are up to {degrees:.0f}° off" if match.in_turn else
               f"its groups would be evenly spaced round the cycle, but are up to {degrees:.0f}° off")
    else:
        why = (f"its phases are within {tolerance:.0f}° of it, but the limbs grouped otherwise, "
               f"{doc['gait']} (limbs within {tolerance:.0f}° of each other form a group)")
    return f"The closest is the {match.name}, {notation}: {why}."


def _results(doc: dict, compiled: CompiledRobot, places: dict[str, str]) -> tuple[list[str], list[str]]:
    """The results paragraph of a walk that walked, and what fell short of it (bullets)."""
    s = doc["settings"]
    cycle = 2 * math.pi / s["omega"]
    name = doc.get("gait_name")
    groups = [g for g in doc["groups"] if len(g) > 1]
    alone = [g[0] for g in doc["groups"] if len(g) == 1]
    robot = compiled.name
    short: list[str] = []
    if len(doc["groups"]) == 1:
        together = "all limbs move together"
    else:
        parts = [_named(g, places) for g in groups]
        if alone:
            parts.append(and_list([f"{l} ({places[l]})" if places.get(l) else l for l in alone])
                         + (" each move alone" if len(alone) > 1 else " moves alone"))
        together = "; ".join(parts)
        if name:
            together += ", " + _spacing_text(_group_lags(doc))
    if name:
        text = f"The {robot} walked a **{name}** gait, {doc['gait']}: {together}."
    else:
        text = f"The {robot} walked **no named gait**: {doc['gait']}, {together}."
        short.append("**No named gait.** " + _nearest_gait_text(doc))
    conv = doc["convergence_time"]
    if conv is None:
        text += (" The phases never locked: the limbs' phase differences were still changing in the "
                 f"last {s['convergence_hold_cycles']} cycles, so this gait is a snapshot of the end.")
        short.append(f"**No convergence.** The phase differences did not stay within "
                     f"{s['convergence_tolerance']:g} rad of their final values for "
                     f"{s['convergence_hold_cycles']} cycles before the end; a longer walk may settle.")
    else:
        n = conv / cycle
        pace = "quickly" if n <= QUICK_CYCLES else "slowly" if n > SLOW_CYCLES else "steadily"
        text += (f" The phases locked {pace}, after {conv:.1f} s ({n:.1f} cycles of the {cycle:.1f} s "
                 f"drive), and held to the end of the {doc['simulated_time']:.0f} s walk.")
        if n > SLOW_CYCLES:
            short.append(f"**Slow convergence.** {n:.0f} cycles before the phases locked (quick is "
                         f"within {QUICK_CYCLES:.0f}).")
    if doc.get("command"):
        said, missed = _command_text(doc)
        text += said
        short += missed
    else:
        text += _straight_text(doc, cycle, short)
    duty = doc["duty_factors"]
    low, high = min(duty.values()), max(duty.values())
    text += (f" Each foot was on the ground {span(100 * low, 100 * high, unit='%')} of the time (duty "
             "factors, in the tables)"
             + (", more than half, so more feet carry the robot than are in the air." if low > 0.5 else "."))
    for l, d in duty.items():
        if d >= BARELY_LIFTS:
            short.append(f"**{l} hardly lifts.** Its foot is loaded {100 * d:.0f} % of the time.")
        elif d <= MOSTLY_AIRBORNE:
            short.append(f"**{l} hardly carries load.** Its foot is loaded only {100 * d:.0f} % of the time.")
    return [text, ""], short


def _straight_text(doc: dict, cycle: float, short: list[str]) -> str:
    """The report's sentence on how fast and how straight a walk without a command went; what
    fell short of it goes into ``short``."""
    speed, crab = doc["speed"], doc.get("crab_angle", 0.0)
    direction = "forward" if speed >= 0 else "backward"
    # after "the phases locked ... and held": from then on; after "never locked": over what was measured
    when = ("From then on" if doc["convergence_time"] is not None else
            f"Over its last {doc['simulated_time'] - doc['measured_from']:.0f} s")
    text = (f" {when} it walked {abs(speed) * 100:.2f} cm/s {direction} "
            f"({abs(speed) * cycle * 100:.1f} cm a cycle)")
    if abs(crab) >= CRAB:
        text += (f", {abs(crab):.0f} degrees to the {'left' if crab > 0 else 'right'} of its "
                 f"forward axis ({abs(doc.get('sideways_speed', 0.0)) * 100:.2f} cm/s sideways),")
        if abs(crab) >= CRABS:
            short.append(f"**Crabs.** It walks {abs(crab):.0f} degrees to the "
                         f"{'left' if crab > 0 else 'right'} of its forward axis (within {CRABS:g} "
                         "counts as along it): its limbs' pushes do not line up with the axis; "
                         "`--heading` sends it along a chosen direction.")
    radius = doc["radius_of_curvature"]
    walked = abs(speed) * (doc["simulated_time"] - doc["measured_from"])  # m, where measured
    turn = 0.0 if radius is None else walked / radius
    then = "from then on" if doc["convergence_time"] is not None else "then"
    if radius is None:
        text += " in a straight line."
    else:
        shape = ("so it walks straight" if turn < STRAIGHT_TURN else
                 "a gentle curve" if turn < CURVED_TURN else "it walks in a curve, not straight")
        text += (f" on a path of radius {radius:.3g} m: over the {walked:.2f} m it walked {then}, "
                 f"its heading turned about {math.degrees(turn):.0f}°, {shape}.")
    text += _whole_turn_text(doc, turn, short)
    if speed < 0:
        short.append("**Backward.** It walked backward, against the design's forward axis: the swing "
                     "servos' signs or the limbs' phase order run it the other way.")
    elif speed < SLOW_SPEED:
        short.append(f"**Hardly walks.** {speed * 100:.2f} cm/s forward is less than "
                     f"{SLOW_SPEED * 100:.0f} cm/s.")
    if radius is not None and turn >= CURVED_TURN:
        short.append(f"**Not straight.** A radius of {radius:.3g} m: the heading turned "
                     f"{math.degrees(turn):.0f}° over the walk (straight: under "
                     f"{math.degrees(STRAIGHT_TURN):.0f}°); unequal limbs or an asymmetric gait steer it.")
    return text


def _whole_turn_text(doc: dict, measured_turn: float, short: list[str]) -> str:
    """The report's sentence on how far a walk's heading turned over the whole walk, when the
    part before the measuring (the phases settling) turned it further than the measured part
    says (``measured_turn``, rad); a whole walk turned by ``CURVED_TURN`` or more falls short,
    unless the measured part already did."""
    whole = math.radians(abs(doc.get("heading_change", 0.0)))
    if whole < STRAIGHT_TURN or whole <= measured_turn + STRAIGHT_TURN:
        return ""
    start = doc["measured_from"]
    before = math.radians(abs(doc["heading_change"] - doc.get("yaw_rate", 0.0)
                              * (doc["simulated_time"] - start)))
    until = (f"before the phases locked at {start:.1f} s" if doc["convergence_time"] is not None
             else f"in the first {start:.0f} s, before the measuring")
    text = (f" Over the whole {doc['simulated_time']:.0f} s walk, though, its heading turned "
            f"{math.degrees(whole):.0f}°, about {math.degrees(before):.0f}° of it {until}.")
    if whole >= CURVED_TURN and measured_turn < CURVED_TURN:
        short.append(f"**Not straight over the whole walk.** Its heading turned "
                     f"{math.degrees(whole):.0f}° over the {doc['simulated_time']:.0f} s (straight: "
                     f"under {math.degrees(STRAIGHT_TURN):.0f}°), {math.degrees(before):.0f}° of it "
                     f"{until}: what is measured after that does not show it.")
    return text


def _command_text(doc: dict) -> tuple[str, list[str]]:
    """The report's sentence on how a commanded walk followed its command (heading, turn or
    waypoints), and what fell short of it."""
    command, short = doc["command"], []
    if "waypoints" in command:
        points, done = doc["waypoints"], [w for w in doc["waypoints"] if w["reached_at"] is not None]
        text = (f" Sent through {len(points)} waypoint{'s' if len(points) != 1 else ''}, it reached "
                f"{len(done)}"
                + (f", the last at {done[-1]['reached_at']:.0f} s" if done else "")
                + f", after a path of {doc['path_length']:.2f} m, and ended "
                f"{doc['end_from_start'] * 100:.0f} cm from where it started.")
        if len(done) < len(points):
            short.append(f"**Waypoints missed.** {len(points) - len(done)} of {len(points)} were not "
                         "reached before the walk's end; a longer walk may reach them.")
        return text, short
    if command.get("turn"):
        rate, sign = doc["yaw_rate"], 1 if command["turn"] == "left" else -1
        text = (f" Commanded to turn {command['turn']} in place, it turned {abs(rate):.1f}°/s "
                + ("that way" if sign * rate > 0 else "the other way") + ".")
        if sign * rate < SLOW_TURN:
            short.append(f"**Hardly turns.** {sign * rate:.1f}°/s {command['turn']} (under "
                         f"{SLOW_TURN:g}°/s).")
        return text, short
    error = doc["heading_error"]
    text = (f" Commanded to walk at {command['heading']:g}° from its forward axis, it walked "
            f"{doc['speed_along_command'] * 100:.2f} cm/s along the command, {abs(error):.1f}° "
            f"{'to the left' if error > 0 else 'to the right'} of it (drifting "
            f"{abs(doc['drift']) * 100:.2f} cm/s), turning {doc['yaw_rate']:.1f}°/s.")
    if abs(error) > OFF_HEADING:
        short.append(f"**Off its heading.** {error:+.1f}° from the command (within {OFF_HEADING:g}° "
                     "counts as on it): its limbs' pushes that way do not add up to a straight walk.")
    if doc["speed_along_command"] < SLOW_SPEED:
        short.append(f"**Hardly walks that way.** {doc['speed_along_command'] * 100:.2f} cm/s along the "
                     f"command is less than {SLOW_SPEED * 100:.0f} cm/s.")
    return text, short


def _learning_text(learning: LearningResult, places: dict[str, str]) -> tuple[list[str], list[str]]:
    """The report's account of the twitching: eq. (7), the two directions, slip, K; and what
    fell short of it."""
    short: list[str] = []
    lines = [f"{learning.simulated_time:.0f} s of twitching simulated in {learning.wall_time:.1f} s; "
             f"eta = {learning.eta:.3g}.", "",
             _assignment_text(learning, short), "", _directions_text(learning, short), ""]
    return lines + _k_text(learning, places) + _weak_own_text(learning, places, short), short


def _assignment_text(learning: LearningResult, short: list[str]) -> str:
    """The report's paragraph on eq. (7)'s limb assignment; what fell short of it goes into
    ``short``."""
    n = len(learning.motors)
    agree, in_limbs = learning.found, learning.limb_motors
    margins = learning.own_cell_margin
    wrong = [j for j, ok in enumerate(learning.agreement) if ok is False]
    found = [m for m in range(n) if learning.agreement[m]]
    body = [learning.motors[m] for m in range(n) if learning.agreement[m] is None]
    text = (f"**Limb assignment, eq. (7): {agree}/{in_limbs} motors on their own limb.** Eq. (7) puts "
            "each motor on the limb whose load cell its twitch moves most; a motor put on its own limb "
            "means the twitching found, from the sensors alone, which servo drives which leg."
            + (f" {and_list(body)} belong{'s' if len(body) == 1 else ''} to no limb (a body servo): "
               "not counted." if body else ""))
    if agree == in_limbs:
        tie = [learning.motors[j] for j in found if margins[j] < NEAR_TIE]
        text += " All were found: the body's structure was recovered"
        if tie:
            text += (f", but {and_list(tie)} won by less than {100 * (NEAR_TIE - 1):.0f} % over another "
                     "cell, a near tie that another floor or friction could tip")
            short.append(f"**Near tie in eq. (7).** {and_list(tie)} found their own limb by less than "
                         f"{100 * (NEAR_TIE - 1):.0f} %.")
        return text + "."
    roles: dict[str, list[str]] = {}
    for j in wrong:
        roles.setdefault(learning.motor_roles[j], []).append(learning.motors[j])
    missed = "; ".join(f"{counted(len(v), f'{role} servo')} ({', '.join(v)})" for role, v in roles.items())
    reach = [100 * margins[j] for j in wrong if not math.isnan(margins[j])]
    near = (f", their own cell reaching {span(min(reach), max(reach), unit='%')} of the strongest other"
            if reach else "")
    were = "was" if len(wrong) == 1 else "were"
    short.append(f"**Eq. (7) found {agree}/{in_limbs}.** {missed} {were} put on another limb{near}. This "
                 "does not change the walk: K (eq. 8) takes each limb's lift servo from the "
                 "compiled robot, not from eq. (7).")
    return text + (f" {in_limbs - agree} {were} put on another limb: {missed}{near}. A twitch that moves "
                   "every foot's load about alike (a lift twitch rocks the whole body on its feet) "
                   "leaves eq. (7) to small differences.")


def _directions_text(learning: LearningResult, short: list[str]) -> str:
    """The report's paragraph on the two twitch directions and the feet's slip; what fell short
    of it (non-linear twitches, twitches left out, slip) goes into ``short``."""
    by_role = ", ".join(f"{role} servos {r:.2f}" for role, r in learning.direction_agreement_by_role.items())
    low = {role: r for role, r in learning.direction_agreement_by_role.items() if r < DIFFERENT_R}
    drift = 1000 * float(learning.foot_drift.max())
    text = (f"**The two twitch directions** (+ and -) should see the same weights for a linear "
            "response (r = 1): their load-cell weights correlate with r = "
            f"{learning.direction_agreement:.2f} "
            f"({by_role}); r of {LINEAR_R} or more is a linear response, below {DIFFERENT_R} the "
            f"directions differ. The feet slid at most {drift:.1f} mm while twitching"
            + (" (little: the twitches went into the body, not into slip)." if drift <= 1000 * SLIP
               else ", enough that part of the twitches went into slip."))
    for role, r in low.items():
        short.append(f"**The {role} twitches are not linear** (r = {r:.2f}): "
                     + ("a lifted foot leaves the ground after a few degrees one way and its load "
                        "stops changing, while the other way presses it down."
                        if role == "lift" else "the two directions' responses differ."))
    if learning.unmoved_twitches:
        verb = "was" if len(learning.one_way) == 1 else "were"
        one_way = (f" {', '.join(learning.one_way)} never moved so and {verb} learned from the other "
                   "direction alone." if learning.one_way else "")
        short.append(f"**{learning.unmoved_twitches} twitches did not move their servo the commanded way** "
                     "(read back, their net motion was nil or the other way: a small ramp that a loaded "
                     f"servo's compliance and gearbox absorb) and were left out.{one_way}")
    if drift > 1000 * SLIP:
        short.append(f"**Feet slid {drift:.1f} mm while twitching** (more than {1000 * SLIP:.0f} mm): "
                     "the weights partly measure slip.")
    return text


def _k_text(learning: LearningResult, places: dict[str, str]) -> list[str]:
    """The report's account of K (eq. 8) with its table, and of each body servo's coupling."""
    extra = len(learning.cells) > len(learning.limbs)
    lines = ["**K, eq. (8)**, normalised to [-1, 1]: row i is limb i's lift servo, column j limb "
             "j's load cell; k_ij < 0 when lifting limb i unloads limb j too (k_ii < 0 always), "
             "k_ij > 0 when limb j takes up the load. The diagonal, a limb's own load, is the "
             f"largest entry in {learning.own_largest} of {len(learning.limbs)} rows. sigma = "
             f"{learning.sigma:.3g} scales the feedback against the drive (eq. 3)."
             + (" The columns after the limbs' own cells are the robot's other load cells, each "
                "by its part's name; a limb's entries on all its own cells take the diagonal's "
                "place." if extra else ""), "",
             *markdown_table(["limb", *learning.cells],
                             ([f"{l} ({places[l]})" if places.get(l) else l, *(f"{x:+.2f}" for x in row)]
                              for l, row in zip(learning.limbs, learning.k)))]
    for motor, row in zip(learning.body_motors, learning.body_coupling):
        lines += ["", f"**Body servo {motor}** (of no limb): its twitches moved the limbs' loads so "
                  "that it is driven, unless `--hold-body` holds it at 0, with theta = A sum_i c_i "
                  "sin(phi_i) (A = 20 degrees; it unloads the limbs in swing): c = "
                  + ", ".join(f"{l} {c:+.2f}" for l, c in zip(learning.limbs, row)) + "."]
    return lines


def _weak_own_text(learning: LearningResult, places: dict[str, str], short: list[str]) -> list[str]:
    """The limbs whose own entry of K (the largest of their own cells', normalised) is under
    ``WEAK_OWN``: eq. (3)'s feedback from their own foot is then about nothing, so their phase
    follows the others' loads alone; a paragraph and a "fell short" item, or nothing."""
    k = np.asarray(learning.k, dtype=float)
    weak = {}
    for i, cells in enumerate(learning.own_cells):
        own = max((k[i, c] for c in cells), key=abs, default=0.0)
        if abs(own) < WEAK_OWN:
            weak[learning.limbs[i]] = own
    if not weak:
        return []
    named = and_list([f"{l}{f' ({places[l]})' if places.get(l) else ''}: {v:+.2f}" for l, v in weak.items()])
    one = len(weak) == 1
    said = (f"K's own entry is about 0 for {named} (under {WEAK_OWN:g}, where the largest entry is "
            f"1): lifting {'its' if one else 'their'} lift "
            f"servo{'' if one else 's'} hardly moved the limb's own load cell in the twitches, so in "
            f"eq. (3) {'its' if one else 'their'} own foot's load hardly feeds back and the phase "
            "follows the other limbs' loads alone.")
    short.append(f"**Own load hardly feeds back.** {said} A lift servo that moves its foot up more, "
                 "or a load cell nearer the foot, gives the limb a say in its own phase.")
    return ["", said]


FIGURE_NOTES = {
    "walk_phases": "each limb's phase relative to the first, unwrapped: flat lines are locked phases",
    "walk_gait_diagram": "stance (foot loaded) of each limb at the start and the end, coloured by group",
    "walk_path": "the body's path seen from above (and the commanded one, if there was a command)",
    "walk_forces": "each foot's load over the last 6 s",
    "fig2a_twitch": "one twitch: the commanded and the measured servo angle, the load and the IMU",
    "fig2b_convergence": "each motor's weight on its own limb's load cell after each twitch cycle",
    "fig3_jacobian": "the learned Jacobian, both twitch directions, per sensor group",
    "fig4_limb_assignment": "eq. (7): which load cell each motor moves most",
    "fig5_tegotae": "K of eq. (8), and what it means on the body",
    "directions": "each limb's push and its swing servo's share for each direction, beside the one K",
}


def _figures(paths: list[Path]) -> list[str]:
    return [f"![{p.stem}]({p.name})\n*{FIGURE_NOTES.get(p.stem, p.stem)}*\n" for p in paths]


def write_report(folder: OutputFolder, compiled: CompiledRobot, learning: LearningResult | None,
                 doc: dict, walk_figs: list[Path], learn_figs: list[Path], video: Path | None,
                 no_video_reason: str, picture: list[str] | None = None) -> Path:
    """Write ``report.md`` into ``folder`` and return its path, read like a results section:
    the design's picture (``design.png``; a note when it cannot be rendered), where each limb
    is, what emerged (the gait named, how quickly it locked, speed, straightness, duty factors)
    or why the walk failed, what fell short and why, the video or why none, the figures, the
    learning (eq. (7) and what it means, the two twitch directions, K of eq. (8)) when there
    was one, and the parameters and versions."""
    m = compiled.limb_map
    places = _limb_places(compiled)
    lines = [f"# modkit run: {m.robot}", "",
             f"{len(m.limbs)} limbs, {len(m.servos)} servos, {m.mass:.3f} kg. "
             f"Design: `{compiled.robot.design.file}`.", ""]
    if picture is None:
        from modkit.report.background import Drawing

        with Drawing(folder, background=False) as drawing:
            picture = drawing.result(drawing.submit("design picture", compiled))
    lines += picture
    complete = doc["status"] != "failed"
    duty = doc.get("duty_factors") or {} if complete else {}
    phases = doc.get("relative_phases") or {} if complete else {}
    lines += ["Limbs (labels front to back on each side; the paper's index counter-clockwise from "
              "behind):", "",
              *markdown_table(["limb", "where", "paper index", "lift servo", "swing servo",
                               "phase (deg)", "duty factor"],
                              ([l.label, places.get(l.label) or "-", l.ccw_index, l.lift or "-",
                                l.swing or "-",
                                _degrees(phases[l.label]) if l.label in phases else "-",
                                f"{100 * duty[l.label]:.0f} %" if l.label in duty else "-"]
                               for l in m.limbs)), ""]
    short: list[str] = []
    if not complete:
        lines += ["## The walk failed", "", failure_text(doc) + ".", "",
                  f"Coefficients: {doc['coefficients']}; sigma {doc['sigma']:.3g}; "
                  f"{doc['simulated_time']:.1f} s simulated. No gait or speed is given for a "
                  "walk that failed.", ""]
    else:
        results, short = _results(doc, compiled, places)
        lines += _emerged(doc, results)
    learned, learn_short = _learning_text(learning, places) if learning is not None else ([], [])
    lines += ["## What fell short", ""]
    if not complete:
        lines += ["- **The walk failed** (above): nothing it would have measured can be judged."]
    lines += [f"- {item}" for item in short + learn_short] or (
        [] if not complete else ["Nothing: every check of this report passed (a named gait, locked "
                                 "phases, forward and straight, every foot lifting, eq. (7) all found)."])
    lines += [""]
    if video is not None:
        lines += [f"Video: [{video.name}]({video.name})", ""]
    else:
        lines += [f"No video: {no_video_reason}", ""]
    lines += _replay_line(folder.path)
    lines += _figures(walk_figs)
    if learning is not None:
        lines += ["## Learning by twitching", "", *learned, "", *_figures(learn_figs)]
    lines += ["## Parameters and versions", "", "```json",
              json.dumps({"settings": doc["settings"], "initial_phases": doc["initial_phases"],
                          "versions": doc["versions"]}, indent=1), "```", ""]
    return folder.write_text("report.md", "\n".join(lines))


def _replay_line(path: Path) -> list[str]:
    """How to watch the run again in the browser, where its folder holds its replay and model."""
    import shlex

    if not (path / "replay.npz").is_file():
        return []
    if not (path / "model" / "maps.json").is_file():
        return ["Replay: this folder has no `model/` (`modkit walk` writes none), so `modkit view` "
                "cannot show it; `modkit run` writes both.", ""]
    return [f"Replay in the browser (the twitching, then the walk; play, pause, speed, scrub): "
            f"`modkit view {shlex.quote(str(path))}` (`--walk` starts at the walk).", ""]


def _emerged(doc: dict, results: list[str] | None = None) -> list[str]:
    """The report's "What emerged": the results in words, the summary table and what its
    numbers mean."""
    s = doc["settings"]
    return ["## What emerged", "", *(results or []), *markdown_table(["", ""], summary_rows(doc)),
            "", "Convergence time: the earliest time after which every pairwise phase difference, "
            f"averaged over each cycle (circular mean), stays within {s['convergence_tolerance']:g} "
            f"rad of its average over the last cycle for the rest of the walk, at least "
            f"{s['convergence_hold_cycles']} cycles. Speed and radius of curvature (least-squares "
            "circle through the body's path averaged over each stride) are measured from "
            "convergence on (or over the second half of the walk if it never converged); speed "
            "is along the body's forward axis as it turns. Phases: each limb's phase minus the "
            "first limb's, averaged over the last cycle. Duty factor: the fraction of the time a "
            "foot is loaded, from convergence on. The gait's groups are limbs all within the gait "
            f"tolerance ({s['gait_tolerance']:g} rad) of each other: the fewest such groups, then the "
            "tightest. Its name follows the groups and their even spacing: trot (diagonal pairs), pace "
            "(same-side pairs), bound (front and rear pairs), pronk (all together), tripod (two "
            "triples), bipod (three right-left pairs), wave (three or more groups stepping in turn from "
            "back to front, one foot a side at a time); on a ring of limbs P1..Pn, alternating (the two "
            "sets of every second limb), ring wave (each group in turn round the ring, either way), "
            "star (each group in turn, skipping round the ring, e.g. every second limb of five). A "
            "gait with no name is compared with the nearest named one, called close within 90°.", ""]
