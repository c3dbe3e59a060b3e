"""The ``modkit`` argument parser: the option groups that commands share, and each command's
subparser. Building it loads no simulator (asking for ``--help`` stays quick)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from modkit._version import __version__
from modkit.cli.design_commands import cmd_compile, cmd_designs, cmd_parts, cmd_render, cmd_show, cmd_validate
from modkit.cli.options import add_cycles, add_duration, add_seed, add_workers
from modkit.cli.run_commands import cmd_experiment_entry, cmd_learn, cmd_reproduce, cmd_run, cmd_walk
from modkit.cli.view import add_view, add_view_options
from modkit.io import options as opt
from modkit.io.options import number

DESIGN = "design file, or the name of a shipped design (`modkit designs`)"  # a DESIGN argument's help


@dataclass(frozen=True)
class _Parents:
    """The option groups that commands share: ``-v``/``-q``/``--json``, ``--catalogue``,
    ``--force`` and ``--set``."""

    common: argparse.ArgumentParser
    catalogue: argparse.ArgumentParser
    writes: argparse.ArgumentParser
    family: argparse.ArgumentParser

    @property
    def with_parts(self) -> list[argparse.ArgumentParser]:
        """The common options and ``--catalogue``."""
        return [self.common, self.catalogue]


def _parents() -> _Parents:
    """The shared option groups, each an argparse parent parser."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="count", default=0, help="say more")
    common.add_argument("-q", "--quiet", action="store_true", help="print only errors")
    common.add_argument("--json", action="store_true", help="machine-readable output")
    catalogue = argparse.ArgumentParser(add_help=False)  # not reproduce's nor designs': shipped parts only
    catalogue.add_argument("--catalogue", metavar="DIR", help="part catalogue folder (default: "
                       "the shipped parts/)")
    writes = argparse.ArgumentParser(add_help=False)
    writes.add_argument("--force", action="store_true", help="write into the output folder even "
                        "if it holds files modkit did not write (they are kept)")
    family = argparse.ArgumentParser(add_help=False)
    family.add_argument("--set", dest="settings", action="append", default=[], metavar="NAME=VALUE",
                        help="a parameter of a design family (a design with 'parameters:'), "
                        "repeatable; the others take their defaults (docs/designing.md, section 10)")
    return _Parents(common, catalogue, writes, family)


def parser() -> argparse.ArgumentParser:
    """The ``modkit`` argument parser: the common options and every command's subparser."""
    p = argparse.ArgumentParser(prog="modkit", description="Author, compile and simulate modular "
                                "legged robots built from the Robotis Bioloid kit.")
    p.add_argument("--version", action="version", version=f"modkit {__version__}")
    parents = _parents()
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in (_add_design_commands, add_view, _add_learn, _add_walk_and_run, _add_many_walks,
                _add_catalogue_commands):
        add(sub, parents)
    return p


def _add_design_commands(sub, p: _Parents) -> None:
    """``compile``, ``render``, ``validate`` and ``show``."""
    s = sub.add_parser("compile", parents=[*p.with_parts, p.writes, p.family],
                       help="compile a design to URDF, MJCF, "
                       "meshes and maps.json", description="Validate DESIGN and write "
                       "<name>.urdf, <name>.xml (MuJoCo), meshes/ and maps.json into one folder.")
    s.add_argument("design", help=DESIGN)
    s.add_argument("-o", "--output", metavar="DIR", help="output folder (default models/<name>)")
    s.add_argument("--no-picture", action="store_true", help="skip the picture <name>.png "
                   "(see `modkit render`)")
    s.set_defaults(func=cmd_compile)
    s = sub.add_parser("render", parents=[*p.with_parts, p.family],
                       help="pictures of designs at their neutral pose",
                       description="Compile each DESIGN in memory and render its neutral pose "
                       "(perspective, top and side; limbs labelled with their name and paper index, "
                       "servos marked by role, load cells, the forward arrow) to a PNG.")
    s.add_argument("designs", nargs="+", metavar="DESIGN",
                   help="design file, or the name of a shipped design")
    s.add_argument("-o", "--output", metavar="FILE.png|DIR", help="the picture (one design), or a "
                   "folder for <name>.png each (default ./<name>.png); replaces only pictures "
                   "modkit rendered")
    s.set_defaults(func=cmd_render)
    s = sub.add_parser("validate", parents=[*p.with_parts, p.family], help="report every problem of designs",
                       description="Check designs completely, report every problem with its "
                       "location, and exit 1 if any has an error.")
    s.add_argument("designs", nargs="+", metavar="DESIGN",
                   help="design files, or names of shipped designs (`modkit designs`)")
    s.set_defaults(func=cmd_validate)
    s = sub.add_parser("show", parents=[*p.with_parts, p.family],
                       help="the limb/sensor map of a design as a table",
                       description="Compile DESIGN in memory and print its derived limb map.")
    s.add_argument("design", help=DESIGN)
    s.add_argument("-o", "--picture", metavar="FILE.png|DIR", help="also render the design's "
                   "picture (as `modkit render -o` does)")
    s.set_defaults(func=cmd_show)


