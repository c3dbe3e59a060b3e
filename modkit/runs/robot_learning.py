"""What the paper's robots learned from their twitches, beside what modkit learns: the quadruped's
Jacobian (the paper's Fig. 3) and the eq. (7) limb assignment tables (Fig. 4a, 4b).

Like :mod:`modkit.runs.hardware` these are **a check only**: nothing below this layer reads them.
A learned Jacobian is matched to the paper's by limb and role, the paper's hip being the limb's
lift servo ("the unloading motor of the limb", eq. 8) and its knee the swing servo ("pushes in the
desired locomotion direction", eq. 4-5). Motors and cells follow the robots' own numbering:

- Fig. 3 and 4a, quadruped: M1..M8 = L1 hip, L1 knee, R1 hip, R1 knee, R2 hip, R2 knee, L2 hip,
  L2 knee, and LC1..LC4 = R2, R1, L1, L2 (``hardware-data.md``; each motor's own cell is the one
  Fig. 4a marks, and the firmware's ``limbs_X_4`` lists the same pairs);
- Fig. 4b, hexapod: the firmware's ``limbs_X_6`` (``robotis/hardcoded_parameters.h``), motor
  indices {knee, hip} per limb R3..L3: {9, 8}, {0, 6}, {4, 3}, {2, 1}, {7, 5}, {11, 10}, so M1..M12
  = R2 knee, L1 hip, L1 knee, R1 hip, R1 knee, L2 hip, R2 hip, L2 knee, R3 hip, R3 knee, L3 hip,
  L3 knee; LC1..LC6 = R3, R2, R1, L1, L2, L3.

Signs: a servo's "+" twitch raises its position, counter-clockwise seen facing the horn (Robotis
e-manual), as a modkit servo's positive angle turns about the axis out of its horn; a cell's z
reads compression positive on the robot (the firmware takes it as the normal force ``N_s``) as in
modkit. The IMU's mounting on the robot is not documented, so the gyro axes are compared up to
a turn of the IMU by half a revolution about one of its axes (two of the three read the other way
round, the same for every motor: :attr:`JacobianAgreement.gyro_signs` says which).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# The paper's Fig. 3: rows LC1 X, Y, Z .. LC4 X, Y, Z, speed X, Y, Z, gyro roll, pitch, yaw;
# columns M1 -, M1 +, .. M8 -, M8 +; rescaled to 0..100 in absolute value within the load, the
# speed and the gyro group.
FIG3 = np.array([
    [22, 10, -44, 45, 24, 16, 22, -24, -72, -78, -32, -29, 67, 80, -26, -32],
    [24, 15, -45, -58, 34, 22, 51, 38, -17, -27, -75, -76, -24, -21, -29, -40],
    [37, 33, 53, 38, 31, 27, 32, 30, -45, -34, 22, 32, -21, -26, 38, 38],
    [73, 64, 45, 39, -90, -91, 26, 30, 15, 19, 36, 38, 23, 18, 34, 37],
    [14, 16, -45, -31, 19, 22, -91, -82, -17, -13, 36, 45, -26, -15, -50, -40],
    [-34, -32, -52, -42, -43, -40, -54, -34, 32, 29, -35, -29, 30, 30, -38, -40],
    [-82, -76, 33, 36, 68, 82, 28, 29, 16, 17, 33, 26, 20, 11, 37, 31],
    [-22, -9, 81, 100, -30, -16, 17, 40, 15, 24, 30, 50, 12, 13, -36, -27],
    [37, 36, 35, 51, 36, 29, 41, 41, -28, -26, 46, 38, -27, -28, 40, 35],
    [16, 17, -27, -30, 19, 18, -34, -35, 67, 72, -32, -27, -90, -92, -34, -30],
    [-23, -25, -38, -47, -19, -19, 49, 31, 17, 10, 42, 23, 30, 18, 90, 72],
    [-34, -33, -42, -41, -28, -28, -38, -43, 35, 27, -43, -39, 30, 37, -46, -26],
    [-17, 21, -37, -21, 7, 15, 18, 36, 5, 12, 17, 38, 16, 10, -53, -23],
    [-83, -38, 15, 6, -93, -54, 19, 16, -100, -68, -29, 3, -98, -61, -21, 7],
    [9, 18, 11, 7, 13, 12, 19, 4, 6, 14, 2, 13, 5, 24, 17, 17],
    [-100, -94, -18, 13, -93, -86, -10, -14, -99, -97, 5, 6, -96, -88, 5, 1],
    [-13, -14, 3, 0, 7, 7, 4, 2, 0, 5, 4, -1, 11, 8, 5, 6],
    [-56, -47, -30, -19, -62, -48, 26, -19, 51, 48, 14, 15, 46, 44, -19, -13]], dtype=float)
FIG3_ROWS = tuple(f"LC{c} {a}" for c in range(1, 5) for a in "XYZ") + (
    "speed X", "speed Y", "speed Z", "gyro roll", "gyro pitch", "gyro yaw")
LOAD, SPEED, GYRO = slice(0, 12), slice(12, 15), slice(15, 18)  # Fig. 3's rescaling groups
LOAD_Z = (2, 5, 8, 11)

# The paper's Fig. 4: eq. (7) per cell (rows LC1..) and motor (columns M1..).
FIG4A = np.array([
    [43, 82, 45, 59, 88, 86, 80, 59],
    [78, 73, 102, 101, 38, 63, 12, 70],
    [88, 106, 85, 57, 37, 65, 34, 60],
    [44, 66, 39, 67, 78, 60, 100, 94]], dtype=float)
FIG4B = np.array([
    [41, 23, 49, 22, 18, 28, 25, 52, 91, 102, 38, 31],
    [93, 25, 24, 23, 66, 25, 93, 19, 24, 70, 29, 24],
    [47, 46, 38, 85, 108, 21, 29, 48, 14, 18, 17, 36],
    [41, 78, 110, 42, 31, 24, 14, 51, 20, 41, 14, 18],
    [19, 32, 71, 34, 23, 97, 24, 100, 32, 27, 24, 62],
    [49, 15, 17, 23, 41, 24, 29, 47, 47, 33, 86, 99]], dtype=float)

for _table in (FIG3, FIG4A, FIG4B):  # the paper's, not to be changed by a reader
    _table.flags.writeable = False
HIP, KNEE = "lift", "swing"  # the paper's joints as modkit's limb map names their roles
# an IMU turned by half a revolution about one of its axes reads the other two the other way round
MOUNTINGS = ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))


@dataclass(frozen=True, eq=False)
class PaperTable:
    """One of the robots' tables: its cells (rows, by limb) and motors (columns, limb and role)."""

    robot: str
    figure: str
    cells: tuple[str, ...]
    motors: tuple[tuple[str, str], ...]
    values: np.ndarray


