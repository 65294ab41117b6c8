#!/usr/bin/env bash
# agrees_for_ranks.sh WORK MPIEXEC "NP..." PREFIX TOLERANCE "KEY..." PDFE SCENE [ARGS...]
# C8 and C9 of doc/theory.md §18.7: a linear solve shared by the ranks (CG
# with ML, which aggregates per rank) agrees with pdfe alone to the CG
# tolerance, not bitwise. For every NP:
# - the edge profiles' columns whose names begin with PREFIX (a regular
#   expression: fe_ the FE reference, pd_ the PD solve) within TOLERANCE
#   (relative l2) of the serial ones, their other columns the same text;
# - the summary's KEYs within 1e-6 (relative: 6 digits), the rest of it the
#   same but for timings, ranks and solver iteration counts and residuals;
# - the load history within 1e-8 relative, value by value;
# - after fracture, the same broken bonds: crack_path.csv and the damage maps
#   the same bytes.
set -u
work=$1 mpiexec=$2 nps=$3 prefix=$4 tolerance=$5 keys=$6 pdfe=$7
shift 7
rm -rf "$work" && mkdir -p "$work"
"$pdfe" "$@" --threads 1 --output "$work/serial" > "$work/serial.log" 2>&1 ||
  { echo "serial run failed"; tail -3 "$work/serial.log"; exit 1; }
fracture=$(cd "$work/serial" && ls crack_path.csv damage_map_*.csv 2>/dev/null)
ls "$work"/serial/profile_*.csv > /dev/null 2>&1 || [ -n "$fracture" ] ||
  { echo "the scene writes no edge profile and no damage map: nothing to compare"; exit 1; }
varying="ranks|peak_memory_mib|fe_iterations|linear_iterations|residual|wall_seconds|[a-z_]*_seconds|bond_evaluations_per_second|$(echo $keys | tr ' ' '|')"
strip() { grep -vE "\"($varying)\"" "$1"; }
for np in $nps; do
  "$mpiexec" -n "$np" "$pdfe" "$@" --output "$work/np$np" > "$work/np$np.log" 2>&1 ||
    { echo "np = $np: run failed"; tail -3 "$work/np$np.log"; exit 1; }
  grep -q "\"ranks\": $np" "$work/np$np/summary.json" || { echo "np = $np: summary.json does not say so"; exit 1; }
  for f in $fracture; do
    cmp "$work/serial/$f" "$work/np$np/$f" || { echo "np = $np: $f differs: other bonds broke"; exit 1; }
  done
  diff <(strip "$work/serial/summary.json") <(strip "$work/np$np/summary.json") ||
    { echo "np = $np: summary.json differs beyond $keys"; exit 1; }
  python3 - "$work/serial" "$work/np$np" "$np" "$prefix" "$tolerance" $keys <<'PY' || exit 1
import csv, glob, json, math, os, re, sys
serial, ranked, np, prefix, tolerance = sys.argv[1:6]
tolerance, ok = float(tolerance), True
def numbers(summary, key):
    value = json.load(open(summary))[key]
    return value if isinstance(value, list) else [value]
for key in sys.argv[6:]:
    a, b = numbers(serial + "/summary.json", key), numbers(ranked + "/summary.json", key)
    worst = max(abs(x - y) / abs(x) for x, y in zip(a, b))
    print("np = %s: %s relative difference %.2g (serial %.10g)" % (np, key, worst, a[0]))
    ok &= len(a) == len(b) and worst <= 1e-6
a = list(csv.reader(open(serial + "/load_steps.csv")))
b = list(csv.reader(open(ranked + "/load_steps.csv")))
if a[0] != b[0] or len(a) != len(b) or any(
        abs(float(x) - float(y)) > 1e-8 * abs(float(x)) for ra, rb in zip(a[1:], b[1:]) for x, y in zip(ra, rb)):
    print("np = %s: load_steps.csv differs by more than 1e-8" % np); ok = False
for path in sorted(glob.glob(serial + "/profile_*.csv")):
    name = os.path.basename(path)
    a = list(csv.reader(open(path)))
    b = list(csv.reader(open(ranked + "/" + name)))
    header = a[0]
    solved = [k for k, h in enumerate(header) if re.match(prefix, h)]
    same = [k for k in range(len(header)) if k not in solved]
    if b[0] != header or len(a) != len(b) or any(ra[k] != rb[k] for ra, rb in zip(a[1:], b[1:]) for k in same):
        print("np = %s: %s differs outside the %s columns" % (np, name, prefix)); ok = False; continue
    d = sum((float(ra[k]) - float(rb[k])) ** 2 for ra, rb in zip(a[1:], b[1:]) for k in solved)
    n = sum(float(ra[k]) ** 2 for ra in a[1:] for k in solved)
    rel = math.sqrt(d / n)
    print("np = %s: %s %s* relative l2 distance %.2g over %d points" % (np, name, prefix, rel, len(a) - 1))
    ok &= rel <= tolerance
sys.exit(0 if ok else 1)
PY
  [ -z "$fracture" ] || echo "np = $np: the same $(echo $fracture | wc -w) crack path and damage map files"
done
