# Sourced by the run.sh of the adaptive benchmarks (benchmarks/*_adaptive/),
# after prepare.sh:
#   pair NAME SCENE [ARGS...]   runs SCENE all-PD (NAME_pd), as the hybrid
#                               with every cell PD (NAME_hybrid_all: the
#                               same linearised PD rows and the same solver
#                               as the adaptive run, no FE cell), and as the
#                               adaptive hybrid from an all-FE start
#                               (NAME_adaptive), all with ARGS, one after
#                               the other, and appends the rows to
#                               results/table.md
#   variant NAME REFERENCE SCENE [ARGS...]   one run as given, its wall time
#                               against the run REFERENCE (one row)
#   adaptive NAME REFERENCE SCENE [ARGS...]  the same as the adaptive hybrid
# Rows: status, last equilibrium load factor, crack extent, deviation (26),
# fracture work, broken bonds, switches, PD cells at the end (of all),
# wall time and its ratio to the all-PD run of the pair.
# a summary entry, empty when the run has none
v() { value "$@" || true; }
hybrid_args=(--set Coupling/Method=splice --set "Coupling/PD region=none" --set Coupling/Adaptive=true)
echo "| run | status | last equilibrium | crack x [mm] | Δc [mm] | fracture work [mJ] | bonds | first switch | switches | PD cells at the end | PD mean | wall [s] | all-PD / this |" > "$results/table.md"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|" >> "$results/table.md"
one() {
  local out=$1 scene=$2
  shift 2
  echo "== $out"
  "$pdfe" ${scene:+"$scene"} --output "$results/$out" "$@" > "$results/$out.log" 2>&1 || true
  tail -1 "$results/$out.log"
}
row() {
  local out=$1 reference=$2
  local pd_final pd_mean
  pd_final=$(v "$out" pd_fraction_final)
  pd_mean=$(v "$out" pd_fraction_mean)
  awk -v o="$out" -v s="$(v "$out" status)" -v l="$(v "$out" largest_equilibrium_load_factor)" \
      -v x0="$(v "$out" crack_x_min)" -v x1="$(v "$out" crack_x_max)" -v dc="$(v "$out" crack_deviation)" \
      -v w="$(v "$out" fracture_work)" -v b="$(v "$out" broken_bonds)" -v f="$(v "$out" first_switch_load_factor)" \
      -v n="$(v "$out" switch_events)" -v c="$(v "$out" pd_cells_final)" -v cells="$(v "$out" n_cells)" \
      -v pf="$pd_final" -v pm="$pd_mean" -v t="$(v "$out" wall_seconds)" -v t0="$(v "$reference" wall_seconds)" 'BEGIN {
    pdc = c == "" ? "all " cells : sprintf("%d (%.1f %%)", c, 100 * pf)
    printf "| %s | %s | %.3g | %.1f .. %.1f | %.2f | %.3g | %d | %s | %s | %s | %s | %.2f | %.2f |\n", o, s, l, 1e3 * x0, 1e3 * x1,
      1e3 * dc, 1e3 * w, b, f == "" ? "—" : sprintf("%.3g", f), n == "" ? "—" : n, pdc, pm == "" ? "—" : sprintf("%.1f %%", 100 * pm), t, t0 / t
  }' >> "$results/table.md"
}
pair() {
  local name=$1 scene=$2
  shift 2
  one "${name}_pd" "$scene" "$@"
  one "${name}_hybrid_all" "$scene" "$@" --set Coupling/Method=splice --set "Coupling/PD region=all"
  one "${name}_adaptive" "$scene" "$@" "${hybrid_args[@]}"
  row "${name}_pd" "${name}_pd"
  row "${name}_hybrid_all" "${name}_pd"
  row "${name}_adaptive" "${name}_pd"
}
variant() {
  local name=$1 reference=$2 scene=$3
  shift 3
  one "$name" "$scene" "$@"
  row "$name" "$reference"
}
adaptive() {
  local name=$1 reference=$2 scene=$3
  shift 3
  variant "$name" "$reference" "$scene" "$@" "${hybrid_args[@]}"
}
