#!/bin/sh
# adaptive_vs_pd.sh PDFE WORK NAME SCENE [ARGS...]: SCENE (displacement
# control: the crack grows stably, step by step) all-PD and as the adaptive
# hybrid from an all-FE start (Coupling/Adaptive, doc/theory.md §17.9), ADR.
# Passes when both end done, the adaptive run switched cells and ends with
# less than 60 % of them PD, and its fracture work is within 5 % of all-PD's.
set -u
pdfe=$1 work=$2 name=$3 scene=$4
shift 4
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
pd=$work/out_${name}_pd a=$work/out_${name}_adaptive
rm -rf "$pd" "$a"
"$pdfe" "$scene" --set Solver/Method=adr --set Output/Plots=false --output "$pd" "$@" > "$pd.log" 2>&1
"$pdfe" "$scene" --set Solver/Method=adr --set Output/Plots=false --set Coupling/Method=splice \
  --set "Coupling/PD region=none" --set Coupling/Adaptive=true --output "$a" "$@" > "$a.log" 2>&1
for out in "$pd" "$a"; do
  [ "$(value "$out" status)" = done ] || { echo "$out: $(value "$out" status), expected done"; tail -2 "$out.log"; exit 1; }
done
awk -v w0="$(value "$pd" fracture_work)" -v w1="$(value "$a" fracture_work)" -v b0="$(value "$pd" broken_bonds)" \
    -v b1="$(value "$a" broken_bonds)" -v n="$(value "$a" switch_events)" -v f="$(value "$a" pd_fraction_final)" 'BEGIN {
  dw = (w1 - w0) / w0; if (dw < 0) dw = -dw
  printf "fracture work: all-PD %.4g J, adaptive %.4g J (%.2f %%); bonds %d and %d; %d switches, %.1f %% of the cells PD at the end\n",
    w0, w1, 100 * dw, b0, b1, n, 100 * f
  exit !(n > 0 && f < 0.6 && dw <= 0.05)
}'
