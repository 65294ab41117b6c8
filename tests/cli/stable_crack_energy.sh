#!/bin/bash
# stable_crack_energy.sh PDFE WORK: the energy a crack costs when it grows
# quasi-statically (tests/cli/scenes/wedge_crack.prm: an edge crack opened at
# its mouth under displacement control, which advances a few mm per step).
# For the brittle bond at the discrete critical stretch and for the bilinear
# bond (doc/theory.md §3.2, §3.3), m = 3 and 4: the fracture work per unit of
# crack growth, from the states whose tip lies between x = 28 and 52 mm (of
# the pre-crack's 20 mm and the plate's 60 mm), over G0 t must be within 5 %
# of 1, the tip staying on y = 0; the brittle bond at the continuum s0 costs
# more than 15 % too much at m = 3 (what the calibration mends). Measured:
# discrete 0.976 / 0.969, bilinear 0.982 / 0.976, continuum s0 at m = 3 1.28;
# bilinear with the implicit solver's saw-tooth (32 teeth) at m = 3 0.977.
set -u
pdfe=$1 work=$2
scene=$(dirname "$0")/scenes/wedge_crack.prm
fail=0
slope() {
  awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) { if ($c == "tip_x") x = c; if ($c == "tip_y") y = c; if ($c == "fracture_work") w = c }; next }
    $x != "nan" { if ($y > 1e-3 || $y < -1e-3) off = 1
                  if ($x >= 0.028 && !have) { x0 = $x; w0 = $w; have = 1 }
                  if ($x <= 0.052) { x1 = $x; w1 = $w } }
    END { if (off) { print "off y = 0"; exit }
          if (!have || x1 <= x0) { print "no growth"; exit }
          printf "%.4f", (w1 - w0) / (30 * 1e-3 * (x1 - x0)) }' "$1/load_steps.csv"
}
check() {
  local name=$1 low=$2 high=$3
  shift 3
  local out=$work/out_stable_crack_$name
  rm -rf "$out"
  "$pdfe" "$scene" --output "$out" "$@" > "$out.log" 2>&1 || { echo "$name: exit $?"; tail -2 "$out.log"; fail=1; return; }
  local r
  r=$(slope "$out")
  if awk -v r="$r" -v a="$low" -v b="$high" 'BEGIN { exit !(r + 0 == r && r >= a && r <= b) }'; then
    echo "$name: fracture work per crack area / G0 = $r (in [$low, $high])"
  else
    echo "$name: fracture work per crack area / G0 = $r, expected in [$low, $high]"
    fail=1
  fi
}
for m in 3 4; do
  check "discrete_m$m" 0.95 1.05 --set "Peridynamics/Horizon factor=$m"
  check "bilinear_m$m" 0.95 1.05 --set "Peridynamics/Horizon factor=$m" --set "Fracture/Bond law=bilinear"
done
# the implicit solver's saw-tooth of the bilinear bond (doc/theory.md §3.4)
check "bilinear_implicit_m3" 0.95 1.05 --set "Fracture/Bond law=bilinear" --set Solver/Method=implicit \
  --set "Solver/Linear solver=direct"
check continuum_m3 1.15 10 --set "Fracture/Critical stretch=exact"
exit $fail
