"""``modkit robot check|learn|walk|stop DESIGN --port PORT``: the design on its real servo bus
and load-cell chain, or on the emulated robot (``--port emulated``, modkit's MuJoCo model
behind an emulated bus and chain, seeded by ``--seed``). Each reads and checks its inputs,
opens the ports, hands the loop to :mod:`modkit.runs.robot_session` and says what came out;
whatever stops a session early recentres and releases the servos first, and ends in one
message and a non-zero exit. ``--dry-run`` prints, in hex, the packets the command would send
first (to servos at rest at their neutral positions) without opening a port.
"""

from __future__ import annotations

import argparse
import math
import signal
from pathlib import Path

from modkit.cli.console import Console
from modkit.signals import forget_stops

ACTIONS = ("check", "learn", "walk", "stop")
EMULATED = "emulated"
ROBOT_FILES = ("robot.json",)


def register(sub, parents: list[argparse.ArgumentParser]) -> None:
    """Add ``robot`` and its four actions to the command line's subparsers ``sub``."""
    from modkit.cli.options import add_cycles, add_duration, add_seed

    robot = sub.add_parser("robot", help="run a design on the real robot's servo bus and load-cell "
                           "chain (or the emulated robot)", description="Check, twitch and learn, walk "
                           "or stop the robot built from DESIGN, on its AX-12A bus and load-cell "
                           "chain; --port emulated runs the same loops on modkit's simulated robot.")
    actions = robot.add_subparsers(dest="action", required=True, metavar="ACTION")
    helps = {"check": "ping every servo and cell and print each servo's state",
             "learn": "twitch every servo and learn K (writes learning.json, as modkit learn)",
             "walk": "walk with the Tegotae controller at the control period",
             "stop": "recentre every servo and release its torque"}
    for action in ACTIONS:
        s = actions.add_parser(action, parents=parents, help=helps[action], description=helps[action] + ".")
        s.add_argument("design", help="design file, or the name of a shipped design")
        s.add_argument("--port", required=True, metavar="PORT|emulated",
                       help="the servos' serial device (U2D2 or USB2Dynamixel: /dev/ttyUSB0, COM3), "
                       "or 'emulated'")
        s.add_argument("--chain", metavar="PORT", help="the load cells' serial device (500 kbaud); "
                       "not needed with --port emulated")
        s.add_argument("--ids", metavar="NAME=ID,...|FILE", help="bus IDs of some servos (default: "
                       "1..n in the limb map's servo order, as `modkit show` lists them)")
        s.add_argument("--dry-run", action="store_true", help="print the packets that would be sent "
                       "(hex) without opening a port")
        s.add_argument("-o", "--output", metavar="DIR",
                       help="output folder (default runs/<name>-robot-<action>)")
        add_seed(s, "the emulated robot's sensor noise")
        s.add_argument("--pace", action="store_true", help="on the emulator, keep the loop to the wall "
                       "clock and count late ticks against it")
        if action == "learn":
            add_cycles(s)
            s.add_argument("--no-figures", action="store_true", help="skip the figures")
        if action == "walk":
            add_duration(s)
            s.add_argument("--coefficients", required=True, metavar="FILE",
                           help="a JSON file with 'k' and 'sigma', such as a learning.json")
        s.set_defaults(func=cmd_robot)


def _hardware(args, compiled, manifest, runtime):
    """(bus, chain port, ticks, emulated hardware or None, what to close) for ``--port``."""
    from modkit.robot.bus import ServoBus
    from modkit.runs import robot_session as rs

    if args.port == EMULATED:
        from modkit.runs.emulated_robot import emulated_port

        hw = emulated_port(compiled, manifest, args.seed, runtime)
        return ServoBus(hw.port), hw.chain, rs.SimulatedTicks(hw.robot, pace=args.pace), hw, []
    from modkit.robot.errors import RobotError

    if args.chain is None and args.action != "stop":
        raise RobotError(f"modkit robot {args.action} on {args.port} needs --chain PORT, the load cells' "
                         "serial device (500 kbaud)")
    rs.set_latency_timer(args.port)
    bus = ServoBus.open(args.port)
    chain = rs.open_chain(args.chain) if args.chain else None
    closes = [bus.close] + ([chain.close] if chain else [])
    return bus, chain, rs.RealTimeTicks(runtime.control_dt), None, closes


def cmd_robot(args, out: Console) -> int:
    """``modkit robot ACTION``: compile the design and its manifest, open the ports (or dry-run),
    run the action safely; write robot.json (and learning.json, robot-walk.json) into ``-o``."""
    from modkit.cli.common import compiled_robot
    from modkit.io.outputs import OutputFolder
    from modkit.robot.manifest import compile_manifest, parse_ids

    compiled = compiled_robot(args)
    manifest = compile_manifest(compiled.robot, compiled.limb_map, parse_ids(args.ids))
    coefficients = None
    if args.action == "walk":
        from modkit.runs.inputs import coefficient_file

        coefficients = coefficient_file(Path(args.coefficients), compiled)
    if args.dry_run:
        return _dry_run(args, out, compiled, manifest)
    out_dir = Path(args.output or Path("runs") / f"{compiled.name}-robot-{args.action}")
    writes = ROBOT_FILES + (("learning.json",) if args.action == "learn" else ())
    with OutputFolder.claim(out_dir, f"robot {args.action}", force=args.force, writes=writes) as folder:
        folder.write_json("robot.json", manifest.to_dict())
        return _session(args, out, compiled, manifest, coefficients, folder)


