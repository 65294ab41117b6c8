#!/usr/bin/env bash
# with_bad_file.sh KIND FILE COMMAND [ARGS...]
# Writes a broken input of KIND to FILE, then runs COMMAND:
#   nul             a scene with a NUL byte in an entry name
#   ten_megabytes   a scene whose Material/Thickness is 10 MB long
#   truncated_inp   the first 2000 bytes of the L-panel's Abaqus file (in a node line)
#   truncated_inp_element  the L-panel's Abaqus file cut inside the element line of line 5407
#   inp_undefined_node     the 3 x 2 mm Abaqus rectangle with node 12 deleted
#   collapsed_quad  the 3 x 2 mm Gmsh rectangle with vertex 2 moved onto vertex 1
#   inp_cut_in_part the 3 x 2 mm Abaqus rectangle cut after element line 3 of 6, inside its *PART
#   msh_cut_in_elements    the 3 x 2 mm Gmsh rectangle (format 2.2) cut after element line 13 of 16
#   msh41_cut_in_nodes     the 4 x 2 mm Gmsh rectangle (format 4.1) cut inside the coordinates of node 7
set -eu
kind=$1 file=$2
shift 2
data=$(dirname "$0")/../data
case $kind in
  nul) printf 'subsection Material\n  set Young\000s modulus = 1\nend\n' > "$file" ;;
  ten_megabytes) { printf 'subsection Material\n  set Thickness = '; head -c 10000000 /dev/zero | tr '\000' x; printf '\nend\n'; } > "$file" ;;
  truncated_inp) head -c 2000 "$data/robustness/l_panel.inp" > "$file" ;;
  truncated_inp_element) { head -n 5406 "$data/robustness/l_panel.inp"; printf '1462, 521,'; } > "$file" ;;
  inp_undefined_node) sed '/^12, 30, 20$/d' "$data/rectangle_3x2_mm.inp" > "$file" ;;
  collapsed_quad) sed '/^\$Nodes/,/^\$EndNodes/s/^2 10 0 0$/2 0 0 0/' "$data/rectangle_3x2_mm.msh" > "$file" ;;
  inp_cut_in_part) sed '/^4, 5, 6, 10, 9$/,$d' "$data/rectangle_3x2_mm.inp" > "$file" ;;
  msh_cut_in_elements) sed '/^14 3 2 1 1 5 6 10 9$/,$d' "$data/rectangle_3x2_mm.msh" > "$file" ;;
  msh41_cut_in_nodes) { head -n 43 "$data/rectangle_4x2_mm_v41.msh"; printf '29.99'; } > "$file" ;;
  *) echo "with_bad_file.sh: unknown kind '$kind'"; exit 1 ;;
esac
set +e
"$@"
