"""Golden digests of learning and walking: what modkit's commands compute, hashed, so that a
refactoring can show it changed none of it (issue 25).

    python benchmarks/golden.py --write digests.json   # before
    python benchmarks/golden.py --check digests.json   # after: lists every case that differs

Each case runs one command with ``--json`` into a temporary folder and hashes its JSON
documents (learning.json, summary.json, experiment.json, sweep.jsonl, reproduction.json) with
what varies from run to run left out: wall times, versions, paths and the folder's name.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import tempfile
from pathlib import Path

CASES = {
    "learn quadruped": ["learn", "quadruped", "--no-figures"],
    "learn hexapod_3dof amplitude 2": ["learn", "hexapod_3dof", "--amplitude", "2", "--no-figures"],
    "learn quadruped soft margin 50": ["learn", "quadruped", "--soft-margin", "50", "--cycles", "2",
                                       "--no-figures"],
    "run quadruped": ["run", "quadruped", "--duration", "20", "--no-video"],
    "run hexapod": ["run", "hexapod", "--duration", "20", "--no-video"],
    "run spine_quadruped": ["run", "spine_quadruped", "--duration", "20", "--no-video"],
    "run spine_quadruped hold-body": ["run", "spine_quadruped", "--duration", "20", "--no-video",
                                      "--hold-body"],
    "run quadruped_2cells seed 2": ["run", "quadruped_2cells", "--duration", "15", "--no-video",
                                    "--seed", "2"],
    "run hexapod heading 90": ["run", "hexapod", "--duration", "20", "--no-video", "--heading", "90"],
    "run quadruped turn left": ["run", "quadruped", "--duration", "15", "--no-video", "--turn", "left"],
    "run quadruped waypoints": ["run", "quadruped", "--duration", "20", "--no-video",
                                "--waypoints", "0.3,0;0.3,0.3"],
    "walk quadruped simple random": ["walk", "quadruped", "--coefficients", "simple", "--init",
                                     "random", "--seed", "3", "--duration", "15", "--no-video"],
    "walk hexapod fixed tripod": ["walk", "hexapod", "--fixed", "tripod", "--duration", "10",
                                  "--no-video"],
    "experiment amputate hexapod": ["experiment", "amputate", "hexapod", "--limbs", "R1", "--at", "10",
                                    "--duration", "20", "--workers", "2"],
    "experiment init quadruped": ["experiment", "init", "quadruped", "--runs", "2", "--phases", "trot",
                                  "--duration", "10", "--workers", "2"],
    "experiment sensor-loss spine_quadruped": ["experiment", "sensor-loss", "spine_quadruped",
                                               "--limbs", "L1", "--at", "5", "--duration", "12",
                                               "--workers", "2"],
    "sweep spine_quadruped": ["sweep", "designs/spine_quadruped.yaml", "--duration", "20",
                              "--workers", "2"],
    "sweep family": ["sweep", "designs/families/legged.yaml", "--set", "pairs=2,3", "--duration", "15",
                     "--workers", "2", "--seeds", "2"],
    "reproduce": ["reproduce", "--workers", "2"],
}
VARIES = {"wall_time", "versions", "wall", "wall_seconds", "folder", "output", "started", "finished",
          "key",  # a sweep run's key: it names the pipeline's revision too
          "format",  # a document's format version: its content is what is compared
          "swing_drive"}  # an experiment case's: derived from its command and the learned Jacobian
DOCUMENTS = ("learning.json", "summary.json", "experiment.json", "sweep.jsonl", "sweep.csv",
             "reproduction.json")


def _steady(value):
    """``value`` without what varies between two runs of one command."""
    if isinstance(value, dict):
        return {k: _steady(v) for k, v in sorted(value.items()) if k not in VARIES}
    if isinstance(value, list):
        return [_steady(v) for v in value]
    if isinstance(value, str) and ("/tmp" in value or value.startswith("/")):
        return Path(value).name
    return value


def _digest_of(folder: Path) -> dict[str, str]:
    out = {}
    for path in sorted(folder.rglob("*")):
        if path.name not in DOCUMENTS:
            continue
        if path.suffix == ".csv":
            rows = [line.split(",") for line in path.read_text().splitlines()]
            head = rows[0] if rows else []
            keep = [i for i, h in enumerate(head) if not any(v in h for v in ("wall", "folder", "key"))]
            text = "\n".join(",".join(r[i] for i in keep if i < len(r)) for r in rows)
        elif path.suffix == ".jsonl":
            text = "\n".join(json.dumps(_steady(json.loads(line)), sort_keys=True)
                             for line in path.read_text().splitlines() if line.strip())
        else:
            text = json.dumps(_steady(json.loads(path.read_text())), sort_keys=True)
        out[str(path.relative_to(folder))] = hashlib.sha256(text.encode()).hexdigest()[:16]
    return out


def run_case(name: str, argv: list[str]) -> dict[str, str]:
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "out"
        out = ["-o", str(target / "reproduction.md")] if argv[0] == "reproduce" else ["-o", str(target)]
        proc = subprocess.run([sys.executable, "-m", "modkit", *argv, *out, "-q"],
                              capture_output=True, text=True)
        digests = _digest_of(target) if target.exists() else {}
        digests["exit"] = str(proc.returncode)
        if proc.returncode not in (0, 1):
            digests["stderr"] = proc.stderr[-400:]
        return digests


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", type=Path)
    g.add_argument("--check", type=Path)
    p.add_argument("--only", nargs="*", default=None, help="case names to run")
    a = p.parse_args()
    cases = {k: v for k, v in CASES.items() if a.only is None or k in a.only}
    got = {}
    for name, argv in cases.items():
        got[name] = run_case(name, argv)
        print(f"{name}: {got[name]}", flush=True)
    if a.write:
        a.write.write_text(json.dumps(got, indent=1) + "\n")
        return 0
    want = json.loads(a.check.read_text())
    differ = [k for k in got if got[k] != want.get(k)]
    for k in differ:
        print(f"DIFFERS {k}:\n  was {want.get(k)}\n  now {got[k]}")
    print(f"{len(got) - len(differ)} of {len(got)} cases unchanged")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
