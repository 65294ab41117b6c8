#!/bin/bash
# Peak resident memory of pdfe per PD particle (benchmarks/memory/README.md).
#
#   benchmarks/memory/run.sh                 the table of the README (about 10 min on one core, up to ~5 GB)
#   SIZES="316 500" CASES="adr:3" benchmarks/memory/run.sh     a quick look
#
# Environment:
#   PDFE     the pdfe binary (default: build-dev/pdfe of this checkout; copy it
#            with its libpdfe_core.so elsewhere if the build tree may change,
#            and set LD_LIBRARY_PATH to that folder)
#   SIZES    n of the n x n meshes (default "316 500 707 1000": 1e5 .. 1e6 particles)
#   CASES    method:m pairs (default "adr:3 adr:5 implicit:3 implicit:5")
#   MAX_GB   skip a run whose estimated peak exceeds this (default 12)
#   OUT      folder of the runs and results (default /tmp/pdfe_memory)
#
# Each run is one thread (--threads 1) under nice, on benchmarks/memory/square.prm
# (a unit square of n x n randomly distorted quads, pure tension, no FE
# reference, no plots, solver tolerance 0.5 so that ADR stops after a few
# iterations and CG after a few: the memory of a run does not depend on how
# long it iterates). Measured: /usr/bin/time -v's "Maximum resident set size"
# of the whole process, and VmRSS sampled every 0.1 s with the log line
# current at each sample (the phase where the peak occurs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build-dev/pdfe}
out=${OUT:-/tmp/pdfe_memory}
sizes=${SIZES:-"316 500 707 1000"}
cases=${CASES:-"adr:3 adr:5 implicit:3 implicit:5"}
max_gb=${MAX_GB:-12}
mkdir -p "$out"
csv=$out/results.csv
echo "method,m,n,particles,family_entries,entries_per_particle,peak_rss_mib,bytes_per_particle,wall_s,peak_phase" > "$csv"
phases=$out/phases.csv
echo "method,m,n,particles,mesh_mib,model_mib,solver_and_solve_mib,output_mib" > "$phases"

# estimated peak [GB] from the measured slopes (README), to skip runs that do not fit
estimate() { # method m particles
  awk -v method="$1" -v m="$2" -v n="$3" 'BEGIN {
    kb = method == "adr" ? (m <= 3 ? 3.0 : 5.5) : (m <= 3 ? 6.5 : 14);
    print 0.2 + n * kb * 1024 / 1e9 }'
}

