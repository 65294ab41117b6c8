#!/usr/bin/env python3
"""Tabulates benchmarks/bilinear: results/table.md from results/runs.csv,
each case's summary.json, load_steps.csv and damage_map_final.csv.

    benchmarks/bilinear/table.py benchmarks/bilinear/results

Columns: the first state with a broken bond beyond the pre-crack and the
last equilibrium (the onset under load control), both in units of the LEFM
(SENT, distorted B5) or MTS (inclined) onset; the fracture work over G0 times
the crack area grown (SENT: from the tip at x = -10 mm to the extent reached;
B5: from the pre-crack's 20 mm); for the inclined crack the kink angle, the
mean direction of the cracked particles (damage >= 0.3) 1.5-5 horizons from
each pre-crack tip, measured from the pre-crack's direction (MTS: -53.1
degrees); ADR iterations or SLA solves, and the wall time.
"""
import csv
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from run_results import first_break, summary as run_summary  # noqa: E402

G0, THICKNESS = 30.0, 1e-3
# the inclined pre-crack (inclined_45.prm): centre, half length, angle
CENTRE, HALF, ANGLE = (0.0003, 0.0), 0.01, math.radians(45)
MTS_KINK = -53.13


def kink(folder, horizon):
    """The kink angle [degrees] at each tip of the inclined crack (None without cracked particles there)."""
    points = []
    if not (folder / "damage_map_final.csv").exists():
        return [None, None]
    with open(folder / "damage_map_final.csv") as f:
        for row in csv.DictReader(f):
            if float(row["damage"]) >= 0.3:
                points.append((float(row["x"]), float(row["y"])))
    angles = []
    for sign in (1, -1):
        d = (sign * math.cos(ANGLE), sign * math.sin(ANGLE))
        tip = (CENTRE[0] + HALF * d[0], CENTRE[1] + HALF * d[1])
        vx = vy = 0.0
        for x, y in points:
            rx, ry = x - tip[0], y - tip[1]
            r = math.hypot(rx, ry)
            if 1.5 * horizon <= r <= 5 * horizon and rx * d[0] + ry * d[1] > 0:
                vx, vy = vx + rx / r, vy + ry / r
        angles.append(None if vx == vy == 0 else
                      math.degrees(math.atan2(d[0] * vy - d[1] * vx, d[0] * vx + d[1] * vy)))
    return angles


def main():
    results = Path(sys.argv[1])
    lines = ["| case | m | law | solver | end | first broken bond | **onset** (last equilibrium) | "
             "fracture work / (G0 · area) or kink [°] | iterations / solves | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    with open(results / "runs.csv") as f:
        runs = list(csv.DictReader(f))
    order = {"sent": 0, "inclined": 1, "distorted": 2, "b2": 3, "b3": 4, "b4": 5}
    runs.sort(key=lambda r: (order.get(r["scene"], 9), r["m"], r["law"], r["solver"]))
    regression = ["", "Regression (the paper's scenes as they are):", "",
                  "| scene | law | solver | end | last equilibrium | crack x [mm] | Δc [mm] | fracture work [mJ] | "
                  "broken bonds | iterations / solves | wall [s] | wall / brittle's |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    seconds = {(r["scene"], r["solver"], r["law"]): float(r["seconds"]) for r in runs}
    for run in runs:
        if run["scene"] in ("b2", "b3", "b4"):
            try:
                summary = run_summary(results / run["case"])
            except (OSError, ValueError):
                regression.append(f"| {run['scene']} | {run['law']} | {run['solver']} | exit {run['status']} |" + " |" * 8)
                continue
            brittle = seconds.get((run["scene"], run["solver"], "brittle"))
            dev = summary.get("crack_deviation")
            regression.append("| {} | {} | {} | {} | {:.3g} | {:.1f} .. {:.1f} | {} | {:.3g} | {} | {} | {:.1f} | {} |".format(
                run["scene"], run["law"], run["solver"], summary.get("status", "?"),
                summary.get("largest_equilibrium_load_factor", float("nan")),
                1e3 * summary.get("crack_x_min", float("nan")), 1e3 * summary.get("crack_x_max", float("nan")),
                "—" if dev is None else f"{1e3 * dev:.2f}", 1e3 * summary.get("fracture_work", 0),
                summary.get("broken_bonds", "?"), summary.get("iterations", "?"), float(run["seconds"]),
                "—" if not brittle else f"{float(run['seconds']) / brittle:.2f}"))
            continue
        folder = results / run["case"]
        head = f"| {run['scene']} | {run['m']} | {run['law']} | {run['solver']} |"
        try:
            summary = run_summary(folder)
            first = first_break(folder)
        except (OSError, ValueError):
            lines.append(head + f" exit {run['status']} |" + " |" * 5)
            continue
        if run["scene"] == "inclined":
            angles = kink(folder, summary["horizon"])
            third = " / ".join("—" if a is None else f"{a:.0f}" for a in angles)
        else:
            start = -0.010 if run["scene"] == "sent" else None
            x0, x1 = summary.get("crack_x_min", 0), summary.get("crack_x_max", 0)
            grown = x1 - start if start is not None else x1 - x0 - 0.02
            third = "—" if grown <= 1e-3 else f"{summary.get('fracture_work', 0) / (G0 * THICKNESS * grown):.3f}"
        lines.append(head + " {} | {} | {:.3f} | {} | {} | {:.1f} |".format(
            summary.get("status", "?"), "—" if first is None else f"{first:.3f}",
            summary.get("largest_equilibrium_load_factor", float("nan")), third,
            summary.get("iterations", "?"), float(run["seconds"])))
    if len(regression) > 5:
        lines += regression
    (results / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
