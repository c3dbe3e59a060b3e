"""Benchmark: wall time of compiling each shipped design, warm and in-process.

    python benchmarks/compile_time.py [--repeat 20]

Prints, per design, the median time from YAML text to every output in memory
(URDF, MJCF compiled by MuJoCo, meshes, maps), the time to write them, and the
time of each stage. Not a test: nothing here asserts on time.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import mujoco

import modkit
from modkit.assembly.limbs import derive_limb_map
from modkit.assembly.meshes import robot_meshes
from modkit.assembly.robot import assemble
from modkit.export.mjcf import build_spec
from modkit.export.overlap import find_overlaps
from modkit.export.urdf import build_urdf, urdf_xml
from modkit.shipped import shipped_designs


def median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    catalogue = modkit.load_catalogue()
    print(f"modkit {modkit.__version__}, MuJoCo {mujoco.__version__}; median of {args.repeat} warm runs")
    header = ("design", "total ms", "write ms", "parse", "assemble", "limbs", "overlap", "meshes",
              "spec", "mj compile", "urdf")
    print("  ".join(f"{h:>10}" for h in header))
    for name, path in shipped_designs().items():
        modkit.compile_design(path, catalogue)  # warm: catalogue, meshes and mass properties cached
        total = median_ms(lambda: modkit.compile_design(path, catalogue), args.repeat)
        compiled = modkit.compile_design(path, catalogue)
        with tempfile.TemporaryDirectory() as tmp:
            write = median_ms(lambda: compiled.write(Path(tmp) / name), args.repeat)
        design = modkit.load_design(path)
        robot = assemble(design, catalogue)
        meshes = robot_meshes(robot)
        spec, _ = build_spec(robot, meshes)
        stages = [
            median_ms(lambda: modkit.load_design(path), args.repeat),
            median_ms(lambda: assemble(design, catalogue), args.repeat),
            median_ms(lambda: derive_limb_map(robot), args.repeat),
            median_ms(lambda: find_overlaps(robot), args.repeat),
            median_ms(lambda: robot_meshes(robot), args.repeat),
            median_ms(lambda: build_spec(robot, meshes), args.repeat),
            median_ms(spec.compile, args.repeat),
            median_ms(lambda: urdf_xml(build_urdf(robot)), args.repeat),
        ]
        print("  ".join([f"{name:>10}", f"{total:10.1f}", f"{write:10.1f}"]
                        + [f"{s:10.1f}" for s in stages]))


if __name__ == "__main__":
    main()
