#!/usr/bin/env bash
# fe_reference_for_ranks.sh WORK MPIEXEC "NP..." PDFE SCENE [ARGS...]
# C9 of doc/theory.md §18.7: the FE reference solved over NP ranks agrees
# with pdfe alone to the CG tolerance, not bitwise (ML aggregates per rank).
# Passes when, for every NP: the FE displacement along the edge profiles is
# within 1e-8 (relative l2) of the serial one; error_u_rel_l2 and the FE
# stress concentrations agree to 6 digits (relative 1e-6); and everything
# the FE does not enter (the PD columns of the profiles, the load history,
# the rest of summary.json but for timings, ranks and CG iterations) is the
# same bytes.
set -u
work=$1 mpiexec=$2 nps=$3 pdfe=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
"$pdfe" "$@" --threads 1 --output "$work/serial" > "$work/serial.log" 2>&1 ||
  { echo "serial run failed"; tail -3 "$work/serial.log"; exit 1; }
ls "$work"/serial/profile_*.csv > /dev/null 2>&1 || { echo "the scene writes no edge profile"; exit 1; }
fe_keys='error_u_rel_l2|stress_concentration_fe|stress_concentration_fe_points'
strip() { grep -vE "\"(ranks|peak_memory_mib|fe_iterations|wall_seconds|[a-z_]*_seconds|bond_evaluations_per_second|${fe_keys})\"" "$1"; }
for np in $nps; do
  "$mpiexec" -n "$np" "$pdfe" "$@" --output "$work/np$np" > "$work/np$np.log" 2>&1 ||
    { echo "np = $np: run failed"; tail -3 "$work/np$np.log"; exit 1; }
  grep -q "\"ranks\": $np" "$work/np$np/summary.json" || { echo "np = $np: summary.json does not say so"; exit 1; }
  cmp "$work/serial/load_steps.csv" "$work/np$np/load_steps.csv" || { echo "np = $np: load_steps.csv differs"; exit 1; }
  diff <(strip "$work/serial/summary.json") <(strip "$work/np$np/summary.json") ||
    { echo "np = $np: summary.json differs beyond the FE figures"; exit 1; }
  python3 - "$work/serial" "$work/np$np" "$np" <<'PY' || exit 1
import csv, glob, json, math, os, sys
serial, ranked, np = sys.argv[1:]
ok = True
def numbers(summary, key):
    value = json.load(open(summary))[key]
    return value if isinstance(value, list) else [value]
for key in ["error_u_rel_l2", "stress_concentration_fe", "stress_concentration_fe_points"]:
    a, b = numbers(serial + "/summary.json", key), numbers(ranked + "/summary.json", key)
    worst = max(abs(x - y) / abs(x) for x, y in zip(a, b))
    print("np = %s: %s relative difference %.2g (serial %.10g)" % (np, key, worst, a[0]))
    ok &= len(a) == len(b) and worst <= 1e-6
for path in sorted(glob.glob(serial + "/profile_*.csv")):
    name = os.path.basename(path)
    a = list(csv.reader(open(path)))
    b = list(csv.reader(open(ranked + "/" + name)))
    header = a[0]
    fe = [k for k, h in enumerate(header) if h.startswith("fe_")]
    same = [k for k in range(len(header)) if k not in fe]
    if b[0] != header or len(a) != len(b) or any(ra[k] != rb[k] for ra, rb in zip(a[1:], b[1:]) for k in same):
        print("np = %s: %s differs outside the FE columns" % (np, name)); ok = False; continue
    d = sum((float(ra[k]) - float(rb[k])) ** 2 for ra, rb in zip(a[1:], b[1:]) for k in fe)
    n = sum(float(ra[k]) ** 2 for ra in a[1:] for k in fe)
    rel = math.sqrt(d / n)
    print("np = %s: %s FE u relative l2 distance %.2g over %d points" % (np, name, rel, len(a) - 1))
    ok &= rel <= 1e-8
sys.exit(0 if ok else 1)
PY
done