def _add_learn(sub, p: _Parents) -> None:
    """``learn``."""
    s = sub.add_parser("learn", parents=[*p.with_parts, p.writes, p.family],
                       help="twitch in simulation and learn the "
                       "Jacobian, the limb assignment and the Tegotae matrix",
                       description="Compile DESIGN, twitch every servo in MuJoCo (paper III-B) and "
                       "write learning.json and figures.")
    s.add_argument("design", help=DESIGN)
    s.add_argument("-o", "--output", metavar="DIR", help="output folder (default runs/<name>-learn)")
    add_seed(s, "the sensor noise")
    add_cycles(s)
    s.add_argument("--amplitude", type=number(float, opt.AMPLITUDE), default=None, metavar="DEG",
                   help="twitch ramp amplitude, up to 45 (default 8.2, the robots' firmware: 20 "
                   "samples of 1.4 position units; the paper's text says 10)")
    s.add_argument("--soft-margin", type=number(int, opt.MARGIN), default=None, metavar="UNITS",
                   help="compliance margin, in AX-12A position units of 0.29 deg, of the servos "
                   "that are not twitching (default 2, the robots'; 50 is the paper's 15 deg)")
    s.add_argument("--no-figures", action="store_true", help="skip the figures")
    s.set_defaults(func=cmd_learn)


def _walk_options() -> argparse.ArgumentParser:
    """The options of ``walk`` and ``run``: duration, seed, output, video, body, direction."""
    walk_opts = argparse.ArgumentParser(add_help=False)
    add_duration(walk_opts)
    add_seed(walk_opts)
    walk_opts.add_argument("-o", "--output", metavar="DIR", help="run folder (default runs/<name>)")
    walk_opts.add_argument("--no-video", action="store_true", help="skip the MP4")
    walk_opts.add_argument("--view", action="store_true", help="watch the run in the browser as it runs "
                           "(MuJoCo's web viewer; see --view-speed, --host, --port); `modkit view "
                           "RUN_FOLDER` replays it afterwards")
    add_view_options(walk_opts, live=True)
    walk_opts.add_argument("--energy", action="store_true",
                           help="add up the servos' mechanical work at every physics step: the "
                           "summary gives the cost of transport (as modkit search measures it)")
    walk_opts.add_argument("--hold-body", action="store_true",
                           help="hold the body servos (a spine: servos of no limb) at 0 instead of "
                           "driving them from the limbs' phases with the learned coupling")
    direction = walk_opts.add_mutually_exclusive_group()
    direction.add_argument("--heading", type=number(float, opt.HEADING), metavar="DEG",
                           help="walk this way: degrees from the design's forward axis, "
                           "counter-clockwise seen from above (90: to the left); learned coefficients only")
    direction.add_argument("--turn", choices=("left", "right"),
                           help="turn in place; learned coefficients only")
    direction.add_argument("--waypoints", metavar="X,Y;X,Y;...",
                           help="walk through these points, metres forward and to the left of the "
                           "start, and end at the last (e.g. '1,0;1,1;0,1;0,0'); learned coefficients only")
    return walk_opts


