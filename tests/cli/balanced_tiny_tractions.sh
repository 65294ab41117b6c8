#!/usr/bin/env bash
# balanced_tiny_tractions.sh PDFE WORK SCENE
# A pure-traction plate pulled by balanced tractions of 1e-300 Pa is no less
# balanced than one pulled by 1e-6 Pa (doc/theory.md §14: the balance test is
# relative): it runs (implicit solver, E = 1e-3 Pa so that u stays a normal
# double), and its displacements per pascal are those of the 1e-6 Pa run, a
# linear problem, to 1e-6 of the largest along the y=max profile.
set -u
pdfe=$1 work=$2 scene=$3
for sigma in 1e-300 1e-6; do
  out=$work/out_tiny_tractions_$sigma
  rm -rf "$out"
  "$pdfe" "$scene" --set Solver/Method=implicit --set "Solver/Linear solver=direct" --set "Material/Young's modulus=1e-3" \
    --set "Loads/Traction=y=max: normal $sigma; y=min: normal $sigma" --output "$out" > "$out.log" 2>&1
  status=$?
  echo "$sigma Pa: exit $status, $(grep -o '"status": "[a-z_]*"' "$out/summary.json" 2>/dev/null)"
  [ "$status" -eq 0 ] || { tail -1 "$out.log"; exit 1; }
done
# the columns pd_u_x, pd_u_y (by name): u / sigma of both runs, the largest
# difference against the largest |u| / sigma of the component
paste -d, "$work/out_tiny_tractions_1e-300/profile_y_max.csv" "$work/out_tiny_tractions_1e-6/profile_y_max.csv" |
  awk -F, 'function abs(v) { return v < 0 ? -v : v }
    NR == 1 { half = NF / 2; for (c = 1; c <= half; ++c) { if ($c == "pd_u_x") cx = c; if ($c == "pd_u_y") cy = c } }
    NR > 1 { for (k = 0; k < 2; ++k) { c = k == 0 ? cx : cy; a = $c / 1e-300; b = $(c + half) / 1e-6;
               if (abs(a - b) > d[k]) d[k] = abs(a - b); if (abs(b) > u[k]) u[k] = abs(b) } n++ }
    END { ex = d[0] / u[0]; ey = d[1] / u[1]; printf "%d points, largest difference of u / sigma: %.3g of u_x, %.3g of u_y\n", n, ex, ey
          exit !(n > 0 && cx > 0 && cy > 0 && u[1] > 0 && ex < 1e-6 && ey < 1e-6) }'
