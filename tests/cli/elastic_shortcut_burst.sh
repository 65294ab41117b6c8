#!/bin/sh
# elastic_shortcut_burst.sh PDFE WORK SCENE: what the elastic shortcut
# (doc/theory.md §12) keeps when a crack runs within a step. On the clamped
# L-panel under displacement control (tests/data/robustness) the leg's crack
# runs from the re-entrant corner in one step; that run, like a failing step,
# depends on its start to round-off, so the bonds it breaks differ with and
# without the shortcut. Passes when both runs end alike (status, final load
# factor) and the first step with broken bonds is the same; prints the bonds
# of that step and of the end, measured.
set -u
pdfe=$1 work=$2 scene=$3
for s in true false; do
  rm -rf "$work/out_shortcut_burst_$s"
  "$pdfe" "$scene" --set "Loading/Elastic shortcut=$s" --set Output/Plots=false \
    --output "$work/out_shortcut_burst_$s" > "$work/out_shortcut_burst_$s.log" 2>&1
done
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
on=$work/out_shortcut_burst_true off=$work/out_shortcut_burst_false
for key in status final_load_factor; do
  [ "$(value "$on" $key)" = "$(value "$off" $key)" ] ||
    { echo "$key: $(value "$on" $key) with the shortcut, $(value "$off" $key) without"; exit 1; }
done
onset() {
  awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "broken_bonds") b = c; next }
           $b > 0 { print $2, $b; exit }' "$1/load_steps.csv"
}
first_on=$(onset "$on") first_off=$(onset "$off")
echo "first step with broken bonds (load factor, bonds): $first_on with the shortcut, $first_off without;" \
  "at the end $(value "$on" broken_bonds) and $(value "$off" broken_bonds) bonds"
[ -n "$first_on" ] && [ "${first_on% *}" = "${first_off% *}" ]
