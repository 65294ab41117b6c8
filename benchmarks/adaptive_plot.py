#!/usr/bin/env python3
"""Plots of an adaptive benchmark (benchmarks/*_adaptive/run.sh).

    benchmarks/adaptive_plot.py RESULTS

Reads RESULTS/<run>/summary.json and load_steps.csv of every run; writes
RESULTS/time_vs_pd_cells.png (wall time against the PD cells at the last
equilibrium: all-PD runs at the cell count) and RESULTS/pd_cells_vs_load.png (the PD cells
of every adaptive run over the load factor).
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    results = Path(sys.argv[1])
    runs = {}
    for summary in sorted(results.glob("*/summary.json")):
        runs[summary.parent.name] = json.loads(summary.read_text())
    if not runs:
        sys.exit("no runs in " + str(results))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, s in runs.items():
        adaptive = "pd_cells_final" in s
        cells = s.get("n_cells")
        if adaptive:
            # at the last equilibrium: the step where the crack runs marks every cell it reaches
            with open(results / name / "load_steps.csv") as f:
                rows = [r for r in csv.DictReader(f) if r["equilibrium"] == "1"]
            cells = float(rows[-1]["pd_cells"]) if rows else s["pd_cells_final"]
        ax.plot(cells, s["wall_seconds"], "o" if adaptive else "s", color="C1" if adaptive else "C0")
        ax.annotate(name, (cells, s["wall_seconds"]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("PD cells at the last equilibrium (all-PD: every cell)")
    ax.set_ylabel("wall time [s]")
    ax.set_title("time against PD particles (squares: all-PD, circles: adaptive)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(results / "time_vs_pd_cells.png", dpi=110)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, s in runs.items():
        if "pd_cells_final" not in s:
            continue
        with open(results / name / "load_steps.csv") as f:
            rows = list(csv.DictReader(f))
        ax.step([float(r["load_factor"]) for r in rows], [float(r["pd_cells"]) for r in rows], where="post",
                label=name)
    ax.set_xlabel("load factor")
    ax.set_ylabel("PD cells")
    ax.set_title("the PD region as it grows")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(results / "pd_cells_vs_load.png", dpi=110)


if __name__ == "__main__":
    main()
