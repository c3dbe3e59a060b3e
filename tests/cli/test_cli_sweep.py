"""``modkit sweep``'s command line (modkit/cli/sweep.py): the subcommand ``register`` adds, the
``--set NAME=V1,V2`` grid read with every bad argument reported at once, and the executor that
``--workers``, ``--ray`` and ``--ray-address`` choose for ``sweep``, ``experiment`` and
``reproduce`` alike, Ray refused before any work when it cannot run."""

from __future__ import annotations

import argparse
import sys

import pytest

from modkit.cli.commands import parser
from modkit.cli.sweep import add_executor_options, cmd_sweep, executor_for, grid, register
from modkit.errors import DesignError
from modkit.io.options import TWITCH_CYCLES, WALK_SECONDS
from modkit.runs.executor import ExecutorError, ProcessExecutor, RayExecutor


def test_register_adds_sweep_with_its_options_and_the_parents():
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument("-q", "--quiet", action="store_true")
    top = argparse.ArgumentParser(prog="modkit")
    register(top.add_subparsers(dest="command"), [parent])
    args = top.parse_args(["sweep", "fam.yaml", "-q"])
    assert vars(args) == {"command": "sweep", "quiet": True, "design": "fam.yaml", "grid": [], "seeds": 1,
                          "duration": WALK_SECONDS, "cycles": TWITCH_CYCLES, "kind": "run",
                          "metric": "forward_speed", "output": None, "workers": None, "ray": False,
                          "ray_address": None, "func": cmd_sweep}
    args = top.parse_args(["sweep", "fam.yaml", "--set", "legs=4,6", "--set", "femur=beam_40",
                           "--seeds", "3", "--kind", "random", "--ray-address", "head:6379"])
    assert args.grid == ["legs=4,6", "femur=beam_40"] and args.seeds == 3 and args.kind == "random"
    assert args.ray_address == "head:6379" and args.ray is False  # implied, not set: executor_for
    with pytest.raises(SystemExit):
        top.parse_args(["sweep", "fam.yaml", "--kind", "walk"])
    with pytest.raises(SystemExit):
        top.parse_args(["sweep", "fam.yaml", "--seeds", "0"])


@pytest.mark.parametrize("argv", [["sweep", "fam.yaml"], ["experiment", "push", "quadruped"], ["reproduce"]])
def test_the_commands_of_many_walks_choose_their_executor_alike(argv):
    p = parser()
    args = p.parse_args(argv)
    assert (args.ray, args.ray_address, args.workers) == (False, None, None)
    local = executor_for(args)
    assert isinstance(local, ProcessExecutor) and local.workers >= 1
    three = executor_for(p.parse_args([*argv, "--workers", "3"]))
    assert isinstance(three, ProcessExecutor) and (three.workers, three.name) == (3, "3 processes")
    one = executor_for(p.parse_args([*argv, "--workers", "1"]))
    assert one.name == "1 process"
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    ray = executor_for(p.parse_args([*argv, "--ray", "--workers", "2"]))
    assert isinstance(ray, RayExecutor) and (ray.workers, ray.address, ray.name) == (2, None, "Ray (local)")
    ray.close()  # nothing was started: Ray starts with the first map


def test_ray_not_installed_is_refused_with_how_to_install_it(monkeypatch):
    args = parser().parse_args(["sweep", "fam.yaml", "--ray"])
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    with pytest.raises(ExecutorError) as info:
        executor_for(args)
    assert info.value.install == "pip install 'modkit[cluster]'" and info.value.install in str(info.value)
    assert isinstance(executor_for(parser().parse_args(["sweep", "fam.yaml"])), ProcessExecutor)


def test_a_ray_address_implies_ray_and_is_tried_before_any_work():
    pytest.importorskip("ray", reason="Ray is not installed: pip install 'modkit[cluster]'")
    args = parser().parse_args(["experiment", "push", "quadruped", "--ray-address", "127.0.0.1:1"])
    with pytest.raises(ExecutorError) as info:  # port 1: nothing listens, refused at once
        executor_for(args)
    assert info.value.address == "127.0.0.1:1"
    assert str(info.value).startswith("--ray-address 127.0.0.1:1: no Ray cluster answers there")


def test_add_executor_options_adds_only_the_two_ray_options():
    p = argparse.ArgumentParser()
    add_executor_options(p)
    assert sorted(a.dest for a in p._actions) == ["help", "ray", "ray_address"]
    assert p.parse_args(["--ray"]) == argparse.Namespace(ray=True, ray_address=None)
    assert p.parse_args(["--ray-address", "h:1"]).ray_address == "h:1"


def test_the_grid_is_each_names_values_as_typed_in_the_order_given():
    assert grid([]) == {}
    assert grid(["legs=4, 6 ,8", " femur = beam_40"]) == {"legs": ["4", "6", "8"], "femur": ["beam_40"]}
    assert list(grid(["b=1", "a=2"])) == ["b", "a"]


def test_every_bad_setting_is_reported_at_once_located_at_its_argument():
    with pytest.raises(DesignError) as info:
        grid(["legs", "legs=4", "legs=6", "x=", "=3", "femur=a,,b"])
    found = [(str(p.location), p.subject) for p in info.value.problems]
    assert found == [("--set legs", "legs"), ("--set legs=6", "legs"), ("--set x=", "x="),
                     ("--set =3", "=3"), ("--set femur=a,,b", "femur=a,,b")]
    messages = [p.message for p in info.value.problems]
    assert messages[0] == "expected NAME=VALUE[,VALUE...], as in --set legs=4,6,8, not 'legs'"
    assert messages[1] == "parameter 'legs' is set twice: give all its values in one --set legs=V1,V2,..."
    assert all(p.code == "bad-setting" and p.is_error for p in info.value.problems)