QUADRUPED_MOTORS = (("L1", HIP), ("L1", KNEE), ("R1", HIP), ("R1", KNEE),
                    ("R2", HIP), ("R2", KNEE), ("L2", HIP), ("L2", KNEE))
HEXAPOD_MOTORS = (("R2", KNEE), ("L1", HIP), ("L1", KNEE), ("R1", HIP), ("R1", KNEE), ("L2", HIP),
                  ("R2", HIP), ("L2", KNEE), ("R3", HIP), ("R3", KNEE), ("L3", HIP), ("L3", KNEE))
FIG3_TABLE = PaperTable("quadruped", "Fig. 3", ("R2", "R1", "L1", "L2"), QUADRUPED_MOTORS, FIG3)
FIG4A_TABLE = PaperTable("quadruped", "Fig. 4a", ("R2", "R1", "L1", "L2"), QUADRUPED_MOTORS, FIG4A)
FIG4B_TABLE = PaperTable("hexapod", "Fig. 4b", ("R3", "R2", "R1", "L1", "L2", "L3"), HEXAPOD_MOTORS,
                         FIG4B)
IMPACT_TABLES = {"quadruped": FIG4A_TABLE, "hexapod": FIG4B_TABLE}

# The firmware's sign corrections of eq. (4)-(5) per limb, (knee, hip): True flips that motor's
# oscillation (robotis/hardcoded_parameters.h, changeDirs_X_4 and changeDirs_X_6).
CHANGE_DIRS = {"quadruped": {"R2": (False, False), "R1": (False, False), "L1": (True, True),
                             "L2": (True, True)},
               "hexapod": {"R3": (False, False), "R2": (False, True), "R1": (False, False),
                           "L1": (True, True), "L2": (True, False), "L3": (True, True)}}


