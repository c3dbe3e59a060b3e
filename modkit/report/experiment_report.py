"""``report.md`` of ``modkit experiment``: a row per case (the gait before and after its event,
the (re-)convergence time, speed, crab angle, yaw rate and radius), the first case's gait
diagram and the notes the experiment adds (a sweep's gait map)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from modkit.report.tables import markdown_table


def experiment_markdown(kind: str, design: str, results: Sequence, figure: str,
                        notes: Sequence[str] = ()) -> str:
    """The report of experiment ``kind`` on ``design`` from its cases' results
    (:class:`modkit.runs.experiments.CaseResult`), with the gait diagram ``figure`` (a file name
    beside it) and ``notes`` at its end."""
    rows = []
    for r in results:
        a = r.after
        radius = None if a is None else a.radius_of_curvature
        name = f"{r.name} (stopped: {r.failure})" if r.failure else r.name
        rows.append([name, r.before.gait if r.before else "-", a.gait if a else "-",
                     "-" if r.convergence is None else f"{r.convergence:.1f}",
                     f"{(a.speed if a else 0) * 100:.2f}",
                     f"{a.crab_angle:+.1f}" if a else "-", f"{a.yaw_rate:+.1f}" if a else "-",
                     "-" if a is None else "inf" if radius is None or math.isinf(radius)
                     else f"{radius:.1f}"])
    table = markdown_table(["case", "gait before", "gait after", "(re)convergence s", "speed cm/s",
                            "crab angle deg", "yaw rate deg/s", "radius m"], rows)
    return "\n".join([f"# modkit experiment {kind}: {design}", "", *table, "",
                      f"![gait diagram]({figure})", "", *notes]) + "\n"
