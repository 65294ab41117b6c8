#!/usr/bin/env python3
"""Tabulates the runs of a fracture benchmark.

    benchmarks/fracture_report.py benchmarks/b2_plate_hole_brittle

Reads <benchmark>/results/runs.csv (case, ..., status, seconds, written by the
benchmark's run.sh) and every results/<case>/summary.json; writes
results/results.md and results/results.csv, and copies the plots of each case
(damage maps, stress-strain curve, crack-tip trajectory) to
results/figures_<case>_<plot>.png (the final damage map, the stress-strain curve and
the crack-tip trajectory), which git keeps (results/<case>/ is ignored).
"""
import csv
import shutil
import sys
from pathlib import Path

from run_results import first_break, summary as run_summary

FIELDS = [
    ("status", "exit"), ("seconds", "wall [s]"), ("solver", "solver"),
    ("iterations", "iterations"), ("load_steps", "states"),
    ("first_break", "first breaking load factor"),
    ("largest_equilibrium_load_factor", "last equilibrium load factor"),
    ("specimen_failed", "failed"), ("broken_bonds", "broken bonds"),
    ("max_damage", "max D"), ("crack_deviation", "Δc [m]"),
    ("crack_x_min", "crack x min [m]"), ("crack_x_max", "crack x max [m]"),
    ("crack_tip_x", "tip x [m]"), ("crack_tip_y", "tip y [m]"),
    ("peak_stress", "peak stress [Pa]"), ("dissipated_energy", "dissipated [J]"),
    ("fracture_work", "fracture work at s0 [J]"),
]


def text(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return "" if value is None else str(value)


def main():
    bench = Path(sys.argv[1])
    results = bench / "results"
    rows = []
    with open(results / "runs.csv") as f:
        for run in csv.DictReader(f):
            case = run["case"]
            summary = run_summary(results / case) if (results / case / "summary.json").exists() else {}
            row = {"case": case, "status": run["status"], "seconds": float(run["seconds"])}
            for key, _ in FIELDS:
                if key in summary:
                    row[key] = summary[key]
            row["failure"] = summary.get("failure", "")
            if (results / case / "load_steps.csv").exists():
                if (first := first_break(results / case)) is not None:
                    row["first_break"] = first
            log = results / f"{case}.log"
            if not summary and log.exists():
                lines = log.read_text().strip().splitlines()
                row["failure"] = lines[-1] if lines else ""
            rows.append(row)
            for name in ("damage_map_final.png", "stress_strain.png", "crack_tip.png"):
                if (results / case / name).exists():
                    shutil.copy(results / case / name, results / f"figures_{case}_{name}")

    with open(results / "results.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["case"] + [k for k, _ in FIELDS] + ["failure"])
        for row in rows:
            writer.writerow([row["case"]] + [row.get(k, "") for k, _ in FIELDS] + [row["failure"]])
    with open(results / "results.md", "w") as f:
        f.write("| case | " + " | ".join(label for _, label in FIELDS) + " |\n")
        f.write("|---" * (len(FIELDS) + 1) + "|\n")
        for row in rows:
            f.write(f"| {row['case']} | " + " | ".join(text(row.get(k)) for k, _ in FIELDS) + " |\n")
        notes = [r for r in rows if r["failure"] or r["status"] not in ("0",)]
        if notes:
            f.write("\nMessages of the runs that did not end with status 0:\n\n")
            for r in notes:
                f.write(f"- {r['case']} (exit {r['status']}): {r['failure'] or 'see the log'}\n")


if __name__ == "__main__":
    main()