def sign_conflicts(limb_map, robot: str) -> tuple[tuple[str, str], ...]:
    """The (limb, role) of ``limb_map`` mounted otherwise than the firmware says the robot's were:
    across a role's limbs, modkit's sign (eq. 4-5's correction, from the geometry) must flip
    exactly where the firmware's ``changeDirs`` flips; a limb whose sign, so corrected, differs
    from most of its role's is turned the other way. Empty for a robot the firmware has no table
    of, or a limb map without those limbs."""
    flips = CHANGE_DIRS.get(robot)
    labels = {l.label: l for l in limb_map.limbs}
    if flips is None or set(flips) != set(labels):
        return ()
    out = []
    for k, role in ((0, KNEE), (1, HIP)):
        servo = {label: getattr(labels[label], role) for label in flips}
        if any(name is None for name in servo.values()):
            return ()
        corrected = {label: limb_map.servo(servo[label]).sign * (-1 if flips[label][k] else 1)
                     for label in flips}
        most = max((1, -1), key=list(corrected.values()).count)
        out += [(label, role) for label, c in corrected.items() if c != most]
    return tuple(sorted(out))


def _pearson(a, b) -> float:
    a, b = np.ravel(a), np.ravel(b)
    if np.std(a) == 0.0 or np.std(b) == 0.0:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def _motor_columns(result, table: PaperTable) -> list[int] | None:
    """The learned motors in ``table``'s order (by limb and role), or None when the learned robot
    has not one lift and one swing servo in each of the table's limbs and one cell each."""
    at = {}
    for j, (limb, role) in enumerate(zip(result.structural_limb, result.motor_roles)):
        if (limb, role) in at:
            return None
        at[limb, role] = j
    if set(result.limbs) != set(table.cells) or not all(c in result.cells for c in table.cells) \
            or not all(m in at for m in table.motors):
        return None
    return [at[m] for m in table.motors]


def in_fig3_layout(result) -> np.ndarray | None:
    """The learned Jacobian as Fig. 3 lays it out (rows :data:`FIG3_ROWS`, columns M1 -, M1 +, ..),
    each sensor group rescaled to 100 at its largest magnitude; None unless the robot has the
    quadruped's limbs, roles and cells."""
    columns = _motor_columns(result, FIG3_TABLE)
    if columns is None:
        return None
    n = 3 * len(result.cells)
    rows = [3 * result.cells.index(c) + a for c in FIG3_TABLE.cells for a in range(3)]
    rows += [n + a for a in range(6)]
    out = np.empty((len(rows), 2 * len(columns)))
    out[:, 0::2] = np.asarray(result.w_negative)[np.ix_(rows, columns)]
    out[:, 1::2] = np.asarray(result.w_positive)[np.ix_(rows, columns)]
    for group in (LOAD, SPEED, GYRO):
        top = np.abs(out[group]).max()
        out[group] *= 100.0 / top if top > 0 else 1.0
    return out


# Fig. 3's columns (M1 -, M1 +, ..) of the hips' twitches and of the knees'
HIP_COLUMNS = tuple(c for k, (_, role) in enumerate(QUADRUPED_MOTORS) if role == HIP
                    for c in (2 * k, 2 * k + 1))
KNEE_COLUMNS = tuple(c for c in range(2 * len(QUADRUPED_MOTORS)) if c not in HIP_COLUMNS)


def _off_axis(matrix: np.ndarray) -> float:
    """In a Jacobian of Fig. 3's layout, the larger of the largest knee roll and the largest pitch
    over the smallest hip roll."""
    roll, pitch = np.abs(matrix[GYRO.start]), np.abs(matrix[GYRO.start + 1])
    smallest = float(roll[list(HIP_COLUMNS)].min())
    largest = max(float(roll[list(KNEE_COLUMNS)].max()), float(pitch.max()))
    return largest / smallest if smallest > 0 else float("inf")


ROBOT_OFF_AXIS = _off_axis(FIG3)  # Fig. 3: knee roll 18 (M2 -) over hip roll 86 (M3 +)


