#!/usr/bin/env bash
# The calibrated bilinear bond (doc/theory.md §3.2-§3.4) beside the paper's
# brittle bond, with both solvers, on the cases beyond B5's straight crack:
#   sent      : benchmarks/sent/sent.prm (edge crack a/W = 0.3, 0.5 mm cells)
#   inclined  : inclined_45.prm (a 45-degree centre crack, 1 mm cells; the
#               MTS onset and kink angle)
#   distorted : B5 on 100 x 100 cells with every interior vertex moved by up
#               to 0.2 of its shortest edge (Mesh/Random distortion = 0.2)
# at m = 3 and 4, load steps of 0.025 (load factor 1 = the LEFM / MTS onset)
# to 2; and the paper's scenes as they are (regression):
#   b2 : the default scene (B2 on the locally refined plate with a hole, 20 steps)
#   b3 : B3 model A (pre-cracked plate with a hole, 20 steps)
#   b4 : B4 model A (rock with two cracks, compression ramp; ADR only)
# Laws: brittle (the continuum s0, the paper's) and bilinear (the discrete
# calibration s*, alpha = 0.5). Solvers: ADR and the implicit SLA (CHOLMOD,
# 32 teeth), both with the elastic shortcut (not on B4's ramp).
#   benchmarks/bilinear/run.sh            (after `make build`; PDFE=... for another binary)
# CASES="sent b2", MS="3", SOLVERS="adr" run a subset; each run replaces its
# row of results/runs.csv. Writes results/<case>/, results/<case>.log and
# results/table.md (table.py).
set -u
source "$(dirname "$0")/../run_case.sh"
csv=$out/runs.csv
[ -f "$csv" ] || echo "case,scene,m,law,solver,status,seconds" > "$csv"
# one SCENE M LAW SOLVER FILE ARGS...: one run, its row in runs.csv
one() {
  local scene=$1 m=$2 law=$3 solver=$4 file=$5
  shift 5
  local args=()
  case $law in
    brittle)  args=(--set "Fracture/Critical stretch=exact") ;;
    bilinear) args=(--set "Fracture/Critical stretch=discrete" --set "Fracture/Bond law=bilinear") ;;
  esac
  case $solver in
    sla) args+=(--set Solver/Method=implicit --set "Solver/Linear solver=direct") ;;
  esac
  local case=${scene}_m${m}_${law}_$solver
  echo "$case"
  run_case "$case" ${file:+"$file"} "$@" "${args[@]}" --set "Output/Frames=final"
  sed -i "/^$case,/d" "$csv"
  echo "$case,$scene,$m,$law,$solver,$status,$seconds" >> "$csv"
}
for scene in ${CASES:-sent inclined distorted b2 b3 b4}; do
  for law in brittle bilinear; do
    case $scene in
      sent|inclined|distorted)
        case $scene in
          sent)      file=$here/../sent/sent.prm; extra=() ;;
          inclined)  file=$here/inclined_45.prm; extra=() ;;
          distorted) file=$here/../b5_griffith/b5_100.prm; extra=(--set "Mesh/Random distortion=0.2") ;;
        esac
        for m in ${MS:-3 4}; do
          for solver in ${SOLVERS:-adr sla}; do
            one "$scene" "$m" "$law" "$solver" "$file" "${extra[@]}" --set "Peridynamics/Horizon factor=$m" \
              --set "Loading/Load steps=80" --set "Loading/Final load factor=2" --set "Loading/Elastic shortcut=true" \
              --set "Output/Damage maps=1" --set "Output/Edge profiles="
          done
        done ;;
      b2)
        for solver in ${SOLVERS:-adr sla}; do
          one b2 3 "$law" "$solver" "" --set "Loading/Elastic shortcut=true"
        done ;;
      b3)
        one b3 3 "$law" adr "$here/../b3_precracked_hole/b3_model_a.prm" --set "Loading/Elastic shortcut=true" ;;
      b4)
        one b4 3 "$law" adr "$here/../b4_rock_two_cracks/b4_model_a.prm" ;;
      *) echo "unknown case '$scene'"; exit 2 ;;
    esac
  done
done
/usr/bin/python3 "$here/table.py" "$out"