def _runtime(args):
    """The emulated plant's runtime (and the loop's period): learning's for learn, walking's else."""
    from modkit.runs.request import LearningSettings
    from modkit.sim.learning import learning_settings
    from modkit.sim.runtime import RuntimeSettings

    if args.action == "learn":
        settings = LearningSettings(args.cycles)
        return learning_settings(settings.protocol, args.seed), settings
    return RuntimeSettings(seed=args.seed), None


def _session(args, out: Console, compiled, manifest, coefficients, folder) -> int:
    """Open the ports, run the action made safe, say what came out."""
    import time

    from modkit.runs import robot_session as rs

    runtime, learning = _runtime(args)
    bus, chain, ticks, hw, closes = _hardware(args, compiled, manifest, runtime)
    link = rs.RobotLink(manifest, bus, chain, ticks)
    try:
        with rs.made_safe(link, args.action):
            doc: dict = {"action": args.action, "design": compiled.name, "port": args.port,
                         "folder": str(folder.path)}
            if args.action == "check":
                report = rs.check(link)
                _say_checked(out, report)
                doc |= {"servos": [vars(s) for s in report.servos], "chain_nodes": report.chain_nodes,
                        "forces": [list(map(float, f)) for f in report.forces]}
            elif args.action == "stop":
                link.recentre_and_release()
                out.info(f"{compiled.name}: every servo recentred and released")
                doc["released"] = True
            elif args.action == "learn":
                start = time.perf_counter()
                routine = rs.twitch(link, learning.protocol, learning.soft)
                result = rs.learning_result(compiled, routine, learning.protocol, args.seed,
                                            link.time, time.perf_counter() - start,
                                            {"port": args.port, "cycles": args.cycles})
                link.recentre_and_release()
                _say_learned(args, out, compiled, result, folder, link)
                doc |= {"k": result.k.tolist(), "sigma": result.sigma, "late_ticks": link.ticks.late}
            else:
                record = rs.walk(link, coefficients.k, coefficients.sigma, args.duration,
                                 body_coupling=coefficients.body_coupling)
                link.recentre_and_release()
                folder.write_json("robot-walk.json", record.to_dict(), finite=False)
                _say_walked(out, compiled, record, ticks)
                doc |= {"gait": None if record.gait is None else record.gait.notation,
                        "convergence_time": record.convergence_time, "late_ticks": record.late,
                        "ticks": len(record.times)}
            if args.json:
                out.document(doc)
        return 0
    except KeyboardInterrupt as exc:
        forget_stops()  # dealt with here: the robot was made safe, and the command says so
        signum = getattr(exc, "signum", signal.SIGINT)
        out.error(f"modkit robot {args.action}: interrupted ({signal.Signals(signum).name}); "
                  f"{getattr(exc, 'robot_safe', 'the servos were not driven')}")
        return 128 + int(signum)  # as modkit.cli.commands.EXIT_INTERRUPTED, as shells do
    finally:
        if hw is not None:
            from modkit.robot.emulator import control_table

            tables = {str(i): control_table(hw.robot, i) for i in manifest.ids}
            folder.write_json("emulated-servos.json", tables)  # what the session left the servos at
        for close in closes:
            close()


def _say_checked(out: Console, report) -> None:
    from modkit.report.tables import text_table

    rows = [[str(s.id), s.name, f"{s.position} ({math.degrees(s.angle):+.1f} deg)", f"{s.temperature}",
             f"{s.volts:.1f}", f"{100 * s.load:+.0f} %"] for s in report.servos]
    out.info(text_table(rows, ["ID", "servo", "position", "deg C", "V", "load"]))
    out.info(f"chain: {report.chain_nodes} nodes answered; forces (N, tared): "
             + "; ".join(" ".join(f"{v:+.2f}" for v in f) for f in report.forces))


def _say_learned(args, out: Console, compiled, result, folder, link) -> None:
    from modkit.report.figures import foot_layout, write_learning

    paths = write_learning(result, folder, figures=not args.no_figures, feet=foot_layout(compiled))
    out.info(f"{compiled.name}: twitched {len(result.motors)} servos for {result.simulated_time:.0f} s on "
             f"{args.port}; sigma {result.sigma:.3g}; {link.ticks.late} late ticks")
    out.info("K (rows and columns: " + " ".join(result.limbs) + "):")
    for label, row in zip(result.limbs, result.k):
        out.info(f"  {label:>3} " + " ".join(f"{x:+.2f}" for x in row))
    out.info(f"written: {folder.path}/ ({', '.join(p.name for p in paths)}, robot.json)")


def _say_walked(out: Console, compiled, record, ticks) -> None:
    gait = "no gait" if record.gait is None else record.gait.notation
    conv = ("never converged" if record.convergence_time is None
            else f"converged at {record.convergence_time:.1f} s")
    out.info(f"{compiled.name}: walked {record.times[-1]:.1f} s, gait {gait}, {conv}; {record.late} of "
             f"{len(record.times)} ticks late; work per tick {1000 * record.work.mean():.2f} ms mean, "
             f"{1000 * record.work.max():.2f} ms max")


def _dry_run(args, out: Console, compiled, manifest) -> int:
    """Print the packets the action would send first, to servos at rest at their neutral
    positions, without opening a port: check's pings and reads, stop's recentring and release,
    learn's and walk's set-up and first tick, then their stop."""
    from modkit.runs import robot_session as rs

    lines = list(rs.dry_run(manifest, args.action))
    for line in lines:
        out.info(line)
    if args.json:
        out.document({"action": args.action, "design": compiled.name, "dry_run": lines})
    return 0
