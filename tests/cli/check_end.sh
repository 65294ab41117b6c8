#!/usr/bin/env bash
# check_end.sh OUTDIR STATUS FRACTURE
# The complete set every end of a run leaves (doc/theory.md §13): summary.json
# with `status` STATUS and an `exit_reason`, parameters.prm, the load history,
# fields.pvd whose every frame exists, and with FRACTURE = 1 the final damage map.
set -u
outdir=$1 status=$2 fracture=$3
fail() { echo "check_end: $outdir: $*"; exit 1; }
[ -s "$outdir/summary.json" ] || fail "no summary.json"
cmake -DSUMMARY="$outdir/summary.json" "-DCHECKS=status==$status" -P "$(dirname "$0")/check_summary.cmake" ||
  fail "status is not $status"
grep -q '"exit_reason"' "$outdir/summary.json" || fail "no exit_reason"
[ -s "$outdir/parameters.prm" ] || fail "no parameters.prm"
[ -s "$outdir/fields.pvd" ] || fail "no fields.pvd"
for f in $(sed -n 's/.*file="\([^"]*\)".*/\1/p' "$outdir/fields.pvd"); do
  [ -s "$outdir/$f" ] || fail "fields.pvd lists $f, which is missing"
done
if [ -d "$outdir/frames" ]; then
  n=$(ls "$outdir"/frames/fields_*.vtu 2>/dev/null | wc -l)
  m=$(grep -c 'file="frames/' "$outdir/fields.pvd")
  [ "$n" -eq "$m" ] || fail "$n frames, $m listed in fields.pvd"
fi
if [ "$fracture" = 1 ]; then
  [ -s "$outdir/load_steps.csv" ] || fail "no load_steps.csv"
  [ -s "$outdir/damage_map_final.csv" ] || fail "no damage_map_final.csv"
fi
ls "$outdir" | grep -q '\.tmp$' && fail "a half-written .tmp file is left"
exit 0