@dataclass(frozen=True, eq=False)
class JacobianAgreement:
    """A learned quadruped Jacobian (``matrix``, in Fig. 3's layout) against Fig. 3, by limb and
    role: Pearson r over the four load-cell z rows and how many of their 64 entries have the
    robot's sign, r over the three gyro rows (read through the IMU mounting ``gyro_signs``, of
    :data:`MOUNTINGS`, that agrees best), every hip's roll (both directions, on Fig. 3's scale:
    100 the gyro group's largest), and the largest knee roll and motor pitch against the
    smallest hip roll."""

    load_z_r: float
    load_z_signs: int  # of the 64 entries of the z rows
    gyro_r: float
    gyro_r_unsigned: float  # the same as read, through no turn of the IMU
    gyro_signs: tuple[int, int, int]
    matrix: np.ndarray  # the learned Jacobian in Fig. 3's layout

    @property
    def hip_roll(self) -> tuple[float, ...]:
        """Each hip twitch's roll, M1 -, M1 +, M3 -, .. in Fig. 3's order."""
        return tuple(float(self.matrix[GYRO.start, c]) for c in HIP_COLUMNS)

    @property
    def knee_roll_max(self) -> float:
        """The largest roll of a knee twitch, in magnitude."""
        return float(np.abs(self.matrix[GYRO.start, list(KNEE_COLUMNS)]).max())

    @property
    def pitch_max(self) -> float:
        """The largest pitch of any twitch, in magnitude."""
        return float(np.abs(self.matrix[GYRO.start + 1]).max())

    @property
    def hips_roll_alike(self) -> bool:
        """Whether every hip twitch rolls the body with the same sign, as on the robot."""
        return bool(np.all(np.sign(self.hip_roll) == np.sign(self.hip_roll[0])) and self.hip_roll[0] != 0)

    @property
    def off_axis_ratio(self) -> float:
        """The larger of the largest knee roll and the largest pitch, over the smallest hip roll
        (the robot's, :data:`ROBOT_OFF_AXIS`: 18 / 86)."""
        return _off_axis(self.matrix)

    def to_dict(self) -> dict:
        """The figures as a JSON object (without the matrix)."""
        return {"load_z_r": self.load_z_r, "load_z_signs": self.load_z_signs, "gyro_r": self.gyro_r,
                "gyro_r_unsigned": self.gyro_r_unsigned,
                "gyro_signs": list(self.gyro_signs), "hip_roll": list(self.hip_roll),
                "hips_roll_alike": self.hips_roll_alike, "knee_roll_max": self.knee_roll_max,
                "pitch_max": self.pitch_max, "off_axis_ratio": self.off_axis_ratio}


def jacobian_agreement(result) -> JacobianAgreement | None:
    """``result``'s Jacobian against the paper's Fig. 3 (:class:`JacobianAgreement`), or None
    when the robot is not laid out as the quadruped (:func:`in_fig3_layout`)."""
    ours = in_fig3_layout(result)
    if ours is None:
        return None
    gyro, paper_gyro = ours[GYRO], FIG3[GYRO]
    read = {m: _pearson(gyro * np.asarray(m, dtype=float)[:, None], paper_gyro) for m in MOUNTINGS}
    signs = max(MOUNTINGS, key=lambda m: read[m])
    return JacobianAgreement(
        load_z_r=_pearson(ours[list(LOAD_Z)], FIG3[list(LOAD_Z)]),
        load_z_signs=int(np.sum(np.sign(ours[list(LOAD_Z)]) == np.sign(FIG3[list(LOAD_Z)]))),
        gyro_r=read[signs], gyro_r_unsigned=read[MOUNTINGS[0]], gyro_signs=signs, matrix=ours)


@dataclass(frozen=True, eq=False)
class ImpactAgreement:
    """A learned eq. (7) table against the paper's (Fig. 4a or 4b): Pearson r over every entry,
    and over each limb's own columns (its two motors on every cell)."""

    figure: str
    r: float
    by_limb: dict  # limb -> r over its motors' columns
    matrix: np.ndarray  # the learned table in the paper's layout, rescaled to the paper's largest

    def to_dict(self) -> dict:
        """The figures as a JSON object (without the matrix)."""
        return {"figure": self.figure, "r": self.r, "by_limb": dict(self.by_limb),
                "by_limb_min": min(self.by_limb.values())}


