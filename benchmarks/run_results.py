"""One benchmark run's results, for the benchmarks' table scripts
(fracture_report.py, */table.py): results/<case>/summary.json and the load
history results/<case>/load_steps.csv, both as pdfe writes them."""
import csv
import json


def summary(folder):
    """summary.json of the run in @p folder as a dict (OSError, ValueError when missing or unreadable)."""
    return json.loads((folder / "summary.json").read_text())


def first_break(folder):
    """The load factor of the first state with a broken bond beyond the pre-cracks, None without
    (OSError when load_steps.csv is missing)."""
    with open(folder / "load_steps.csv") as f:
        return next((float(s["load_factor"]) for s in csv.DictReader(f) if float(s["broken_bonds"]) > 0), None)