for c in $cases; do
  method=${c%%:*}; m=${c##*:}
  for n in $sizes; do
    particles=$((n * n))
    est=$(estimate "$method" "$m" "$particles")
    if awk -v e="$est" -v g="$max_gb" 'BEGIN { exit !(e > g) }'; then
      echo "skip $method m=$m n=$n: about $est GB > MAX_GB=$max_gb"
      continue
    fi
    run=$out/${method}_m${m}_n${n}
    rm -rf "$run"; mkdir -p "$run"
    # the log, each line with its time (stdbuf: line-buffered stdout), and
    # VmRSS [kB] every 0.1 s, both with bash's clock (no processes started per sample)
    # (sh writes its process id, which exec hands on to stdbuf and pdfe)
    nice /usr/bin/time -v -o "$run/time.txt" sh -c 'echo $$ > "$0"; exec stdbuf -oL "$@"' "$run/pid" \
      "$pdfe" "$here/square.prm" --threads 1 -o "$run/out" \
      --set "Mesh/Rectangle/Subdivisions=$n, $n" --set "Peridynamics/Horizon factor=$m" \
      --set "Solver/Method=$method" 2>&1 |
      while IFS= read -r line; do printf '%s %s\n' "$EPOCHREALTIME" "$line"; done > "$run/log.txt" &
    : > "$run/rss.txt"
    pid=
    for _ in $(seq 500); do
      [ -s "$run/pid" ] && pid=$(cat "$run/pid") && break
      sleep 0.02
    done
    while [ -n "$pid" ] && [ -r "/proc/$pid/status" ]; do
      while read -r key value _; do
        [ "$key" = VmRSS: ] && printf '%s %s\n' "$EPOCHREALTIME" "$value" >> "$run/rss.txt"
      done < "/proc/$pid/status" 2>/dev/null || true
      sleep 0.1
    done
    wait
    peak_kb=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$run/time.txt")
    wall=$(awk '/Elapsed/ { n = split($NF, t, ":"); s = 0; for (k = 1; k <= n; ++k) s = 60 * s + t[k]; print s }' "$run/time.txt")
    entries=$(awk -F'[:,]' '/"n_bonds"/ { gsub(/ /, "", $2); print 2 * $2 }' "$run/out/summary.json")
    # the phase of the peak: the last log line before the first sample at 99 % of the largest
    phase=$(awk 'NR == FNR { if ($2 > top) top = $2; t[NR] = $1; r[NR] = $2; next }
                 { lt[++nl] = $1; $1 = ""; ll[nl] = $0 }
                 END { for (k = 1; r[k] < 0.99 * top; ++k); at = t[k];
                       line = "(start)"; for (j = 1; j <= nl && lt[j] <= at; ++j) line = ll[j];
                       gsub(/^ +/, "", line);
                       if (line ~ /^step /) print "output (after the last step)";
                       else if (line ~ /^peridynamics:/) print "solver set-up and solve";
                       else if (line ~ /^mesh:/) print "PD model set-up";
                       else print "start-up and mesh" }' "$run/rss.txt" "$run/log.txt")
    awk -v method="$method" -v m="$m" -v n="$n" -v p="$particles" -v e="$entries" -v kb="$peak_kb" -v w="$wall" -v ph="$phase" \
      'BEGIN { printf "%s,%s,%s,%d,%d,%.2f,%.0f,%.0f,%.1f,%s\n", method, m, n, p, e, e / p, kb / 1024, kb * 1024 / p, w, ph }' >> "$csv"
    tail -n 1 "$csv"
    # the largest VmRSS of each phase, the phases ended by the log lines "mesh:" (the
    # mesh built), "peridynamics:" (the model: particles, family, bonds), the first
    # "step" (the solver made and run) and the end of the process (the output)
    awk -v head="$method,$m,$n,$particles" '
      NR == FNR { $1 = $1; split($0, w, " "); if (w[2] == "mesh:" && !t1) t1 = w[1];
                  else if (w[2] == "peridynamics:" && !t2) t2 = w[1]; else if (w[2] == "step" && !t3) t3 = w[1]; next }
      { p = $1 <= t1 ? 1 : $1 <= t2 ? 2 : $1 <= t3 ? 3 : 4; if ($2 > top[p]) top[p] = $2 }
      function mib(k) { return k > 0 ? sprintf("%.0f", k / 1024) : "" }  # empty: no sample in a phase under 0.1 s
      END { printf "%s,%s,%s,%s,%s\n", head, mib(top[1]), mib(top[2]), mib(top[3]), mib(top[4]) }' \
      "$run/log.txt" "$run/rss.txt" >> "$phases"
  done
done

# the fixed part and the slope per particle: a least-squares line through the runs of each case
{
  echo "| method | m | n x n | particles | family entries / particle | peak RSS [MiB] | peak RSS / particle [B] | wall [s] | peak during |"
  echo "|---|---|---|---|---|---|---|---|---|"
  tail -n +2 "$csv" | awk -F, '{ printf "| %s | %s | %s² | %d | %.1f | %d | %d | %.1f | %s |\n", $1, $2, $3, $4, $6, $7, $8, $9, $10 }'
  echo
  echo "| method | m | fixed part [MiB] | slope [B / particle] | runs |"
  echo "|---|---|---|---|---|"
  tail -n +2 "$csv" | awk -F, '{ k = $1 " | " $2; n[k]++; x = $4; y = $7 * 1048576;
      sx[k] += x; sy[k] += y; sxx[k] += x * x; sxy[k] += x * y }
    END { for (k in n) if (n[k] > 1) { b = (n[k] * sxy[k] - sx[k] * sy[k]) / (n[k] * sxx[k] - sx[k] * sx[k]);
            a = (sy[k] - b * sx[k]) / n[k]; printf "| %s | %.0f | %.0f | %d |\n", k, a / 1048576, b, n[k] } }' | sort
  echo
  echo "Largest sampled VmRSS [MiB] in each phase:"
  echo
  echo "| method | m | particles | mesh | PD model | solver set-up + solve | output |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$phases" | awk -F, '{ printf "| %s | %s | %d | %s | %s | %s | %s |\n", $1, $2, $4, $5, $6, $7, $8 }'
} > "$out/results.md"
cat "$out/results.md"
