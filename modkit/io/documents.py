"""The JSON documents modkit writes and reads: every format's name and version in one table, the
one writer of JSON files (:func:`dumps`, through :meth:`modkit.io.outputs.OutputFolder.write_json`;
the console's ``--json`` and a sweep's one-line-a-row table print their own), the reader that
checks a document's format (:func:`read`) and the rules by which numbers are rounded at the JSON
boundary.

What each document holds is built beside what it describes (``LearningResult.to_dict``,
``CompiledRobot.maps_document``, :func:`modkit.runs.pipeline.walk_document`, the sweep's
records); this module is how they all become and come back from text.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

LEARNING = "modkit-learning/1"  # learning.json: a twitch session (modkit.sim.learning)
WALK = "modkit-walk/2"  # summary.json of a walk or run: a status, and a failure when it failed
MAPS = "modkit-maps/2"  # maps.json: the limb/sensor map with its model addresses
EXPERIMENT = "modkit-experiment/2"  # experiment.json: the cases and what each showed
SWEEP = "modkit-sweep/1"  # sweep.json: a sweep's grid, metric and columns
SWEEP_RUN = "modkit-sweep-run/1"  # runs/<key>.json: one run of a sweep, its row and K
MANIFEST = "modkit-manifest/2"  # .modkit-manifest.json: what an output folder holds (modkit.io.outputs)
DERIVED_BODIES = "modkit-derived-bodies/1"  # parts/derived/bodies.json (modkit.catalogue.derived)
ROBOT = "modkit-robot/1"  # robot.json: a design as the real robot's bus sees it (modkit.robot.manifest)
ROBOT_WALK = "modkit-robot-walk/1"  # robot-walk.json: a walk on the bus (modkit.runs.robot_session)
SEARCH = "modkit-search/1"  # search.json: a design search's space, objectives and trials (modkit.runs.search)
SEARCH_RUN = "modkit-search-run/1"  # runs/<key>.json: one member evaluated by a search
REPLAY = "modkit-replay/1"  # replay.npz: a run's body and joint states at the control rate (read_replay)
FORMATS = (LEARNING, WALK, MAPS, EXPERIMENT, SWEEP, SWEEP_RUN, MANIFEST, DERIVED_BODIES, ROBOT, ROBOT_WALK,
           SEARCH, SEARCH_RUN, REPLAY)


class DocumentError(ValueError):
    """A document that is not JSON of the expected format: its path and what it is instead."""

    def __init__(self, path: Path, expected: str, found: str):
        super().__init__(f"{path}: expected a {expected} document, found {found}")
        self.path, self.expected, self.found = path, expected, found


def _plain(value):
    """NumPy numbers and arrays as the JSON numbers and lists they hold (NumPy is not imported
    here: the command line's help loads none of it)."""
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON")


def dumps(doc, finite: bool = True) -> str:
    """``doc`` as modkit writes every JSON document: indented by one space, NumPy numbers as
    plain ones, a line break at the end; ValueError for a NaN or an infinity when ``finite``."""
    return json.dumps(doc, indent=1, allow_nan=not finite, default=_plain) + "\n"


def read(path: Path, expected: str, max_bytes: int = 1_000_000) -> dict[str, Any]:
    """The document at ``path`` if it is a JSON object of the format ``expected`` (one of
    :data:`FORMATS`) and at most ``max_bytes`` long; DocumentError otherwise."""
    try:
        data = path.read_bytes()[:max_bytes + 1]
    except OSError as exc:
        raise DocumentError(path, expected, exc.strerror or "no readable file") from None
    if len(data) > max_bytes:
        raise DocumentError(path, expected, f"more than {max_bytes} bytes")
    try:
        doc = json.loads(data)
    except ValueError:
        raise DocumentError(path, expected, "no JSON") from None
    found = doc.get("format") if isinstance(doc, dict) else None
    if found != expected:
        raise DocumentError(path, expected, f"format {found!r}" if isinstance(doc, dict) else "no object")
    return doc


MEASURED_DIGITS = 4  # significant digits of a measured time, speed, length or radius in summary.json
INPUT_DIGITS = 6  # of K, sigma, the initial phases and the settings (as given, without float noise)
PHASE_DECIMALS = 3  # rad: relative phases (0.06 degrees)
DUTY_DECIMALS = 3


def significant(x: float, digits: int) -> float:
    """``x`` rounded to ``digits`` significant digits (0, infinities and NaN unchanged)."""
    if x == 0.0 or not math.isfinite(x):
        return x
    return round(x, digits - 1 - math.floor(math.log10(abs(x))))


def wrapped_phase(phi: float, decimals: int = PHASE_DECIMALS) -> float:
    """A phase (rad) wrapped into [0, 2 pi) and rounded to ``decimals``; a phase that rounds to
    2 pi is 0.0 (6.2826 is written 0.0, as the table's 0 degrees)."""
    import numpy as np

    value = round(float(np.mod(phi, 2 * math.pi)), decimals)
    return 0.0 if value >= round(2 * math.pi, decimals) else value + 0.0


def rounded(value, digits: int):
    """Every float in ``value`` (dicts and lists inside too) to ``digits`` significant digits."""
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, float):
        return significant(value, digits)
    if isinstance(value, dict):
        return {k: rounded(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [rounded(v, digits) for v in value]
    return value


MEASURED = ("convergence_time", "speed", "radius_of_curvature", "distance", "measured_from",
            "simulated_time", "sideways_speed", "crab_angle", "yaw_rate", "heading_change",
            "heading_error", "speed_along_command", "drift", "end_from_start", "path_length")
INPUTS = ("k", "sigma", "initial_phases", "settings")


def walk_numbers(doc: dict) -> dict:
    """A walk's summary document with its numbers rounded as ``summary.json`` holds them:
    measured times, speeds, lengths and radii to 4 significant digits, duty factors to 3
    decimals, relative phases wrapped into [0, 2 pi) to 3 decimals, K, sigma, the initial
    phases and the settings to 6 significant digits, the wall time to 3."""
    out = dict(doc)
    for key in MEASURED:
        if isinstance(out.get(key), float):
            out[key] = significant(out[key], MEASURED_DIGITS)
    if isinstance(out.get("wall_time"), float):
        out["wall_time"] = significant(out["wall_time"], 3)
    if isinstance(out.get("duty_factors"), dict):
        out["duty_factors"] = {k: round(v, DUTY_DECIMALS) for k, v in out["duty_factors"].items()}
    if isinstance(out.get("relative_phases"), dict):
        out["relative_phases"] = {k: wrapped_phase(v) for k, v in out["relative_phases"].items()}
    if isinstance(out.get("failure"), dict) and isinstance(out["failure"].get("time"), float):
        out["failure"] = {**out["failure"], "time": significant(out["failure"]["time"], MEASURED_DIGITS)}
    for key in INPUTS:
        if key in out:
            out[key] = rounded(out[key], INPUT_DIGITS)
    return out


# replay.npz (REPLAY): NumPy's .npz, read without pickles. Its arrays, by name; T ticks of each stage:
REPLAY_ARRAYS = {
    "format": "the format's name and version (0-d text)",
    "design": "the robot's name (0-d text)",
    "limbs": "(n,) text: the limbs' labels, in the paper's ccw order",
    "servos": "(m,) text: the servos, in actuator order",
    "learning_time": "(T,) s: simulated time of each twitching tick (none when the run did not learn)",
    "learning_qpos": "(T, nq) float32: MuJoCo's qpos after each twitching tick",
    "learning_twitch": "(T, 2) int8: the servo twitching (actuator index) and its direction (+-1); "
                       "-1, 0 between twitches",
    "walking_time": "(T,) s: simulated time of each walking tick",
    "walking_qpos": "(T, nq) float32: qpos after each walking tick",
    "walking_phases": "(T, n) float32: the limbs' phases (rad, eq. 3)",
    "walking_stance": "(T, n) bool: each limb's foot in stance (its load cell's normal force above "
                      "modkit.sim.walking.stance_threshold)",
    "waypoints": "(k, 2) m: the commanded waypoints on the floor (k = 0 without)",
}
REPLAY_MAX_BYTES = 200_000_000  # a replay of a 60 s walk is about 0.2 MB, a 241 s twitching 1 MB


def replay_bytes(arrays: dict) -> bytes:
    """``arrays`` (the names of :data:`REPLAY_ARRAYS`, without ``format``) as the bytes of a
    ``replay.npz``: NumPy's archive, compressed, its members in name order and dated 1980-01-01,
    so that the same run writes the same bytes."""
    import io
    import zipfile

    import numpy as np

    unknown = set(arrays) - set(REPLAY_ARRAYS)
    if unknown:
        raise ValueError(f"not arrays of a replay: {sorted(unknown)}")
    named: dict[str, Any] = {"format": np.array(REPLAY)} | {k: np.asarray(v) for k, v in arrays.items()}
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(named):
            member = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            member.compress_type = zipfile.ZIP_DEFLATED
            with archive.open(member, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, named[name], allow_pickle=False)
    return buffer.getvalue()


def read_replay(path: Path) -> dict[str, Any]:
    """The arrays of the ``replay.npz`` at ``path`` (:data:`REPLAY_ARRAYS`; pickled objects are
    refused); DocumentError for a file that is not one, or whose arrays do not fit together."""
    import zipfile

    import numpy as np

    try:
        size = path.stat().st_size
        if size > REPLAY_MAX_BYTES:
            raise DocumentError(path, REPLAY, f"more than {REPLAY_MAX_BYTES} bytes")
        with zipfile.ZipFile(path) as archive:  # what it would unpack to, before it is unpacked
            unpacked = sum(member.file_size for member in archive.infolist())
        if unpacked > REPLAY_MAX_BYTES:
            raise DocumentError(path, REPLAY, f"arrays of more than {REPLAY_MAX_BYTES} bytes unpacked")
        with np.load(path, allow_pickle=False) as npz:
            names = set(npz.files)
            if "format" not in names:
                raise DocumentError(path, REPLAY, "no format array")
            arrays = {k: npz[k] for k in names if k in REPLAY_ARRAYS}
    except DocumentError:
        raise
    except OSError as exc:
        raise DocumentError(path, REPLAY, exc.strerror or "no readable file") from None
    except (ValueError, zipfile.BadZipFile, EOFError, KeyError) as exc:
        raise DocumentError(path, REPLAY, f"not an archive of plain arrays ({exc})") from None
    found = arrays["format"]
    if found.shape != () or str(found) != REPLAY:
        raise DocumentError(path, REPLAY, f"format {str(found)[:60]!r}")
    problem = _replay_problem(arrays)
    if problem:
        raise DocumentError(path, REPLAY, problem)
    return arrays


def _replay_problem(a: dict) -> str | None:
    """What does not fit together in a replay's arrays, or None."""
    for name in ("limbs", "servos", "walking_time", "walking_qpos", "walking_phases", "walking_stance"):
        if name not in a:
            return f"no {name} array"
    n, ticks = len(a["limbs"]), len(a["walking_time"])
    nq = a["walking_qpos"].shape[1] if a["walking_qpos"].ndim == 2 else -1
    shapes = {"walking_qpos": (ticks, nq), "walking_phases": (ticks, n), "walking_stance": (ticks, n)}
    if "learning_time" in a:
        t = len(a["learning_time"])
        shapes |= {"learning_qpos": (t, nq), "learning_twitch": (t, 2)}
    for name, shape in shapes.items():
        if name not in a or a[name].shape != shape:
            return f"{name} of shape {a[name].shape if name in a else None}, expected {shape}"
    for name in ("walking_time", "learning_time"):
        times = a.get(name)
        if times is not None and (times.ndim != 1 or times.dtype.kind != "f"
                                  or (len(times) > 1 and not (times[1:] >= times[:-1]).all())):
            return f"{name} is not one increasing run of times"
    for name in ("walking_qpos", "learning_qpos", "walking_phases"):
        if name in a and (a[name].dtype.kind != "f" or not _finite(a[name])):
            return f"{name} holds numbers that are not finite"
    if a["walking_stance"].dtype.kind != "b":
        return "walking_stance is not true or false"
    if "learning_twitch" in a:
        twitch = a["learning_twitch"]
        motor, direction = twitch[:, 0], twitch[:, 1]
        known = ((motor >= -1) & (motor < len(a["servos"])) & (direction >= -1) & (direction <= 1)).all()
        if twitch.dtype.kind not in "iu" or not known:
            return f"learning_twitch names a servo or direction it does not have ({len(a['servos'])} servos)"
    if "waypoints" in a and (a["waypoints"].ndim != 2 or a["waypoints"].shape[1:] != (2,)):
        return f"waypoints of shape {a['waypoints'].shape}, expected (k, 2)"
    return None


def _finite(x) -> bool:
    """Whether every number of the array ``x`` is finite."""
    import numpy as np

    return bool(np.isfinite(x).all())
