#!/bin/sh
# adaptive_vs_pd.sh PDFE WORK NAME SCENE [ARGS...]: SCENE (displacement
# control: the crack grows stably, step by step) all-PD and as the adaptive
# hybrid from an all-FE start (Coupling/Adaptive, doc/theory.md §17.9), ADR.
# Passes when both end done, the adaptive run switched cells and ends with
# less than 60 % of them PD, and its fracture work is within 5 % of all-PD's.
# All-PD's fracture work is itself not reproducible to 5 %: which bonds
# break last depends on round-off (the L-panel: 7.32, 6.46, 6.33 mJ with the
# ADR tolerance 1e-6, 3e-7, 1e-7 on an AVX2 machine, where the adaptive run
# took 6.66). So all-PD runs at those three tolerances, and "within 5 %" is
# of the range they span.
set -u
pdfe=$1 work=$2 name=$3 scene=$4
shift 4
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
pd=$work/out_${name}_pd a=$work/out_${name}_adaptive
rm -rf "$pd" "$a"
"$pdfe" "$scene" --set Solver/Method=adr --set Output/Plots=false --output "$pd" "$@" > "$pd.log" 2>&1
for tol in 3e-7 1e-7; do
  rm -rf "${pd}_$tol"
  "$pdfe" "$scene" --set Solver/Method=adr --set Output/Plots=false --set "Solver/Tolerance=$tol" --output "${pd}_$tol" "$@" \
    > "${pd}_$tol.log" 2>&1
done
"$pdfe" "$scene" --set Solver/Method=adr --set Output/Plots=false --set Coupling/Method=splice \
  --set "Coupling/PD region=none" --set Coupling/Adaptive=true --output "$a" "$@" > "$a.log" 2>&1
for out in "$pd" "${pd}_3e-7" "${pd}_1e-7" "$a"; do
  [ "$(value "$out" status)" = done ] || { echo "$out: $(value "$out" status), expected done"; tail -2 "$out.log"; exit 1; }
done
awk -v w0="$(value "$pd" fracture_work)" -v w1="$(value "$a" fracture_work)" -v b0="$(value "$pd" broken_bonds)" \
    -v wa="$(value "${pd}_3e-7" fracture_work)" -v wb="$(value "${pd}_1e-7" fracture_work)" \
    -v b1="$(value "$a" broken_bonds)" -v n="$(value "$a" switch_events)" -v f="$(value "$a" pd_fraction_final)" 'BEGIN {
  lo = w0; hi = w0
  if (wa < lo) lo = wa; if (wb < lo) lo = wb; if (wa > hi) hi = wa; if (wb > hi) hi = wb
  dw = w1 < lo ? (lo - w1) / lo : w1 > hi ? (w1 - hi) / hi : 0
  printf "fracture work: all-PD %.4g .. %.4g J (tolerances 1e-6, 3e-7, 1e-7), adaptive %.4g J (%.2f %% outside); bonds %d and %d; %d switches, %.1f %% of the cells PD at the end\n",
    lo, hi, w1, 100 * dw, b0, b1, n, 100 * f
  exit !(n > 0 && f < 0.6 && dw <= 0.05)
}'
