#!/usr/bin/env bash
# horizon_hint.sh PDFE WORK SCENE M [ARGS...]
# Peridynamics/Horizon factor = M is refused with "m >= H would do"; H must be
# accepted at set-up (the run starts: with one ADR iteration allowed it ends
# with exit 1, not 2) and H - 0.01 refused: the hint is the smallest factor on
# the grid of 0.01 that the set-up accepts (doc/theory.md §14).
set -u
pdfe=$1 work=$2 scene=$3 m=$4
shift 4
out=$work/out_horizon_hint_$(basename "$scene" .prm)
run() {
  rm -rf "$out"
  err=$("$pdfe" "$scene" "$@" --set "Solver/Maximum iterations=1" --output "$out" 2>&1 >/dev/null)
  status=$?
}
run "$@" --set "Peridynamics/Horizon factor=$m"
hint=$(printf '%s' "$err" | sed -n 's/.*; m >= \([0-9.]*\) would do.*/\1/p')
echo "m = $m: exit $status, hint m >= $hint"
[ "$status" -eq 2 ] && [ -n "$hint" ] || { echo "expected exit 2 and a hint: $err"; exit 1; }
run "$@" --set "Peridynamics/Horizon factor=$hint"
echo "m = $hint: exit $status"
[ "$status" -ne 2 ] || { echo "the hinted factor is refused: $err"; exit 1; }
below=$(awk -v h="$hint" 'BEGIN { printf "%.2f", h - 0.01 }')
run "$@" --set "Peridynamics/Horizon factor=$below"
echo "m = $below: exit $status"
[ "$status" -eq 2 ] || { echo "m = $below is accepted too: the hint is not the smallest"; exit 1; }