def _add_walk_and_run(sub, p: _Parents) -> None:
    """``walk`` and ``run``."""
    walk_opts = _walk_options()
    s = sub.add_parser("walk", parents=[*p.with_parts, p.writes, p.family, walk_opts],
                       help="walk a design with the "
                       "Tegotae controller and report the gait", description="Walk DESIGN with the "
                       "generalized Tegotae controller (eq. 3-5) or a hard-coded gait, and write "
                       "summary.json, report.md, figures and walk.mp4 into the run folder.")
    s.add_argument("design", help=DESIGN)
    s.add_argument("--coefficients", default="learned", metavar="learned|simple|FILE",
                   help="learned by twitching now (default), simple Tegotae (eq. 1), or a JSON "
                   "file with 'k' such as a learning.json (and its 'body_coupling', which drives a spine)")
    s.add_argument("--init", default="zero", metavar="zero|random|trot|tripod|bipod|PHASES",
                   help="initial phases (PHASES: comma-separated radians, counter-clockwise limb order)")
    s.add_argument("--fixed", metavar="trot|tripod|bipod|PHASES",
                   help="hard-coded gait with these phase offsets and no feedback (the baseline)")
    s.set_defaults(func=cmd_walk)
    s = sub.add_parser("run", parents=[*p.with_parts, p.writes, p.family, walk_opts],
                       help="compile, learn and walk "
                       "with defaults: the main job", description="Compile DESIGN, learn by twitching, "
                       "walk it from phases 0 with the learned coefficients and report what emerged.")
    s.add_argument("design", help=DESIGN)
    s.set_defaults(func=cmd_run)


def _add_many_walks(sub, p: _Parents) -> None:
    """``experiment``, ``reproduce`` and ``sweep``: many walks, on local processes or Ray."""
    from modkit.cli.experiment import add_arguments

    s = sub.add_parser("experiment", parents=[*p.with_parts, p.writes, p.family],
                       help="robustness experiments: initial "
                       "phases, push, block, load, sensor loss, amputation, parameter sweep",
                       description="Learn once, then run the experiment's walks in parallel and "
                       "report the gait before and after each event.")
    add_arguments(s)
    s.set_defaults(func=cmd_experiment_entry)
    s = sub.add_parser("reproduce", parents=[p.common, p.writes], help="run the paper's experiments on the "
                       "shipped quadruped and hexapod and write docs/reproduction/reproduction.md",
                       description="Learn and walk the shipped quadruped and hexapod through the "
                       "paper's experiments (sections V-A and V-B), the walks in parallel, and write "
                       "FILE with the paper's numbers side by side, its raw results (.json) beside it "
                       "and its figures in figures/ (about 2 minutes).")
    s.add_argument("-o", "--output", default="docs/reproduction/reproduction.md", metavar="FILE",
                   help="the report to write (default docs/reproduction/reproduction.md)")
    add_workers(s)
    s.set_defaults(func=cmd_reproduce)
    from modkit.cli.sweep import add_executor_options
    from modkit.cli.sweep import register as register_sweep

    add_executor_options(s)  # reproduce's --ray, --ray-address
    register_sweep(sub, [*p.with_parts, p.writes])
    from modkit.cli.robot_commands import register as register_robot

    register_robot(sub, [*p.with_parts, p.writes, p.family])
    from modkit.cli.export_commands import register as register_export

    register_export(sub, [*p.with_parts, p.writes, p.family])
    from modkit.cli.search import register as register_search

    register_search(sub, [*p.with_parts, p.writes])


def _add_catalogue_commands(sub, p: _Parents) -> None:
    """``parts`` and ``designs``."""
    s = sub.add_parser("parts", parents=p.with_parts, help="the part catalogue and each part's ports",
                       description="List the part catalogue, or describe one part type.")
    s.add_argument("name", nargs="?", help="a part type to describe")
    s.set_defaults(func=cmd_parts)
    s = sub.add_parser("designs", parents=[p.common], help="the shipped designs",
                       description="List the designs shipped with modkit, by the name that every "
                       "command accepts in place of a design file, and their files.")
    s.set_defaults(func=cmd_designs)
