#!/usr/bin/env python3
"""Tabulates benchmarks/b5_bilinear: results/table.md from results/runs.csv,
each case's summary.json and load_steps.csv.

    benchmarks/b5_bilinear/table.py benchmarks/b5_bilinear/results

Columns: the load factor (in sigma_c, LEFM) of the first state with a broken
bond beyond the pre-crack, the last equilibrium (the peak under load
control: the onset), the crack's extent, the fracture work over G0 times the
crack area grown (G0 = 30 J/m^2, t = 1 mm, from the pre-crack's 20 mm to the
extent reached), the crack deviation, ADR iterations or SLA solves, wall
time and its ratio to the brittle bond's with the same solver and mesh.
"""
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from run_results import first_break, summary as run_summary  # noqa: E402

G0, THICKNESS, PRECRACK = 30.0, 1e-3, 0.02


def main():
    results = Path(sys.argv[1])
    lines = ["| cells | m | solver | law | end | first broken bond | **onset** (last equilibrium) | crack extent [mm] | "
             "fracture work / (G0 · area) | Δc [mm] | ADR iterations / SLA solves | wall [s] | wall / brittle's |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    with open(results / "runs.csv") as f:
        runs = list(csv.DictReader(f))
    laws = ["brittle", "discrete", "bilinear", "bilinear64"]
    runs.sort(key=lambda r: (int(r["cells"]), r["m"], r["solver"], laws.index(r["law"]) if r["law"] in laws else 9))
    seconds = {(r["cells"], r["m"], r["solver"], r["law"]): float(r["seconds"]) for r in runs}
    for run in runs:
        law = {"bilinear": "bilinear, 32 teeth" if run["solver"] == "sla" else "bilinear",
               "bilinear64": "bilinear, 64 teeth"}.get(run["law"], run["law"])
        brittle = seconds.get((run["cells"], run["m"], run["solver"], "brittle"))
        folder = results / run["case"]
        try:
            summary = run_summary(folder)
            first = first_break(folder)
        except (OSError, ValueError):
            lines.append(f"| {run['cells']}² | {run['m']} | {run['solver']} | {law} | exit {run['status']} |"
                         + " |" * 8)
            continue
        extent = summary.get("crack_x_max", 0) - summary.get("crack_x_min", 0)
        grown = extent - PRECRACK
        work = summary.get("fracture_work", 0) / (G0 * THICKNESS * grown) if grown > 1e-3 else None
        dev = summary.get("crack_deviation")
        lines.append("| {}² | {} | {} | {} | {} | {} | {:.3f} | {:.1f} | {} | {} | {} | {:.1f} | {} |".format(
            run["cells"], run["m"], run["solver"], law, summary.get("status", "?"),
            "—" if first is None else f"{first:.3f}",
            summary.get("largest_equilibrium_load_factor", float("nan")), 1e3 * extent,
            "—" if work is None else f"{work:.3f}", "—" if dev is None else f"{1e3 * dev:.2f}",
            summary.get("iterations", "?"), float(run["seconds"]),
            "—" if not brittle else f"{float(run['seconds']) / brittle:.2f}"))
    (results / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
