"""Time revolve2's MuJoCo simulation of its spider robot, for comparison with modkit.

This script is standalone: it does not import modkit, and it runs only under
a Python that has revolve2 installed. revolve2 is never a dependency of
modkit; install it in a virtualenv of its own, for example::

    python3 -m venv /opt/revolve2-venv
    /opt/revolve2-venv/bin/pip install revolve2-modular-robot-simulation==1.2.4 \
        revolve2-mujoco-simulator==1.2.4 revolve2-standards==1.2.4 \
        revolve2-modular-robot==1.2.4 revolve2-simulation==1.2.4

and run it from the project root with that venv's python::

    /opt/revolve2-venv/bin/python benchmarks/revolve2_spider.py [--duration 60] [--repeat 5]
    time /opt/revolve2-venv/bin/python benchmarks/revolve2_spider.py --whole-process

What it measures (wall-clock seconds, each the median of ``--repeat`` runs):

``simulate``
    one ``simulate_scenes`` call: revolve2's standard spider body
    (``revolve2.standards.modular_robots_v2.spider_v2``, 8 active hinges) with
    a seeded random CPG brain (``BrainCpgNetworkNeighborRandom``) on flat
    terrain, ``LocalSimulator(headless=True, num_simulators=1)``, with the CI
    group's standard batch parameters (``make_standard_batch_parameters``:
    physics timestep 1 ms, control at 20 Hz, state sampling at 5 Hz) for
    ``--duration`` simulated seconds. This includes building the MuJoCo model.
``to_model``
    converting the robot scene to a ``mujoco.MjModel`` as ``simulate_scenes``
    does: ``ModularRobotScene.to_simulation_scene`` and then
    ``scene_to_model`` from ``revolve2.simulators.mujoco_simulator._scene_to_model``
    (revolve2's own, non-public, converter). Warm: timed after a first call.
``bare``
    plain ``mujoco.mj_step`` in a Python loop on that same MjModel, for as
    many physics steps as the simulation takes, with constant (zero) controls;
    each repeat runs ``simulate`` then ``bare``, so both see the same load.

``simulate_over_bare`` is ``simulate / bare``; ``loop_over_bare`` is
``(simulate - to_model) / bare``, revolve2's stepping loop (controller,
sampling) against bare stepping.

``--whole-process`` does one import and one (cold) simulation and exits, so
that the caller can time the whole process (for example with ``time``); its
JSON gives that single run's ``simulate``, the import time, and the time from
the top of this script to the end (``script``), leaving ``to_model`` and
``bare`` out. The interpreter's own start-up is only seen by the caller.

The output is one JSON object on stdout; it includes the 1-minute load
average before and after, since other work on the machine skews the times.
"""

import time

_T0 = time.perf_counter()

import argparse  # noqa: E402
import contextlib  # noqa: E402
import importlib.metadata  # noqa: E402
import json  # noqa: E402
import os  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import warnings  # noqa: E402


def _import_revolve2():
    """Import what this script uses from revolve2, or exit with a clear message."""
    try:
        # revolve2/dm_control may print to stdout on import: keep stdout for the JSON. And glfw
        # (imported for revolve2's viewers, unused headless) warns when there is no X display.
        with contextlib.redirect_stdout(sys.stderr), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import mujoco
            import numpy as np
            from revolve2.modular_robot import ModularRobot
            from revolve2.modular_robot.brain.cpg import BrainCpgNetworkNeighborRandom
            from revolve2.modular_robot_simulation import ModularRobotScene, simulate_scenes
            from revolve2.simulators.mujoco_simulator import LocalSimulator
            from revolve2.simulators.mujoco_simulator._scene_to_model import scene_to_model
            from revolve2.standards import modular_robots_v1, modular_robots_v2, terrains
            from revolve2.standards.simulation_parameters import make_standard_batch_parameters
    except ImportError as exc:
        sys.exit(f"revolve2 is not installed in this Python: see the module docstring ({exc})")
    return argparse.Namespace(
        mujoco=mujoco,
        np=np,
        ModularRobot=ModularRobot,
        BrainCpgNetworkNeighborRandom=BrainCpgNetworkNeighborRandom,
        ModularRobotScene=ModularRobotScene,
        simulate_scenes=simulate_scenes,
        LocalSimulator=LocalSimulator,
        scene_to_model=scene_to_model,
        modular_robots_v1=modular_robots_v1,
        modular_robots_v2=modular_robots_v2,
        terrains=terrains,
        make_standard_batch_parameters=make_standard_batch_parameters,
    )


