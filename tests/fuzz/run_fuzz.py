#!/usr/bin/env python
"""Fuzz ``modkit compile`` with seeded mutants of the shipped designs, a design family (and its
``--set`` values) and the part catalogue.

    python tests/fuzz/run_fuzz.py --cases 2000 --seed 0 --workers 2
    python tests/fuzz/run_fuzz.py --only 17 --seed 0 -v          # one case, in full
    python tests/fuzz/run_fuzz.py --cases 2000 --keep /tmp/bad   # save the violating mutants

Prints the count of each outcome class, the slowest cases, and for each violating class
its signatures (probable root causes) with a few reproducible examples; exits 1 if any case
violates the property (compile, or fail with located messages; never a traceback, a hang, a
write outside the output folder or a partial output), 3 if modkit cannot even be imported.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # tests/, for 'fuzz'

from fuzz import harness, mutate  # noqa: E402


def parse_cases(text: str) -> list[int]:
    out = []
    for piece in text.split(","):
        if "-" in piece.strip()[1:]:
            a, b = piece.split("-", 1)
            out += range(int(a), int(b) + 1)
        elif piece.strip():
            out.append(int(piece))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", type=int, default=2000, help="how many cases (default 2000)")
    p.add_argument("--start", type=int, default=0, help="first case index (default 0)")
    p.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    p.add_argument("--only", metavar="I[,J,K-L]", help="run just these case indices")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--timeout", type=float, default=20.0, help="seconds per case (default 20)")
    p.add_argument("--mem-gib", type=float, default=3.0, help="address-space limit per worker")
    p.add_argument("--manifest", choices=("auto", "required", "optional"), default="auto",
                   help="require modkit-manifest.json in a compile output (auto: when the "
                   "source tree has modkit's output folders, modkit/io/outputs.py)")
    p.add_argument("--source", default=str(harness.REPO),
                   help="the source tree to fuzz (its modkit, designs/, parts/); default this one")
    p.add_argument("--keep", metavar="DIR", help="save each violating mutant's files here")
    p.add_argument("--examples", type=int, default=3, help="examples per signature (default 3)")
    p.add_argument("--json", metavar="FILE", help="write every case's record here")
    p.add_argument("--list-ops", action="store_true", help="list the mutation operators and exit")
    p.add_argument("--show", action="store_true", help="print the mutants' files, do not run them")
    p.add_argument("-v", "--verbose", action="store_true", help="every case's record in full")
    args = p.parse_args(argv)

    if args.list_ops:
        print(mutate.list_operators())
        return 0
    cases = parse_cases(args.only) if args.only else list(range(args.start, args.start + args.cases))
    source = str(Path(args.source).resolve())
    if args.show:
        for i in cases:
            m = mutate.make_mutant(args.seed, i, source)
            print(f"# case {i}: {m.describe(10_000)}")
            for setting in m.settings:
                print(f"# --set {setting[:200]!r}")
            print(m.design_bytes[:4000].decode("utf-8", "backslashreplace"))
            for name, data in m.parts.items():
                print(f"# part file {name}:", "(deleted)" if data is None else "")
                if data is not None:
                    print(data[:4000].decode("utf-8", "backslashreplace"))
            for s in m.special:
                print(f"# catalogue entry: {s[0]} {s[1]!r} {str(s[2])[:80]}")
        return 0
    require = {"auto": any((Path(source) / "modkit" / p).exists()
                           for p in ("io/outputs.py", "outputs.py")),
               "required": True, "optional": False}[args.manifest]
    cfg = harness.Config(seed=args.seed, timeout=args.timeout, mem_bytes=int(args.mem_gib * (1 << 30)),
                         require_manifest=require, source=source)

    def progress(rec, done, total):
        if args.verbose:
            print(harness.format_record(rec) + "\n", flush=True)
        elif done % 100 == 0 or done == total:
            print(f"  {done}/{total} ...", file=sys.stderr, flush=True)

    try:
        result = harness.run(cases, cfg, workers=args.workers, progress=progress,
                             keep=Path(args.keep) if args.keep else None)
    except harness.ModkitImportError as exc:
        print(f"cannot run: {exc}", file=sys.stderr)
        return 3
    print(harness.format_counts(result))
    print(harness.format_slowest(result))
    if result.violations:
        print(harness.format_violations(result, args.examples))
    if args.json:
        Path(args.json).write_text(json.dumps(result.records, indent=1, default=str) + "\n")
    if args.keep and result.violations:
        print(f"violating mutants saved in {os.path.abspath(args.keep)}/")
    return 1 if result.violations else 0


if __name__ == "__main__":
    sys.exit(main())
