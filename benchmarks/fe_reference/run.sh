#!/usr/bin/env bash
# The FE reference (Q2, CG + ML AMG) on B1, both preconditioners
# (FE reference/Preconditioner = amg-translations, the path before issue 15,
# and amg-rigid, the rigid-body modes) at FE mesh levels 3-6, in one run:
#   benchmarks/fe_reference/run.sh        (after `make build`; about 8 minutes on 2 cores)
# Level L is the B1 scene (benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm)
# with Mesh/Global refinements = L - 1 and its FE reference/Refinements = 1, so
# level 5 is the scene as it stands (the default refinement: 56,128 FE cells).
# FE only (Peridynamics/Enabled = false). Each configuration runs REPEATS
# times (default 2), old and new in turn; the table takes the run with the
# smaller FE time. Writes results/fe_reference.csv (every run),
# results/table.md and results/run.log; runs/ (not in git) holds the outputs.
set -u
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
scene=$here/../b1_plate_hole_elastic/b1_locally_refined.prm
repeats=${REPEATS:-2}
out=$here/results
runs=$here/runs
mkdir -p "$out" "$runs"
log=$out/run.log
csv=$out/fe_reference.csv

# value of "key" in a summary.json (one key per line)
value() { sed -n "s/^  \"$2\": \(.*\)$/\1/p" "$1" | sed 's/,$//; s/"//g'; }

{
  echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB, $(. /etc/os-release; echo "$PRETTY_NAME")"
  echo "pdfe: $("$pdfe" --version 2>&1 | head -n 1), git $(git -C "$here" rev-parse --short HEAD)"
  echo "start: $(date -Iseconds), load average $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$log"

echo "level,preconditioner,repeat,cells,dofs,iterations,setup_s,assembly_s,solve_s,amg_setup_s,fe_s,peak_rss_mib,stress_concentration_fe" > "$csv"
for level in 3 4 5 6; do
  for repeat in $(seq 1 "$repeats"); do
    for p in amg-translations amg-rigid; do
      run=$runs/level${level}_${p}_$repeat
      rm -rf "$run"
      /usr/bin/time -v -o "$run.time" "$pdfe" "$scene" --set "Mesh/Global refinements=$((level - 1))" \
        --set "Peridynamics/Enabled=false" --set "Output/Plots=false" \
        --set "FE reference/Preconditioner=$p" --output "$run" > "$run.log" 2>&1 ||
        { echo "level $level $p failed: $(tail -n 1 "$run.log")" | tee -a "$log"; continue; }
      s=$run/summary.json
      rss=$(awk -F: '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$run.time")
      row="$level,$p,$repeat,$(value $s fe_reference_cells),$(value $s fe_dofs),$(value $s fe_iterations),$(value $s fe_setup_seconds),$(value $s fe_assembly_seconds),$(value $s fe_solve_seconds),$(value $s fe_amg_setup_seconds),$(value $s fe_seconds),$rss,$(value $s stress_concentration_fe)"
      echo "$row" >> "$csv"
      echo "$row" | tee -a "$log"
    done
  done
done
echo "end: $(date -Iseconds), load average $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"

# the table: per level and preconditioner the run with the smallest FE time
awk -F, 'NR > 1 {
    k = $1 "," $2
    if (!(k in best) || $11 < fe[k]) { best[k] = $0; fe[k] = $11 }
  }
  END {
    print "| level | FE cells | DoFs | preconditioner | CG iterations | set-up [s] | assembly [s] | solve [s] (of it AMG set-up) | FE total [s] | peak RSS [MiB] | old / new |"
    print "|---|---|---|---|---|---|---|---|---|---|---|"
    for (level = 3; level <= 6; ++level) {
      o = best[level ",amg-translations"]; n = best[level ",amg-rigid"]
      split(o, a, ","); split(n, b, ",")
      if (o != "") printf "| %d | %s | %s | amg-translations | %d | %.2f | %.2f | %.2f (%.2f) | %.2f | %.0f | |\n", level, a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12]
      if (n != "") printf "| %d | %s | %s | amg-rigid | %d | %.2f | %.2f | %.2f (%.2f) | %.2f | %.0f | %s |\n", level, b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], (o != "" ? sprintf("%.2f", a[11] / b[11]) : "")
    }
  }' "$csv" | tee "$out/table.md"
