#!/bin/sh
# elastic_shortcut.sh PDFE WORK METHOD SCENE...: the elastic shortcut
# (doc/theory.md §12) changes nothing but the elastic states. For each scene
# (load steps with fracture) it runs pdfe with Solver/Method = METHOD (adr or
# implicit; `hybrid`: ADR on the splice hybrid with PD in |y| <= 12 mm) and
# `Loading/Elastic shortcut` true and false, and passes when
# - the shortcut scaled at least one step;
# - both end alike (status; for the hybrid only printed, see below), with the
#   same last equilibrium and final load factor;
# - every equilibrium state with broken bonds has the same broken bonds and
#   fracture work (relative 1e-6): the same crack up to the failure. One
#   exception: a bond whose stretch lies within the shortcut's strain
#   difference (below) of s0 may break one step apart, so one step may differ
#   by one bond if the next agrees again (B3 coarse, step 15: 20 bonds with
#   the shortcut, 19 without, 21 in both at step 16; it appeared when the
#   sums became exact, doc/theory.md §18.2);
# - at the scaled steps the macroscopic strain is the solver's to 2e-3
#   relative (the geometric nonlinearity ADR keeps; the implicit solver's
#   differs by its CG tolerance; the printed figure is the measured one).
# The failure step itself (an unstable crack run after the last equilibrium)
# is not compared: ADR's path through it depends on its start to round-off.
set -u
pdfe=$1 work=$2 method=$3
shift 3
# pdfe SCENE OUT SHORTCUT with the method's settings
solve() {
  if [ "$method" = hybrid ]; then
    "$pdfe" "$1" --set Solver/Method=adr --set Coupling/Method=splice \
      --set "Coupling/PD region=box -0.03, -0.012, 0.03, 0.012" --set "Loading/Elastic shortcut=$3" \
      --set Output/Plots=false --output "$2" > "$2.log" 2>&1
  else
    "$pdfe" "$1" --set Solver/Method="$method" --set "Loading/Elastic shortcut=$3" --set Output/Plots=false \
      --output "$2" > "$2.log" 2>&1
  fi
}
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
for scene in "$@"; do
  name=$(basename "$scene" .prm)
  for shortcut in true false; do
    out=$work/out_elastic_shortcut_${method}_${name}_$shortcut
    rm -rf "$out"
    solve "$scene" "$out" $shortcut
    [ -f "$out/summary.json" ] || { echo "$name: no summary.json"; tail -2 "$out.log"; exit 1; }
  done
  on=$work/out_elastic_shortcut_${method}_${name}_true off=$work/out_elastic_shortcut_${method}_${name}_false
  # the hybrid's failing step may also end on the damage clearance (a branch of
  # the unstable crack run within 2 delta of FE), so its end is printed, not compared
  keys="largest_equilibrium_load_factor final_load_factor"
  [ "$method" = hybrid ] || keys="status $keys"
  echo "$name: ends $(value "$on" status) with the shortcut, $(value "$off" status) without"
  for key in $keys; do
    [ "$(value "$on" $key)" = "$(value "$off" $key)" ] ||
      { echo "$name: $key $(value "$on" $key) with the shortcut, $(value "$off" $key) without"; exit 1; }
  done
  steps=$(value "$on" elastic_shortcut_steps)
  [ "${steps:-0}" -gt 0 ] || { echo "$name: the shortcut scaled no step"; exit 1; }
  echo "$name: $steps steps scaled, $(value "$on" iterations) against $(value "$off" iterations) iterations, $(value "$on" status) at $(value "$on" final_load_factor)"
  paste -d, "$on/load_steps.csv" "$off/load_steps.csv" | awk -F, -v name="$name" -v steps="$steps" -v method="$method" '
    NR == 1 { n = NF / 2; for (c = 1; c <= n; ++c) col[$c] = c; next }
    {
      eq = col["equilibrium"]; b = col["broken_bonds"]; w = col["fracture_work"]; s = col["strain"]
      if ($eq != $(eq + n)) { printf "%s: step %d in equilibrium in one run only\n", name, NR - 1; bad = 1 }
      same = $b == $(b + n) && ($w - $(w + n)) ^ 2 <= 1e-12 * $(w + n) ^ 2
      if ($eq == 1 && !same) {
        printf "%s: step %d: %d bonds, work %g with the shortcut; %d, %g without\n", name, NR - 1, $b, $w, $(b + n), $(w + n)
        d = $b - $(b + n); if (d < 0) d = -d
        if (d > 1 || apart) bad = 1
        apart = 1
      } else if ($eq == 1)
        apart = 0
      if (NR - 1 <= steps) { d = ($s - $(s + n)) / $(s + n); if (d < 0) d = -d; if (d > worst) worst = d }
      if ($eq == 1 && $b > 0) cracked = NR - 1
    }
    END {
      printf "%s: strain at the scaled steps within %.2g of %s without the shortcut; equilibrium states with bonds broken up to step %d agree\n", name, worst, method, cracked
      exit bad || apart || worst > 2e-3
    }' || exit 1
done
