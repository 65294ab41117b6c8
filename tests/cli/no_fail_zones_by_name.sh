#!/usr/bin/env bash
# no_fail_zones_by_name.sh PDFE WORK SCENE DATA
# Fracture/No-fail zones picks its boundaries as the loads do: the 3 x 2
# rectangle (refined twice, pulled apart in x so that bonds break) with its
# left and right layers (3 mm) unbreakable by the Gmsh physical groups 'left'
# and 'right', and by the Abaqus node sets 'Left' and 'Right' of the same
# rectangle, ends as with x=min and x=max (the same load history and final
# damage), and not as without the zones (more bonds break).
set -u
pdfe=$1 work=$2 scene=$3 data=$4
run() {
  name=$1 mesh=$2 supports=$3
  shift 3
  out=$work/out_no_fail_$name
  rm -rf "$out"
  "$pdfe" "$scene" --set Mesh/Source=file --set "Mesh/File=$data/$mesh" --set "Mesh/Length unit=1e-3" \
    --set "Mesh/Global refinements=2" --set "Loads/Traction=" --set "Loads/Prescribed displacement=$supports" \
    --set Fracture/Enabled=true --set Output/Plots=false "$@" --output "$out" > "$out.log" 2>&1 ||
    { echo "$name: exit $?: $(tail -1 "$out.log")"; exit 1; }
  echo "$name: $(grep -o '"broken_bonds": [0-9]*' "$out/summary.json")"
}
gmsh="left: 0, free; right: 1e-4*t, free; bottom: free, 0"
run geometric rectangle_3x2_mm_named.msh "$gmsh" --set "Fracture/No-fail zones=x=min: 0.003; x=max: 0.003"
run gmsh_names rectangle_3x2_mm_named.msh "$gmsh" --set "Fracture/No-fail zones=left: 0.003; right: 0.003"
run abaqus_names rectangle_3x2_mm_sets.inp "Left: 0, free; Right: 1e-4*t, free; Bottom: free, 0" \
  --set "Fracture/No-fail zones=left: 0.003; RIGHT: 0.003"
run none rectangle_3x2_mm_named.msh "$gmsh"
g=$work/out_no_fail_geometric
for name in gmsh_names abaqus_names; do
  o=$work/out_no_fail_$name
  # (the header names the supports as each mesh does)
  cmp -s <(tail -n +2 "$o/load_steps.csv") <(tail -n +2 "$g/load_steps.csv") && cmp -s "$o/damage_map_final.csv" "$g/damage_map_final.csv" ||
    { echo "$name: not the run with x=min and x=max"; exit 1; }
done
cmp -s <(tail -n +2 "$work/out_no_fail_none/load_steps.csv") <(tail -n +2 "$g/load_steps.csv") &&
  { echo "without the zones: the same run, the zones did nothing"; exit 1; }
echo "by name as by x=min, x=max; not as without zones"
