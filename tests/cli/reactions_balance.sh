#!/bin/sh
# reactions_balance.sh OUT FX FY BOUND PDFE ARGS...: runs PDFE ARGS --output OUT
# and checks its reactions (doc/theory.md §9) against the applied traction,
# (FX, FY) [N] at load factor 1, known from the scene:
# - in every state in equilibrium of load_steps.csv, the reactions and the
#   load (the load factor times (FX, FY)) sum to at most BOUND of the force
#   through the body (half the sum of the magnitudes of them all, the larger
#   component);
# - the run's own figures say so: each row's reaction_imbalance is that sum,
#   summary.json's reaction_imbalance the largest over those states, and a
#   hybrid's momentum_imbalance that of the last state (to 1e-9 + 1e-6 of it).
# With BOUND prefixed by fe_ (fe_1e-6) the same for the FE reference's
# fe_reaction(B) and fe_reaction_imbalance in summary.json, at load factor 1.
set -u
out=$1 fx=$2 fy=$3 bound=$4
shift 4
rm -rf "$out"
"$@" --output "$out" > "$out.log" 2>&1 || { s=$?; echo "exit $s"; tail -3 "$out.log"; exit 1; }
python3 - "$out" "$fx" "$fy" "$bound" <<'EOF'
import csv, json, math, sys
out, fx, fy, bound = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
summary = json.load(open(out + "/summary.json"))
fe = bound.startswith("fe_")
bound = float(bound[3:] if fe else bound)

def imbalance(factor, reactions):
    """|sum of the reactions and the load| over the force through the body"""
    load = (factor * fx, factor * fy)
    total = [load[c] + sum(r[c] for r in reactions) for c in (0, 1)]
    scale = max((abs(load[c]) + sum(abs(r[c]) for r in reactions)) / 2 for c in (0, 1))
    return math.hypot(*total) / scale

def agrees(reported, actual):
    return reported is not None and abs(reported - actual) <= 1e-9 + 1e-6 * actual

failed = []
if fe:
    supports = [v for k, v in summary.items() if k.startswith("fe_reaction(")]
    actual = imbalance(1, supports) if supports else float("nan")
    print("FE reactions %s: they and the load sum to %.3g; fe_reaction_imbalance %s"
          % (supports, actual, summary.get("fe_reaction_imbalance")))
    if not actual <= bound:
        failed.append("above %g" % bound)
    if not agrees(summary.get("fe_reaction_imbalance"), actual):
        failed.append("fe_reaction_imbalance is not that")
else:
    rows = list(csv.DictReader(open(out + "/load_steps.csv")))
    columns = [c for c in rows[0] if c.startswith("reaction_x(")] if rows else []
    largest, last = 0.0, None
    for row in rows:
        reactions = [(float(row[c]), float(row["reaction_y(" + c[11:]])) for c in columns]
        last = imbalance(float(row["load_factor"]), reactions)
        equilibrium = float(row["equilibrium"]) == 1
        print("state %s: load factor %s, reactions %s: they and the load sum to %.3g (reported %s)%s"
              % (row["step"], row["load_factor"], reactions, last, row.get("reaction_imbalance"),
                 "" if equilibrium else ", not in equilibrium"))
        if equilibrium:
            largest = max(largest, last)
            if not last <= bound:
                failed.append("state %s above %g" % (row["step"], bound))
        if not agrees(float(row.get("reaction_imbalance", "nan")), last):
            failed.append("state %s: reaction_imbalance is not that" % row["step"])
    if last is None:
        failed.append("no reactions in load_steps.csv")
    if not agrees(summary.get("reaction_imbalance"), largest):
        failed.append("summary's reaction_imbalance %s is not %.3g" % (summary.get("reaction_imbalance"), largest))
    if "momentum_imbalance" in summary and not agrees(summary["momentum_imbalance"], last):
        failed.append("momentum_imbalance %s is not %.3g" % (summary["momentum_imbalance"], last))
print("FAILED: " + "; ".join(failed) if failed else "passed (bound %g)" % bound)
sys.exit(1 if failed else 0)
EOF
