"""Numeric command-line options, checked against their documented ranges.

Every number an option takes is finite and within a range that is stated in the message when
it is not (``--duration nan: must be a number from 1 to 3600 (s)``).
"""

from __future__ import annotations

import argparse
import math

from modkit.io.schema import Range, quote

# The defaults every command and settings dataclass takes (modkit.sim.walking.WalkSettings,
# modkit.runs.request, the sweep's RunSettings, the command line's options): here, in a module
# that loads nothing, so that asking the command line for help stays quick.
WALK_SECONDS = 60.0  # s of walking
TWITCH_CYCLES = 5  # twitch cycles per direction (controller.twitch.TwitchProtocol's too: a test checks)
DEFAULT_SEED = 0  # fixes every random choice

DURATION = Range(1.0, 3600.0, "s")  # a walk
EVENT_TIME = Range(0.0, 3600.0, "s")  # checked again against the walk's duration
EVENT_LENGTH = Range(0.0, 3600.0, "s", closed_low=False)
SEED = Range(0, 2 ** 32 - 1)
CYCLES = Range(1, 100)
RUNS = Range(1, 1000)
WORKERS = Range(1, 256)
AMPLITUDE = Range(0.0, 45.0, "degrees", closed_low=False)  # the paper's twitch: 10
MARGIN = Range(0, 254, "AX-12A position units")
FORCE = Range(0.0, 1000.0, "N", closed_low=False)
LOAD = Range(0.0, 10.0, "kg")
OMEGA = Range(0.0, 100.0, "rad/s", closed_low=False)
SIGMA_SCALE = Range(0.0, 1000.0, closed_low=False)
PHASE = Range(-2 * math.pi, 2 * math.pi, "rad")
HEADING = Range(-360.0, 360.0, "degrees")  # from the design's forward axis, counter-clockwise
WAYPOINT = Range(-100.0, 100.0, "m")  # from where a walk starts
MAX_WAYPOINTS = 100
# modkit search (modkit.runs.search)
SEARCH_BUDGET, SEARCH_BATCH, SEARCH_SECONDS = 60, 8, 30.0  # trials; trials asked at a time; s walked
BUDGET = Range(1, 100_000)  # trials of a search
BATCH = Range(1, 1000)
SAMPLERS = ("auto", "tpe", "nsga2", "cmaes", "random")
MASS = Range(0.01, 100.0, "kg")  # a search's limit on a member's mass
SERVOS = Range(1, 1000)
# modkit view and run --view (modkit.view)
PORT = Range(0, 65535)  # 0: the first free one from 8080
REPLAY_SPEED = Range(0.01, 100.0, "times real time")
VIEW_SPEED = Range(0.0, 100.0, "times real time")  # 0: as fast as the run steps


def _range_text(valid: Range, kind) -> str:
    what, number = ("an integer", "{:d}") if kind is int else ("a number", "{:g}")
    low = number.format(valid.low) if valid.closed_low else f"more than {number.format(valid.low)}"
    unit = f" ({valid.unit})" if valid.unit else ""
    return f"{what} from {low} to {number.format(valid.high)}{unit}"


def number(kind, valid: Range):
    """An argparse ``type`` reading an int or a float within ``valid``."""
    def check(text: str):
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            value = None
        if value is None or value not in valid:
            raise argparse.ArgumentTypeError(f"{quote(text)} must be {_range_text(valid, kind)}")
        return value
    check.__name__ = kind.__name__  # argparse names the type in its messages
    return check


def numbers(text: str, valid: Range, option: str, count: int | None = None) -> list[float]:
    """Comma-separated numbers within ``valid`` (``count`` of them if given); ValueError with a
    message that names ``option``, the range and the count."""
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        values = None
    if values is None or (count is not None and len(values) != count) or \
            not all(v in valid for v in values):
        many = f"{count} " if count is not None else ""
        raise ValueError(f"{option} {quote(text)}: expected {many}comma-separated numbers, each "
                         f"{_range_text(valid, float)[2:]}")
    return values