def main() -> None:
    parser = argparse.ArgumentParser(
        description="Time revolve2's MuJoCo simulation of its spider robot (see the module docstring)."
    )
    parser.add_argument(
        "--duration",
        type=int,
        default=60,
        help="simulated seconds per run (revolve2 takes an integer; default 60)",
    )
    parser.add_argument(
        "--repeat",
        type=int,
        default=5,
        help="runs per measurement; each reported time is their median (default 5)",
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the CPG brain's random weights (default 0)"
    )
    parser.add_argument(
        "--body",
        choices=["v1", "v2"],
        default="v2",
        help="revolve2's spider_v1 or spider_v2 body (default v2)",
    )
    parser.add_argument(
        "--whole-process",
        action="store_true",
        help="one import and one simulation only, for timing the whole process from outside",
    )
    args = parser.parse_args()

    r = _import_revolve2()
    t_import = time.perf_counter() - _T0
    mujoco, np = r.mujoco, r.np

    params = r.make_standard_batch_parameters(simulation_time=args.duration)
    spider = r.modular_robots_v2.spider_v2 if args.body == "v2" else r.modular_robots_v1.spider_v1

    def make_scene():
        body = spider()
        brain = r.BrainCpgNetworkNeighborRandom(body=body, rng=np.random.default_rng(args.seed))
        scene = r.ModularRobotScene(terrain=r.terrains.flat())
        scene.add_robot(r.ModularRobot(body, brain))
        return scene

    def simulate():
        scene = make_scene()
        simulator = r.LocalSimulator(headless=True, num_simulators=1)
        t = time.perf_counter()
        states = r.simulate_scenes(simulator=simulator, batch_parameters=params, scenes=scene)
        return time.perf_counter() - t, states

    def to_model(scene):
        t = time.perf_counter()
        sim_scene, _ = scene.to_simulation_scene()
        model, _ = r.scene_to_model(sim_scene, params.simulation_timestep, cast_shadows=False, fast_sim=False)
        return time.perf_counter() - t, model

    result = {
        "revolve2": importlib.metadata.version("revolve2-modular-robot-simulation"),
        "mujoco": mujoco.__version__,
        "body": f"spider_{args.body}",
        "brain": "BrainCpgNetworkNeighborRandom",
        "seed": args.seed,
        "simulated_s": args.duration,
        "timestep_s": params.simulation_timestep,
        "control_hz": params.control_frequency,
        "sampling_hz": params.sampling_frequency,
        "loadavg_1min_before": os.getloadavg()[0],
    }

    if args.whole_process:
        sim_s, states = simulate()
        result.update(
            mode="whole-process",
            repeat=1,
            simulate=sim_s,
            import_s=t_import,
            samples=len(states),
            script=time.perf_counter() - _T0,
            loadavg_1min_after=os.getloadavg()[0],
        )
        print(json.dumps(result))
        return

    _, model = to_model(make_scene())  # first call, not timed: dm_control's parser warms up
    to_model_s = statistics.median(to_model(make_scene())[0] for _ in range(args.repeat))
    result["integrator"] = mujoco.mjtIntegrator(model.opt.integrator).name
    result["hinges"] = int(np.sum(model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE))

    # As many steps as revolve2's loop `while data.time < simulation_time: mj_step`.
    n_steps, t_sim = 0, 0.0
    while t_sim < args.duration:
        t_sim += model.opt.timestep
        n_steps += 1

    def bare():
        data = mujoco.MjData(model)
        data.ctrl[:] = 0.0
        mujoco.mj_forward(model, data)
        t = time.perf_counter()
        for _ in range(n_steps):
            mujoco.mj_step(model, data)
        elapsed = time.perf_counter() - t
        assert data.time >= args.duration, (data.time, n_steps)
        return elapsed

    # Interleaved, so that both see the same machine load.
    sims, bares = [], []
    for _ in range(args.repeat):
        sims.append(simulate())
        bares.append(bare())
    simulate_s = statistics.median(t for t, _ in sims)
    bare_s = statistics.median(bares)
    samples = len(sims[0][1])

    result.update(
        mode="repeat",
        repeat=args.repeat,
        physics_steps=n_steps,
        samples=samples,
        simulate=simulate_s,
        to_model=to_model_s,
        bare=bare_s,
        simulate_over_bare=simulate_s / bare_s,
        loop_over_bare=(simulate_s - to_model_s) / bare_s,
        real_time_factor=args.duration / simulate_s,
        import_s=t_import,
        loadavg_1min_after=os.getloadavg()[0],
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
