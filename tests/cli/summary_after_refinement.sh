#!/usr/bin/env bash
# summary_after_refinement.sh PDFE WORK
# The adaptive hybrid of B2 coarse from its mesh without the band (640 cells),
# switching cells refined once (Coupling/Refinement levels = 1), 4 load steps:
# the first step refines. Stopped by SIGTERM in the second step, its
# summary.json describes the mesh, model and hybrid as they are, those of the
# last "refined:" line of the log (and of the last switch for pd_cells and
# hybrid_unknowns), not those of the set-up (640 cells, 640 particles, 5372
# bonds, which the summary kept before: only a normal end refreshed them).
set -u
pdfe=$1 work=$2
b2=$(dirname "$0")/../../benchmarks/b2_plate_hole_brittle/b2_coarse.prm
out=$work/out_summary_after_refinement
rm -rf "$out"
"$pdfe" "$b2" --set Solver/Method=adr --set Coupling/Method=splice --set "Coupling/PD region=none" \
  --set Coupling/Adaptive=true --set "Mesh/Local refinement/Levels=0" --set "Coupling/Refinement levels=1" \
  --set "Peridynamics/Horizon=0.0036645188392719153" --set "Loading/Load steps=4" --set Output/Plots=false \
  --output "$out" > "$out.log" 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  grep -q '^  step 1 of 4:' "$out.log" && break
  kill -0 $pid 2> /dev/null || break
  sleep 0.1
done
kill -TERM $pid
wait $pid
status=$?
[ "$status" -eq 3 ] || { echo "exit status $status, expected 3"; tail -3 "$out.log"; exit 1; }
value() { grep -o "\"$1\": [0-9]*" "$out/summary.json" | head -1 | sed 's/.*: //'; }
refined=$(grep '^    refined: ' "$out.log" | tail -1)
[ -n "$refined" ] || { echo "no refinement in the log"; exit 1; }
echo "last:$refined"
expected=$(printf '%s' "$refined" | sed -E 's/.*-> ([0-9]+) cells \(([0-9]+) particles, ([0-9]+) bonds\), ([0-9]+) PD cells, ([0-9]+) hybrid unknowns.*/\1 \2 \3 \4 \5/')
read -r cells particles bonds pd unknowns <<< "$expected"
# a switch after the last refinement: "now N PD cells of M (U unknowns)"
if switch=$(sed -n '/^    refined: /,$p' "$out.log" | grep -o 'now [0-9]* PD cells of [0-9]* ([0-9]* unknowns)' | tail -1) && [ -n "$switch" ]; then
  read -r pd unknowns <<< "$(printf '%s' "$switch" | sed -E 's/now ([0-9]+) PD cells of [0-9]+ \(([0-9]+) unknowns\)/\1 \2/')"
fi
fail=0
for pair in n_cells:$cells n_particles:$particles n_bonds:$bonds pd_cells:$pd hybrid_unknowns:$unknowns; do
  key=${pair%%:*} want=${pair#*:} got=$(value "${pair%%:*}")
  echo "$key: summary $got, the model $want"
  [ "$got" = "$want" ] || fail=1
done
exit $fail
