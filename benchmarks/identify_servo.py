"""Identify modkit's AX-12A model from the real servo's recordings (issue 26, item 2).

The recordings are those the paper's first author published (``matdujany/master_project``,
``matlab/single_motor_trials/``). Extract them into one folder, e.g. from a clone or a bare
mirror of that repository::

    R=master_project.git  # the repository's git directory
    P=matlab/single_motor_trials
    mkdir -p recordings
    for i in $(seq 1 10); do
      git -C $R show HEAD:$P/motor_parms_tst_1motor/data_motorparms_$i.mat > recordings/data_motorparms_$i.mat
    done
    for f in $(git -C $R ls-tree --name-only HEAD $P/simple_twitch_exp/ | grep '\\.mat$'); do
      git -C $R show HEAD:$f > recordings/$(basename $f)
    done

    python benchmarks/identify_servo.py --recordings recordings --markdown

**What the recordings are.** Despite the comment copied into the recording script
(``recording_openCM_motorparams_effect.m``: "a sine whose frequency rises"), the ten files
``data_motorparms_*.mat`` hold two position steps: from rest near 512 to 300 at about 5 s and to
700 at about 10 s, position read at about 1.9 kHz, present load every ~130 ms (held between
reads). The goal was not recorded: the levels 512, 300, 700 are an estimate (the margin-1
recordings settle at 299-300 and 698-700), and each step is put at the recorded onset of the move
(:func:`modkit.sim.servo_identification.step_goal`). What the horn drove is not documented:
the fit's armature is the effective inertia of whatever it was. Load readings above 1023 in
magnitude (a few, e.g. 1111) are outside the AX-12A's range and are left out.

Fitted on slopes 16, 32, 64 (margin 1) and margin 25 (slope 32); predicted: slopes 4, 8, 128 and
margins 5, 10, 50. The fit covers the middle of both sweeps, so that the held-out ones test both
extrapolation (slope 4 and 8 stiffer, 128 softer: the robots' soft setting; margin 50: the
paper's soft margin) and interpolation (margins 5, 10). The position alone is fitted (the load,
read every 130 ms, and of uncertain timing within its hold, is the independent check);
``--load-weight 1`` fits it too.

Writes the figure (``--figure``, default ``docs/figures/servo_identification.png``) and the
identified parameters as JSON beside it (``--json``); prints the tables (``--markdown``: as
markdown). With the half-robot twitch files in the folder (``pos_halfrobot_*.mat``,
``load_halfrobot_*.mat``) it also measures how far the compliant servos gave way.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from modkit.catalogue.parts import load_catalogue  # noqa: E402
from modkit.controller.servo import ComplianceSetting  # noqa: E402
from modkit.sim import servo_identification as si  # noqa: E402

CENTRE = 512  # position units: the goal before the first step
LEVELS = (512, 300, 700)  # position units: estimate, from the margin-1 recordings' rest positions
FIT_ON = (ComplianceSetting(1, 16, 16), ComplianceSetting(1, 32, 32), ComplianceSetting(1, 64, 64),
          ComplianceSetting(25, 32, 32))
HALF_ROBOT_COMPLIANT = ComplianceSetting(50, 1, 1)  # the files' parms: compliant margin/slope/punch
TWITCH_BLOCK = 8.0  # s: each motor's turn in the half-robot files (M1 0-8 s, M2 8-16 s, ...)


def read_step_recording(path: Path, servo) -> si.ServoRecording:
    """One ``data_motorparms_*.mat`` as a :class:`ServoRecording` (goal reconstructed)."""
    from scipy.io import loadmat

    data = loadmat(str(path), squeeze_me=True, struct_as_record=False)
    missing = [k for k in ("time_ms", "motor_position", "motor_load", "motor_params") if k not in data]
    if missing:
        raise si.RecordingError(path.name, (f"has no {', '.join(missing)} (not a motor-parameter "
                                            "recording of matdujany/master_project)",))
    res, stall = servo.resolution.value, servo.stall_torque.value
    time = np.asarray(data["time_ms"], dtype=float) / 1000.0
    position = (np.asarray(data["motor_position"], dtype=float) - CENTRE) * res
    raw = np.asarray(data["motor_load"], dtype=float)
    load = np.where(np.abs(raw) > 1023, np.nan, raw / 1023.0 * stall)  # 0.1 % of the maximum torque
    p = data["motor_params"]
    compliance = ComplianceSetting(int(p.compliance_margin), int(p.compliance_slope), int(p.punch))
    goal = si.step_goal(time, position, [(level - CENTRE) * res for level in LEVELS], res, path.name)
    return si.ServoRecording(path.stem, time, goal, position, load, compliance)


def label(c: ComplianceSetting) -> str:
    return f"margin {c.margin}, slope {c.slope}, punch {c.punch}"


def evaluate(recordings, parameters, servo) -> dict:
    """Recording name -> (its :class:`Agreement`, the bench's response) under ``parameters``."""
    out = {}
    for r in recordings:
        response = si.simulate(r, parameters, servo)
        out[r.name] = (si.agreement(r, response), response)
    return out


def tables(recordings, fitted: set, catalogue_eval: dict, identified_eval: dict, params: dict,
           markdown: bool) -> str:
    """The parameter table and the per-setting table of errors, as text (markdown or plain)."""
    rows = [("parameter", "catalogue", "identified")]
    for name in ("armature", "damping", "frictionloss", "load_friction", "bias_torque"):
        rows.append((name, *(f"{getattr(params[k], name):.4g}" for k in ("catalogue", "identified"))))
    first = _render(rows, markdown)
    rows = [("setting", "role", "position RMS (deg), catalogue", "identified", "load r, catalogue",
             "identified", "load RMS (N m), identified", "load readings")]
    order = sorted(recordings, key=lambda r: (r.compliance.margin != 1, r.compliance.slope,
                                              r.compliance.margin))
    for r in order:
        a, b = catalogue_eval[r.name][0], identified_eval[r.name][0]
        rows.append((label(r.compliance), "fit" if r.name in fitted else "held out", f"{a.position_rms:.2f}",
                     f"{b.position_rms:.2f}", f"{a.load_correlation:.2f}", f"{b.load_correlation:.2f}",
                     f"{b.load_rms:.3f}", str(b.readings)))
    return first + "\n\n" + _render(rows, markdown)


def _render(rows, markdown: bool) -> str:
    if markdown:
        lines = ["| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows[1:]])
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows)


def figure(path: Path, held_out, evaluations: dict, servo) -> None:
    """Recorded against simulated position and load of the held-out settings, both steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(held_out), 4, figsize=(16, 2.3 * len(held_out)), squeeze=False)
    for row, r in zip(axes, held_out):
        response = evaluations["identified"][r.name][1]
        cat = evaluations["catalogue"][r.name][1]
        for k, change in enumerate(r.goal_changes()[:2]):
            s = (r.time > r.time[change] - 0.1) & (r.time < r.time[change] + 0.6)
            t = r.time[s] - r.time[change]
            ax, lx = row[2 * k], row[2 * k + 1]
            ax.plot(t, np.degrees(r.position[s]), "k", lw=1.2, label="recorded")
            ax.plot(t, np.degrees(response.position[s]), "r", lw=1.0, label="identified")
            ax.plot(t, np.degrees(cat.position[s]), "b--", lw=0.8, label="catalogue")
            ax.plot(t, np.degrees(r.goal[s]), "k:", lw=0.6)
            lx.step(t, r.load[s], "k", lw=1.2, where="post", label="recorded")
            lx.plot(t, response.load[s], "r", lw=1.0, label="identified (net torque)")
            ax.set_title(f"{label(r.compliance)}: position (deg)", fontsize=8)
            lx.set_title("present load (N m)", fontsize=8)
            for a in (ax, lx):
                a.tick_params(labelsize=7)
                a.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].legend(fontsize=7)
    for a in axes[-1]:
        a.set_xlabel("s from the onset", fontsize=8)
    fig.suptitle("AX-12A steps held out of the fit: recorded, identified model, catalogue model", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def half_robot(folder: Path) -> list[tuple]:
    """Per half-robot file: for each motor's 8 s turn, how far (98th percentile of |position -
    512|, deg) the twitching motor and the others moved, or (load files) the others' median |load|
    (N m). (file, twitching motor, its value, others' values)."""
    from scipy.io import loadmat

    rows = []
    for path in sorted(folder.glob("*_halfrobot_*.mat")):
        data = loadmat(str(path), squeeze_me=True, struct_as_record=False)
        if "motor_signals" not in data:
            continue  # the progressive-twitch files: another layout, no compliance recorded
        signals, time = np.asarray(data["motor_signals"], dtype=float), np.asarray(data["time_ms"]) / 1000.0
        turn = (time // TWITCH_BLOCK).astype(int) % len(signals)
        is_load = path.name.startswith("load")
        for m in range(len(signals)):
            seg = turn == m
            if is_load:
                values = [np.median(np.abs(signals[o, seg])) / 1023 * 1.5 for o in range(len(signals))]
            else:
                values = [np.percentile(np.abs(signals[o, seg] - CENTRE), 98) * 0.293
                          for o in range(len(signals))]
            rows.append((path.stem, m + 1, values[m], [v for o, v in enumerate(values) if o != m]))
    return rows


def held_servo_prediction(servo, parameters: si.ServoParameters) -> list[tuple[float, float]]:
    """modkit's compliant servo (the half robot's margin 50, slope 1, punch 1) at rest, under a
    constant external torque for 1 s: (torque N m, how far it gave way, deg)."""
    out = []
    time = np.arange(0.0, 1.0, 0.001)
    for torque in (0.5, 1.0, 1.5, 3.0):
        torque *= parameters.frictionloss
        rec = si.ServoRecording("held", time, np.zeros_like(time), np.zeros_like(time), np.zeros_like(time),
                                HALF_ROBOT_COMPLIANT)
        response = si.simulate(rec, replace(parameters, bias_torque=torque), servo, lead=False)
        out.append((torque, math.degrees(abs(response.position[-1]))))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--recordings", type=Path, required=True, help="folder of the extracted .mat files")
    parser.add_argument("--figure", type=Path, default=Path("docs/figures/servo_identification.png"))
    parser.add_argument("--json", type=Path, default=None, help="default: the figure's path, .json")
    parser.add_argument("--markdown", action="store_true", help="print the tables as markdown")
    parser.add_argument("--load-weight", type=float, default=0.0, help="weight of the load in the fit")
    args = parser.parse_args(argv)
    servo = load_catalogue()["ax12a"].servo
    paths = sorted(args.recordings.glob("data_motorparms_*.mat"), key=lambda p: int(p.stem.rsplit("_", 1)[1]))
    if not paths:
        print(f"no data_motorparms_*.mat in {args.recordings}: extract them first (see --help)",
              file=sys.stderr)
        return 2
    recordings = [read_step_recording(p, servo) for p in paths]
    train = [r for r in recordings if r.compliance in FIT_ON]
    held_out = [r for r in recordings if r.compliance not in FIT_ON]
    catalogue = si.ServoParameters.from_catalogue(servo)
    result = si.fit(train, servo, catalogue, load_weight=args.load_weight)
    params = {"catalogue": catalogue, "identified": result.parameters}
    evaluations = {k: evaluate(recordings, p, servo) for k, p in params.items()}
    print(tables(recordings, {r.name for r in train}, evaluations["catalogue"], evaluations["identified"],
                 params, args.markdown))
    print(f"\nfit: {result.evaluations} evaluations, {result.message}")
    figure(args.figure, held_out, evaluations, servo)
    document = {"identified": asdict(result.parameters), "catalogue": asdict(catalogue),
                "fitted_on": [label(r.compliance) for r in train], "free": list(result.free),
                "cost": result.cost, "converged": result.converged,
                "agreement": {label(r.compliance): asdict(evaluations["identified"][r.name][0])
                              for r in recordings}}
    json_path = args.json or args.figure.with_suffix(".json")
    json_path.write_text(json.dumps(document, indent=2, default=float) + "\n")
    print(f"wrote {args.figure} and {json_path}")
    _print_half_robot(args.recordings, servo, result.parameters)
    return 0


def _print_half_robot(folder: Path, servo, parameters: si.ServoParameters) -> None:
    rows = half_robot(folder)
    if not rows:
        return
    print("\nhalf robot (compliant servos margin 50, slope 1, punch 1): per motor's turn, the twitching "
          "motor's and the others' 98th-percentile displacement (deg) or median |load| (N m)")
    for name, motor, own, others in rows:
        print(f"  {name:22s} M{motor} twitches {own:5.2f}; others " + ", ".join(f"{v:.2f}" for v in others))
    print("modkit's compliant servo (margin 50 = 14.7 deg of dead band) under a constant torque, 1 s:")
    for torque, moved in held_servo_prediction(servo, parameters):
        print(f"  {torque:.3f} N m: gives way {moved:.2f} deg")


if __name__ == "__main__":
    raise SystemExit(main())
