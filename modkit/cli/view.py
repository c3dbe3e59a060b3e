"""``modkit view``: a design, or a run folder's replay, in the browser (:mod:`modkit.view`); and the
options ``modkit run --view`` shares with it."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from modkit.cli.common import compiled_robot
from modkit.cli.console import Console
from modkit.io import options as opt
from modkit.io.options import number


def add_view_options(s, live: bool) -> None:
    """``--host`` and ``--port``, and ``--speed`` (``--view-speed`` for a run shown live)."""
    s.add_argument("--host", default="localhost", metavar="HOST",
                   help="where the viewer listens: localhost (the default: this machine only), or "
                   "0.0.0.0 / :: / all for every interface (anyone who reaches the port sees it: "
                   "there is no password)")
    s.add_argument("--port", type=number(int, opt.PORT), default=0, metavar="P",
                   help="the viewer's port (default 0: the first free one from 8080)")
    if live:
        s.add_argument("--view-speed", type=number(float, opt.VIEW_SPEED), default=1.0, metavar="X",
                       help="with --view: show the run at X times real time (default 1; 0: as fast as "
                       "it steps); the run's results are the same either way")
    else:
        s.add_argument("--speed", type=number(float, opt.REPLAY_SPEED), default=1.0, metavar="X",
                       help="replay at X times real time (default 1)")
        s.add_argument("--paused", action="store_true", help="start the replay paused")
        s.add_argument("--walk", action="store_true",
                       help="start the replay at the walk (after the twitching)")
        s.add_argument("--open", action="store_true", help="open the address in this machine's web browser")
        s.add_argument("--loop", action="store_true", help="play the replay again from where it started, "
                       "again and again")
        s.add_argument("--no-labels", action="store_true", help="the marks without their text (the panel's "
                       "'labels' box shows it again)")


def add_view(sub, parents) -> None:
    """``modkit view``'s subparser."""
    s = sub.add_parser("view", parents=[*parents.with_parts, parents.family],
                       help="a design, or a run's replay, in the browser",
                       description="Serve TARGET on MuJoCo's web viewer until Ctrl-C: a design (a file, a "
                       "shipped name, or a folder `modkit compile` wrote) at its neutral pose, its "
                       "joints movable, or a run folder replayed (play, pause, speed, scrub): the limbs "
                       "labelled with their name and paper index, the servos marked by role, the load "
                       "cells, the forward arrow, each foot's stance, the twitching servo.")
    s.add_argument("target", metavar="TARGET",
                   help="design file, shipped design, compiled folder or run folder")
    add_view_options(s, live=False)
    s.set_defaults(func=cmd_view)


def cmd_view(args, out: Console) -> int:
    """Open TARGET (:mod:`modkit.view.target`) and serve it until the command is stopped."""
    from modkit.view.server import check_host
    from modkit.view.show import view
    from modkit.view.target import ViewTarget, is_folder_target, open_folder

    public = check_host(args.host)  # before anything is compiled
    path = Path(args.target)
    if is_folder_target(path):
        target = open_folder(path)
    else:
        args.design = args.target
        target = ViewTarget.of_compiled(compiled_robot(args))
    if target.no_replay:
        out.warning(f"{path}: no replay: {target.no_replay}; showing its model")

    # under --json the document alone on stdout: what the viewer prints (MuJoCo's banner and logs,
    # from Python and from C, on its own thread) goes to stderr while it serves
    stdout = os.fdopen(os.dup(1), "w") if args.json else None

    def ready(served) -> None:
        what = "replaying " + str(path) if target.replay is not None else target.title
        if stdout is not None:
            shown, sys.stdout = sys.stdout, stdout
            try:
                out.document({"url": served.url, "robot": target.title, "replay": target.replay is not None,
                              "public": public})
                stdout.flush()
            finally:
                sys.stdout = shown
        out.info(f"modkit view: {what} at {served.url} (Ctrl-C ends it)")
        sys.stdout.flush()  # the address now, also through a pipe
        if public:
            out.warning(every_interface(args.host))
        if args.open and not open_browser(served.url):
            out.warning(f"--open: no web browser found on this machine; open {served.url} in one")

    if stdout is not None:
        sys.stdout.flush()
        os.dup2(2, 1)
    try:
        view(target, host=args.host, port=args.port, speed=args.speed, paused=args.paused, at_walk=args.walk,
             loop=args.loop, labels=not args.no_labels, on_ready=ready, verbose=bool(args.verbose))
    finally:
        if stdout is not None:
            sys.stdout.flush()
            os.dup2(stdout.fileno(), 1)
            stdout.close()
    return 0


def open_browser(url: str) -> bool:
    """Open ``url`` in this machine's web browser (Python's ``webbrowser``); False when it has none."""
    import webbrowser

    try:
        return webbrowser.open(url)
    except webbrowser.Error:
        return False


def live_view(args, compiled, out: Console):
    """The context of ``modkit run --view``: the compiled robot served
    (:func:`modkit.view.show.watching`), and the watcher to hand the run (None without ``--view``)."""
    import contextlib

    if not getattr(args, "view", False):
        return contextlib.nullcontext(None)
    from modkit.view.server import check_host
    from modkit.view.show import watching

    public = check_host(args.host)

    @contextlib.contextmanager
    def shown():
        with watching(compiled, host=args.host, port=args.port, speed=args.view_speed,
                      verbose=bool(args.verbose)) as (served, live):
            out.info(f"modkit run --view: {compiled.name} at {served.url}, live until the run ends")
            if public:
                out.warning(every_interface(args.host))
            yield live

    return shown()


def every_interface(host: str) -> str:
    """The warning of a viewer that ``--host`` opened to every interface."""
    return (f"warning: --host {host}: the viewer listens on every interface, without a password: "
            "anyone who can reach this machine's port can watch and steer it")
