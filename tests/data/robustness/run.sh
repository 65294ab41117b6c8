#!/bin/bash
# Runs every robustness scene with ADR and the implicit solver (direct, cg-amg):
#   tests/data/robustness/run.sh [PDFE] [OUT]
# PDFE defaults to build/pdfe, OUT to /tmp/robust; one folder OUT/<case>_<solver>
# each with log.txt, stderr.txt, rc.txt and wall.txt next to pdfe's output.
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${1:-$here/../../../build/pdfe}
out=${2:-/tmp/robust}
cases=${CASES:-"l_panel_roller l_panel_clamped_disp sent_traction sent_displacement piece_comes_loose precrack_cuts_free_body"}
for c in $cases; do
  for s in adr direct cg-amg; do
    case $s in
      adr) opts=(--set Solver/Method=adr) ;;
      *)   opts=(--set Solver/Method=implicit --set "Solver/Linear solver=$s") ;;
    esac
    d=$out/${c}_$s
    rm -rf "$d"; mkdir -p "$d"
    start=$(date +%s.%N)
    timeout 300 "$pdfe" "$here/$c.prm" "${opts[@]}" --output "$d" --threads 2 >"$d/log.txt" 2>"$d/stderr.txt"
    echo $? >"$d/rc.txt"
    echo "$(date +%s.%N) - $start" | bc >"$d/wall.txt"
    echo "$c $s rc=$(cat "$d/rc.txt") wall=$(cat "$d/wall.txt")"
  done
done