def impact_agreement(result, robot: str) -> ImpactAgreement | None:
    """``result``'s eq. (7) table against the paper's for ``robot`` ("quadruped": Fig. 4a,
    "hexapod": Fig. 4b), or None when there is no such table or the robot is laid out otherwise."""
    table = IMPACT_TABLES.get(robot)
    columns = None if table is None else _motor_columns(result, table)
    if table is None or columns is None:
        return None
    rows = [result.cells.index(c) for c in table.cells]
    ours = np.asarray(result.impact, dtype=float)[np.ix_(rows, columns)]
    top = ours.max()
    ours = ours * (table.values.max() / top if top > 0 else 1.0)
    by_limb = {}
    for limb in dict.fromkeys(l for l, _ in table.motors):
        own = [j for j, (l, _) in enumerate(table.motors) if l == limb]
        by_limb[limb] = _pearson(ours[:, own], table.values[:, own])
    return ImpactAgreement(table.figure, _pearson(ours, table.values), by_limb, ours)


def _joint(role: str) -> str:
    return "hip" if role == HIP else "knee"


def _signs(signs) -> str:
    return ", ".join(f"{axis} {s:+d}" for axis, s in zip(("roll", "pitch", "yaw"), signs))


def comparison_figures(result, robot: str, path_for) -> dict:
    """Figures of ``result`` beside what the real ``robot`` learned, as far as its layout allows:
    the Jacobian against Fig. 3 (quadruped) and eq. (7) against Fig. 4a or 4b, each written to
    ``path_for(file name)``; keys "jacobian" and "impact"."""
    from modkit.report.robot_comparison import side_by_side

    out = {}
    j = jacobian_agreement(result) if robot == "quadruped" else None
    if j is not None:
        cols = [f"M{k // 2 + 1} {'-+'[k % 2]}" for k in range(2 * len(QUADRUPED_MOTORS))]
        out["jacobian"] = side_by_side(
            j.matrix, FIG3, FIG3_ROWS, cols, path_for(f"{result.design}_fig3_against_robot.png"),
            f"{result.design}: the learned Jacobian beside the real quadruped's (the paper's Fig. 3): "
            f"load-cell z rows r = {j.load_z_r:+.2f}, gyro rows r = {j.gyro_r:+.2f}",
            "Both in Fig. 3's layout: columns M1..M8 = " + ", ".join(
                f"{limb} {_joint(role)}" for limb, role in QUADRUPED_MOTORS)
            + " (modkit's lift servo is the paper's hip, its swing servo the knee), each twitched - and "
            "+; rows LC1..LC4 = R2, R1, L1, L2 (x, y, z in the cell's frame), body speed and gyro. Each "
            "group of rows (load, speed, gyro) rescaled to 100 at its largest magnitude, as the paper's. "
            "The gyro rows of modkit are shown in its own axes; the agreement takes each axis up to one "
            f"sign for the whole matrix ({_signs(j.gyro_signs)}).",
            "% of the group's largest |weight|")
    i = impact_agreement(result, robot)
    if i is not None:
        table = IMPACT_TABLES[robot]
        cols = [f"M{k + 1} {limb} {_joint(role)}" for k, (limb, role) in enumerate(table.motors)]
        rows = [f"LC{k + 1} {c}" for k, c in enumerate(table.cells)]
        name = f"{result.design}_fig{table.figure[5:]}_against_robot.png"
        out["impact"] = side_by_side(
            i.matrix, table.values, rows, cols, path_for(name),
            f"{result.design}: eq. (7) impact beside the real {robot}'s (the paper's {table.figure}): "
            f"r = {i.r:+.2f}, limb by limb {min(i.by_limb.values()):+.2f} to {max(i.by_limb.values()):+.2f}",
            f"Each motor's impact on each load cell (eq. 7: the norm of its x, y, z weights), in "
            f"{table.figure}'s layout (columns: the robot's motor numbers with their limb and joint; rows: "
            "its load cells); modkit's rescaled so that its largest entry is the paper's largest. A motor "
            "is assigned to the limb of the cell it moves most.", "eq. (7) impact", signed=False)
    return out

