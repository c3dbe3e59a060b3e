"""The options that several commands share, each declared here once with its range
(:mod:`modkit.io.options`) and its default (the settings dataclasses', from the same module):
``--seed``, ``--duration``, ``--cycles``, ``--workers``."""

from __future__ import annotations

import argparse

from modkit.io import options as opt
from modkit.io.options import number


def add_seed(s: argparse.ArgumentParser, fixes: str = "every random choice") -> None:
    """``--seed N``: what it fixes, said in ``fixes``."""
    s.add_argument("--seed", type=number(int, opt.SEED), default=opt.DEFAULT_SEED,
                   help=f"fixes {fixes} (default {opt.DEFAULT_SEED})")


def add_duration(s: argparse.ArgumentParser, per: str = "") -> None:
    """``--duration S``, seconds of walking (``per``: "per walk", "per run")."""
    s.add_argument("--duration", type=number(float, opt.DURATION), default=opt.WALK_SECONDS,
                   help=f"seconds of walking{' ' + per if per else ''}, {opt.DURATION.low:g}-"
                   f"{opt.DURATION.high:g} (default {opt.WALK_SECONDS:g})")


def add_cycles(s: argparse.ArgumentParser) -> None:
    """``--cycles N``, twitch cycles per direction."""
    s.add_argument("--cycles", type=number(int, opt.CYCLES), default=opt.TWITCH_CYCLES,
                   help=f"twitch cycles per direction, {opt.CYCLES.low}-{opt.CYCLES.high} "
                   f"(default {opt.TWITCH_CYCLES})")


def add_workers(s: argparse.ArgumentParser, what: str = "processes (default: every core)") -> None:
    """``--workers N``: how many run at once (``what`` says of what)."""
    s.add_argument("--workers", type=number(int, opt.WORKERS), default=None, help=what)
