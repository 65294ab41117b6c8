#!/usr/bin/env bash
# same_fe_answer.sh WORKDIR PDFE SCENE [ARGS...]
# Runs the scene with FE reference/Preconditioner = amg-translations (the FE
# reference before issue 15) and = amg-rigid (the rigid-body modes): the FE
# answer, error_u_rel_l2 and the stress concentrations, must agree to 6
# significant digits (relative difference below 5e-7), both computed here.
set -u
work=$1 pdfe=$2
shift 2
for p in amg-translations amg-rigid; do
  rm -rf "$work/$p"
  "$pdfe" "$@" --set "FE reference/Preconditioner=$p" --set "Output/Plots=false" \
    --output "$work/$p" > /dev/null || { echo "run with $p failed"; exit 1; }
done
# the numbers of "key" in a summary.json (one key per line; an array gives several)
values() { sed -n "s/^  \"$2\": \(.*\)$/\1/p" "$1" | tr -d '[],' | tr ' ' '\n' | grep .; }
failed=0
for key in error_u_rel_l2 stress_concentration_fe stress_concentration_fe_points stress_concentration_pd fe_iterations; do
  old=$(values "$work/amg-translations/summary.json" $key)
  new=$(values "$work/amg-rigid/summary.json" $key)
  [ -n "$old" ] && [ "$(echo "$old" | wc -l)" -eq "$(echo "$new" | wc -l)" ] ||
    { echo "$key: missing or of different length"; failed=1; continue; }
  if [ $key = fe_iterations ]; then  # reported, not compared
    echo "$key: amg-translations $old, amg-rigid $new"
    continue
  fi
  paste <(echo "$old") <(echo "$new") | awk -v key=$key '{
    d = $1 - $2; if (d < 0) d = -d; m = $1 < 0 ? -$1 : $1
    rel = m > 0 ? d / m : d
    printf "%s: amg-translations %.10g, amg-rigid %.10g, relative difference %.2g\n", key, $1, $2, rel
    if (!(rel < 5e-7)) exit 1 }' || failed=1
done
exit $failed
