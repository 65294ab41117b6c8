# Command-line tests: bad input exits with status 2, a one-line message that
# names the value and where it came from, and writes nothing.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
set(scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(small ${scenes}/small.prm)

# pdfe_bad_input(NAME REGEX ARGS...): pdfe ARGS --output <work>/NAME must fail with status 2
function(pdfe_bad_input name regex)
  add_test(NAME cli.bad_input.${name}
    COMMAND ${expect} 2 "${regex}" ${work}/out_${name} $<TARGET_FILE:pdfe> --output ${work}/out_${name} ${ARGN})
endfunction()

pdfe_bad_input(missing_scene "cannot read scene file '/nonexistent/scene.prm': no such file"
  /nonexistent/scene.prm)
pdfe_bad_input(unreadable_scene "cannot read scene file '${scenes}'" ${scenes})
# an unknown subsection or entry is named with the closest declared ones (issue
# 31, 10f; before: deal.II's "Line <4> of file <...: There is no such
# subsection to be entered: Materials", "Line <3> of file <...>: No entry with
# name <Youngs modulus> was declared in the current subsection.", and for
# --set "You can't ask for entry <Horizon factr> you have not yet declared.")
pdfe_bad_input(unknown_subsection "unknown_subsection.prm:4: subsection Materials: no such subsection at the top level$<SEMICOLON> did you mean 'Material'\\?$"
  ${scenes}/unknown_subsection.prm)
pdfe_bad_input(unknown_entry "unknown_entry.prm:3: Material/Youngs modulus: no such entry in Material$<SEMICOLON> did you mean 'Young's modulus'\\?$"
  ${scenes}/unknown_entry.prm)
pdfe_bad_input(unknown_override "command line \\(--set Material/Colour\\): Material/Colour: no such entry in Material \\(Material has the entries 'Fracture energy', 'Poisson's ratio', 'Thickness' and 'Young's modulus'\\)$"
  ${small} --set "Material/Colour=red")
pdfe_bad_input(misspelt_override "command line \\(--set Peridynamics/Horizon factr\\): Peridynamics/Horizon factr: no such entry in Peridynamics$<SEMICOLON> did you mean 'Horizon factor'\\?$"
  ${small} --set "Peridynamics/Horizon factr=3")
pdfe_bad_input(misspelt_override_subsection "command line \\(--set Mesh/Rectangl/Subdivisions\\): subsection Mesh/Rectangl: no such subsection in Mesh$<SEMICOLON> did you mean 'Rectangle'\\?$"
  ${small} --set "Mesh/Rectangl/Subdivisions=4, 4")
pdfe_bad_input(negative_modulus "negative_modulus.prm:2: Material/Young's modulus = -30e9: must be > 0"
  ${scenes}/negative_modulus.prm)
pdfe_bad_input(zero_thickness "command line \\(--set Material/Thickness\\): Material/Thickness = 0: must be > 0"
  ${small} --set "Material/Thickness=0")
pdfe_bad_input(zero_horizon_factor "Peridynamics/Horizon factor = 0: must be > 0"
  ${small} --set "Peridynamics/Horizon factor=0")
pdfe_bad_input(infinite_traction "Loads/Traction = .*normal stress 'inf' is not a finite number"
  ${small} --set "Loads/Traction=y=max: normal inf")
pdfe_bad_input(nan_traction "Loads/Traction = .*'nan, 0' is neither"
  ${small} --set "Loads/Traction=y=max: nan, 0")
pdfe_bad_input(poisson_ratio "Material/Poisson's ratio = 0.3: the bond-based PD model in plane stress has nu = 1/3"
  ${small} --set "Material/Poisson's ratio=0.3")
pdfe_bad_input(missing_mesh "cannot read mesh file '/nonexistent/plate.msh'"
  ${small} --set "Mesh/Source=file" --set "Mesh/File=/nonexistent/plate.msh")
pdfe_bad_input(unreadable_mesh "cannot read mesh file '${scenes}'"
  ${small} --set "Mesh/Source=file" --set "Mesh/File=${scenes}")
pdfe_bad_input(unknown_mesh_format "small.prm'?.*Mesh/File.*\\.xyz"
  ${small} --set "Mesh/Source=file" --set "Mesh/File=${small}.xyz")
pdfe_bad_input(triangle_mesh "triangular cells; pdfe needs quadrilaterals"
  ${small} --set "Mesh/Source=file" --set "Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/triangles.msh")
pdfe_bad_input(missing_boundary_id "Loads/Traction: the mesh has no boundary id 7 \\(it has: 0, 1, 2, 3\\)"
  ${small} --set "Loads/Traction=id 7: normal 1e6")
pdfe_bad_input(boundary_line_not_on_mesh "Loads/Traction: no boundary face of the mesh lies on x=0.5"
  ${small} --set "Loads/Traction=x=0.5: normal 1e6")
pdfe_bad_input(horizon_too_small "Peridynamics/Horizon factor: the horizon .* leaves 64 of 64 particles without a bond .* m >= 2.51 would do$"
  ${small} --set "Peridynamics/Horizon factor=1.5")
# the hint names the smallest factor the set-up accepts (issue 31, 10c; before:
# "m >= 1.78 would do" on the 8 x 8 square, "m >= 1.54" on B2 coarse, both then
# refused for want of shear stiffness; now 2.51 and 2.56)
add_test(NAME cli.horizon_hint_is_accepted
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/horizon_hint.sh $<TARGET_FILE:pdfe> ${work} ${small} 1.5)
add_test(NAME cli.horizon_hint_is_accepted_b2_coarse
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/horizon_hint.sh $<TARGET_FILE:pdfe> ${work}
    ${PROJECT_SOURCE_DIR}/benchmarks/b2_plate_hole_brittle/b2_coarse.prm 1)
pdfe_bad_input(output_under_a_file "output directory '/etc/hostname/run' cannot be written"
  ${small} --output /etc/hostname/run)
pdfe_bad_input(unknown_option "command line: unknown option '--colour'" ${small} --colour)

add_test(NAME cli.print_parameters
  COMMAND sh -c "$<TARGET_FILE:pdfe> --print-parameters | grep -q 'set Horizon factor *= 3'")

# The coarse B1 variant (868 cells instead of 14,032): PD (m = 3, tensor
# correction) against the FE reference. Measured error_u_rel_l2 = 0.0279 on
# this mesh (0.0149 at 3,496 cells, 0.0135 at 14,032); the bound 0.035 leaves
# room for round-off-level changes but not for a lost correction (energy
# correction: 0.14, none: 0.15) or a broken transfer. The FE hole-edge stress
# converges to 3.36 (3.374 here); the PD one, from node averaging and FE
# differentiation, is measured 3.51.
set(b1 ${PROJECT_SOURCE_DIR}/benchmarks/b1_plate_hole_elastic)
add_test(NAME cli.b1_coarse
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b1_coarse
    "converged==true;error_u_rel_l2<0.035;stress_concentration_fe>3.33;stress_concentration_fe<3.42;stress_concentration_pd>3.3;stress_concentration_pd<3.7;n_cells==868"
    "fields.vtu fields.pvd fe_reference.vtu fe_reference.pvd profile_y_max.csv profile_x_min.csv"
    $<TARGET_FILE:pdfe> ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=2"
    --output ${work}/out_b1_coarse)

# HDF5 + XDMF instead of VTU + PVD
add_test(NAME cli.hdf5_output
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_hdf5 "converged==true"
    "fields.h5 fields.xdmf fe_reference.h5 fe_reference.xdmf"
    $<TARGET_FILE:pdfe> ${small} --set "Output/Format=hdf5" --set "FE reference/Enabled=true"
    --output ${work}/out_hdf5)

# no convergence within the iteration limit: exit status 1, and still a summary
add_test(NAME cli.no_convergence_exits_1
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 1 ${work}/out_no_convergence
    "converged==false;iterations==5" "summary.json"
    $<TARGET_FILE:pdfe> ${small} --set "Solver/Maximum iterations=5" --output ${work}/out_no_convergence)

# ADR at small strain (issue 31, item 6; doc/theory.md §2 "Small strains"):
# 1 Pa on the small scene (strain 2.4e-11) converges in the 53 iterations of
# 1 kPa, 55 at 1 MPa. Before, the force of x + u carried a round-off of 1e-16
# of the coordinates: 200,000 iterations without converging, exit 1.
add_test(NAME cli.adr_small_strain
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_adr_small_strain "converged==true;iterations<60"
    "summary.json" $<TARGET_FILE:pdfe> ${small} --set "Loads/Traction=y=max: normal 1; y=min: normal 1"
    --output ${work}/out_adr_small_strain)

# The FE reference's preconditioner changes the CG path, not the answer: on
# the coarse B1, amg-rigid (the rigid-body modes) and amg-translations (the
# FE reference before issue 15) give error_u_rel_l2 and the stress
# concentrations to 6 significant digits, both computed in the test.
add_test(NAME cli.b1_coarse_same_fe_answer_for_both_preconditioners
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_fe_answer.sh ${work}/out_same_fe_answer $<TARGET_FILE:pdfe>
    ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=2")

# results do not depend on the number of threads: bitwise identical fields
add_test(NAME cli.same_fields_for_1_and_2_threads
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_fields_for_threads.sh ${work} $<TARGET_FILE:pdfe>
    ${b1}/b1_irregular_sparse.prm --set "FE reference/Refinements=0" --set "Output/Plots=false")

# B1 locally refined at level 4: many cells are translates of another, and
# DataOut's FEValues reused the mapping data of whichever came before on its
# thread (one PD stress in 56,128 differed by one float ulp at 2 threads)
add_test(NAME cli.same_fields_for_1_and_2_threads_translated_cells
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_fields_for_threads.sh ${work}/threads_translated $<TARGET_FILE:pdfe>
    ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=4" --set "FE reference/Enabled=false"
    --set "Output/Plots=false")

# The same coarse B1 with the implicit solver (CG + AMG and the direct
# solver). Its stiffness takes the symmetric bond weight (V_i k_ij + V_j k_ji)/2
# where the paper's partial volumes are not symmetric, a slightly different
# model: measured error_u_rel_l2 = 0.0365 (ADR on symmetric partial volumes:
# 0.0353). The bound 0.04 rules out a lost correction (0.14) or a broken load.
foreach(linear cg-amg direct)
  add_test(NAME cli.b1_coarse_implicit_${linear}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b1_coarse_implicit_${linear}
      "converged==true;solver==implicit;linear_iterations>0;residual<1e-9;error_u_rel_l2<0.04;stress_concentration_pd>3.3;stress_concentration_pd<3.7;n_cells==868"
      "fields.vtu summary.json"
      $<TARGET_FILE:pdfe> ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=2"
      --set "Solver/Method=implicit" --set "Solver/Linear solver=${linear}"
      --output ${work}/out_b1_coarse_implicit_${linear})
endforeach()

set(b2 ${PROJECT_SOURCE_DIR}/benchmarks/b2_plate_hole_brittle)
set(check_end ${CMAKE_CURRENT_SOURCE_DIR}/check_end.sh)

# --- the PD/FE splice hybrid (doc/theory.md §17) ----------------------------
# B1-H: PD in a disc around the hole, FE outside; at most half the all-PD error
add_test(NAME cli.hybrid_b1 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_b1.sh $<TARGET_FILE:pdfe> ${work})
set(hybrid --set Solver/Method=implicit --set "Solver/Linear solver=direct" --set Coupling/Method=splice
  --set "Peridynamics/Stiffness correction=tensor")
# B1-H on the coarse B1 mesh (868 cells), free, clamped and distorted: the Q2
# hybrid against Q1, all-PD and the FE reference (issue 31 item 8)
add_test(NAME cli.hybrid_b1_coarse COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_b1_coarse.sh $<TARGET_FILE:pdfe> ${work})
# UMFPACK, GMRES + AMG and ADR (tolerance 1e-10) give the same B1-H
# displacements to 1e-6 (measured: 1.5e-9 .. 4.4e-9)
add_test(NAME cli.hybrid_solvers_agree
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_solvers_agree.sh $<TARGET_FILE:pdfe> ${work})
# the elastic shortcut changes only the elastic states (ADR: B2, B3, B5 coarse; implicit SLA: B2, B5 coarse; the hybrid: B2 coarse)
add_test(NAME cli.elastic_shortcut
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elastic_shortcut.sh $<TARGET_FILE:pdfe> ${work} adr
    ${b2}/b2_coarse.prm ${CMAKE_SOURCE_DIR}/benchmarks/b3_precracked_hole/b3_coarse.prm
    ${CMAKE_SOURCE_DIR}/benchmarks/b5_griffith/b5_coarse.prm)
add_test(NAME cli.elastic_shortcut_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elastic_shortcut.sh $<TARGET_FILE:pdfe> ${work} implicit
    ${b2}/b2_coarse.prm ${CMAKE_SOURCE_DIR}/benchmarks/b5_griffith/b5_coarse.prm)
# the shortcut keeps the failure load where the crack's first bond decides
# it (issue 31, item 12): the SENT plate on 30 x 60 cells in 2 steps to 1.5625
# (doc/theory.md §5.2, §12). Before ADR's damping weighed the relaxation's
# motion, the shortcut ended "done" at 1.5625 and the run without it
# "specimen_failed" there, its last equilibrium 0.78125.
add_test(NAME cli.elastic_shortcut_sent
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elastic_shortcut.sh $<TARGET_FILE:pdfe> ${work} adr ${scenes}/sent_small.prm)
# a ramp raises the load every iteration: the shortcut says it is not used, and the run goes on
add_test(NAME cli.elastic_shortcut_not_for_ramps
  COMMAND sh -c "$0 \"$@\" > ${work}/out_shortcut_ramp.log 2>&1; s=$?; tail -1 ${work}/out_shortcut_ramp.log; test $s -eq 0 && grep -q 'elastic shortcut: not used (a ramp raises the load every iteration)' ${work}/out_shortcut_ramp.log"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set Loading/Protocol=ramp --set "Loading/Ramp rate=1e-3"
    --set "Loading/Elastic shortcut=true" --set Output/Plots=false --output ${work}/out_shortcut_ramp)
add_test(NAME cli.elastic_shortcut_hybrid
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elastic_shortcut.sh $<TARGET_FILE:pdfe> ${work} hybrid ${b2}/b2_coarse.prm)
# a mesh of more than 65,536 cells: fields.vtu is written in pieces of that
# many cells (doc/theory.md §15), read back whole and against the edge profile
add_test(NAME cli.fields_in_pieces
  COMMAND sh -c "$0 \"$@\" > /dev/null && python3 ${CMAKE_CURRENT_SOURCE_DIR}/vtu_pieces.py ${work}/out_pieces 90000 2"
    $<TARGET_FILE:pdfe> ${PROJECT_SOURCE_DIR}/benchmarks/memory/square.prm --set "Mesh/Rectangle/Subdivisions=300, 300"
    --output ${work}/out_pieces)
# What a ParaView user sees (issue 31 item 11): every file of an elastic run
# (Q2 FE reference; VTU and HDF5) and of B2 coarse (a failed specimen) read
# with VTK's reader: Lagrange cells, the array kinds the README states, the
# active vector, the frames' arrays and state, the failed state marked.
# It needs a python3 with VTK (Debian's python3-vtk9, scripts/install-dependencies).
set(PDFE_VTK_PYTHON "")
foreach(python python3 /usr/bin/python3)
  execute_process(COMMAND ${python} -c "import vtkmodules.vtkIOXML" RESULT_VARIABLE no_vtk OUTPUT_QUIET ERROR_QUIET)
  if(NOT no_vtk)
    set(PDFE_VTK_PYTHON ${python})
    break()
  endif()
endforeach()
if(PDFE_VTK_PYTHON)
  add_test(NAME cli.paraview_outputs
    COMMAND ${PDFE_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_outputs.py $<TARGET_FILE:pdfe> ${PROJECT_SOURCE_DIR} ${work})
else()
  add_test(NAME cli.paraview_outputs
    COMMAND sh -c "echo 'no python3 with VTK (python3-vtk9): run scripts/install-dependencies'; exit 1")
endif()
# B2-H coarse: fracture in the hybrid (ADR), a fixed PD band |y| <= 12 mm, against all-PD
add_test(NAME cli.hybrid_b2 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_b2.sh $<TARGET_FILE:pdfe> ${work})
# B2 coarse as the adaptive hybrid from an all-FE start, against all-PD
add_test(NAME cli.adaptive_b2 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_b2.sh $<TARGET_FILE:pdfe> ${work})
# the same from the mesh without its band, the switching cells refined once
# (Coupling/Refinement levels, doc/theory.md §17.10), against all-PD at that resolution
add_test(NAME cli.adaptive_b2_refined COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_b2.sh $<TARGET_FILE:pdfe> ${work} refined)
# stopped after a refinement, the summary has the model as it is (issue 31,
# 10e; before: n_cells 640, n_particles 640, n_bonds 5372, pd_cells 0 of the set-up)
add_test(NAME cli.summary_after_refinement
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/summary_after_refinement.sh $<TARGET_FILE:pdfe> ${work})
# its switches, crack, load history and frames do not depend on the number
# of threads. Not fields.vtu: its PD stresses are computed by deal.II's
# DataOut, whose FEValues reuse a translated cell's gradients with one thread
# only; on this mesh one value of pd_sigma_xy of 3,472 then differs in its
# last float bit (doc/theory.md §15)
add_test(NAME cli.adaptive_same_state_for_1_and_2_threads
  COMMAND ${CMAKE_COMMAND} -E env "SAME_FILES=load_steps.csv damage_map_final.csv crack_path.csv"
    ${CMAKE_CURRENT_SOURCE_DIR}/same_fields_for_threads.sh ${work}/adaptive_threads $<TARGET_FILE:pdfe>
    ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set "Coupling/PD region=none"
    --set Coupling/Adaptive=true --set Output/Plots=false)
# a band |y| <= 9 mm leaves the crack's bonds within 2 delta = 7.3 mm of the
# FE cells: the run ends with a numerical failure naming the particle and the cell
add_test(NAME cli.hybrid_crack_too_near_fe
  COMMAND sh -c "$0 \"$@\" > ${work}/out_hybrid_near.log 2>&1; s=$?; tail -2 ${work}/out_hybrid_near.log; test $s -eq 1 && grep -q 'numerical_failure: PD/FE coupling: a bond of the particle at (.*) broke within 2 delta = 0.00732.* m of the FE cell at (.*): the PD region is too small there' ${work}/out_hybrid_near.log && ${check_end} ${work}/out_hybrid_near numerical_failure 1"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice
    --set "Coupling/PD region=box -0.03, -0.009, 0.03, 0.009" --set Output/Plots=false --output ${work}/out_hybrid_near)
# a band |y| <= 8 mm leaves 3.2 mm of PD between the hole and the FE cells
# above it, less than delta = 3.66 mm: refused (such a wedge gave the splice
# matrix eigenvalues with |Im| / Re up to 0.46, on which ADR stalled)
pdfe_bad_input(hybrid_region_sliver "Coupling/PD region: the PD region is thinner than the horizon at \\(.*\\): about 0.0032.* m from the boundary at \\(.*\\) to the FE cell at \\(.*\\), less than delta = 0.00366452 m"
  ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set "Coupling/PD region=box -0.03, -0.008, 0.03, 0.008")
# a pre-crack in the FE cells of a fixed PD region cut bonds that the FE cells
# do not have: before, exit 0, "cut 26 bonds", damage 0.40 drawn in FE cells
# and the history of the run without it (issue 31 item 7); now refused
pdfe_bad_input(hybrid_pre_crack_in_fe_cells "command line \\(--set Fracture/Pre-cracks\\): Fracture/Pre-cracks = -0.025, 0.02\; -0.02, 0.02: the pre-crack leaves command line \\(--set Coupling/PD region\\): Coupling/PD region = box -0.03, -0.015, 0.03, 0.015: it cuts 26 bonds of FE cells \\(the first at the particle \\(-0.0203125, 0.0165625\\)\\)"
  ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set "Coupling/PD region=box -0.03, -0.015, 0.03, 0.015"
  --set "Fracture/Pre-cracks=-0.025, 0.02\; -0.02, 0.02")
# ... and one that leaves the region only in part (before: exit 0 as well)
pdfe_bad_input(hybrid_pre_crack_leaving_the_region "Fracture/Pre-cracks = -0.022, 0.005\; -0.022, 0.02: the pre-crack leaves .*Coupling/PD region = box -0.03, -0.015, 0.03, 0.015: it cuts [0-9]+ bonds of FE cells"
  ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set "Coupling/PD region=box -0.03, -0.015, 0.03, 0.015"
  --set "Fracture/Pre-cracks=-0.022, 0.005\; -0.022, 0.02")
# a pre-crack inside the PD cells, of a fixed region and of the adaptive hybrid
# (refined 0 and 1 times): its cut bonds join PD particles, no damage in FE cells
add_test(NAME cli.hybrid_pre_crack_damage_in_pd_only
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_pre_crack.sh $<TARGET_FILE:pdfe> ${work} ${b2}/b2_coarse.prm)
# a roller leaves the hybrid free to translate along it: pinned, the top edge
# moves by the Poisson contraction only (|u_x| <= nu eps L = 1.0e-7 m), not by
# an arbitrary translation (before: -2.6e-5 m, UMFPACK on a singular matrix)
add_test(NAME cli.hybrid_on_a_roller
  COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh '{ u = $col[\"pd_u_x\"]; if (u < 0) u = -u; if (u > m) m = u } END { print \"largest |u_x| on y=max\", m; exit !(m > 0 && m <= 1.1e-7) }' ${work}/out_hybrid_roller/profile_y_max.csv"
    $<TARGET_FILE:pdfe> ${small} ${hybrid} --set "Coupling/PD region=box 0.003, 0.003, 0.007, 0.007"
    --set "Loads/Traction=y=max: normal 1e6" --set "Loads/Prescribed displacement=y=min: free, 0"
    --set "Output/Plots=false" --output ${work}/out_hybrid_roller)
pdfe_bad_input(hybrid_region_without_cells "Coupling/PD region: the PD region holds no cell barycentre of the mesh"
  ${small} ${hybrid} --set "Coupling/PD region=disc 1, 1, 0.001")
pdfe_bad_input(hybrid_region_part_outside "Coupling/PD region: the part 'disc 1, 1, 0.001' holds no cell barycentre of the mesh"
  ${small} ${hybrid} --set "Coupling/PD region=disc 0.005, 0.005, 0.003\; disc 1, 1, 0.001")
# one column of 1.25 mm cells against delta = 2.1 mm
pdfe_bad_input(hybrid_region_thinner_than_horizon "Coupling/PD region: the part 'box 0.004, 0, 0.0055, 0.01' is thinner than the horizon: about 0.00125 m across its cells, less than delta = 0.00211571 m"
  ${small} ${hybrid} --set "Coupling/PD region=box 0.004, 0, 0.0055, 0.01")
pdfe_bad_input(hybrid_region_syntax "Coupling/PD region = .*'circle 0, 0, 1' is not 'none', 'all' or a shape: 'box XMIN, YMIN, XMAX, YMAX \\(XMIN < XMAX, YMIN < YMAX\\)', 'disc CX, CY, R \\(R > 0\\)'"
  ${small} ${hybrid} --set "Coupling/PD region=circle 0, 0, 1")
pdfe_bad_input(hybrid_switch_strain_fraction "Coupling/Switch strain fraction = 1.5: must be < 1"
  ${small} ${hybrid} --set "Coupling/Switch strain fraction=1.5")
# Coupling/Adaptive (doc/theory.md §17.9)
pdfe_bad_input(adaptive_without_hybrid "Coupling/Adaptive = true: switching FE cells to PD needs the hybrid: set Coupling/Method = splice"
  ${small} --set Coupling/Adaptive=true)
pdfe_bad_input(adaptive_without_fracture "Coupling/Adaptive = true: switching is driven by the critical stretch s0: it needs Fracture/Enabled = true"
  ${small} ${hybrid} --set Coupling/Adaptive=true)
pdfe_bad_input(adaptive_on_a_ramp "Loading/Protocol = ramp: with Coupling/Adaptive a switch re-solves the state at the same load"
  ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set Coupling/Adaptive=true --set Loading/Protocol=ramp)
pdfe_bad_input(hybrid_region_none_fixed "Coupling/PD region = none: 'none' leaves the body all FE, which cannot crack: set Coupling/Adaptive = true"
  ${small} ${hybrid} --set "Coupling/PD region=none")
pdfe_bad_input(hybrid_region_none_and_more "Coupling/PD region = none\; all: 'none' cannot be combined with other parts"
  ${small} ${hybrid} --set "Coupling/PD region=none\; all")
pdfe_bad_input(adaptive_stretch_fraction "Coupling/Switch stretch fraction = 0.4: must lie between Switch strain fraction = 0.5 and 1"
  ${small} ${hybrid} --set "Coupling/Switch stretch fraction=0.4")
pdfe_bad_input(adaptive_margin "Coupling/Switch margin = 0.2: must be at least 0.5 \\(horizons\\)"
  ${small} ${hybrid} --set "Coupling/Switch margin=0.2")
pdfe_bad_input(adaptive_refinement_without_adaptive "Coupling/Refinement levels = 1: refines the cells an adaptive hybrid switches: it needs Coupling/Adaptive = true"
  ${small} ${hybrid} --set "Coupling/Refinement levels=1")
pdfe_bad_input(adaptive_refinement_levels "Coupling/Refinement levels = 7: must be at most 6"
  ${small} ${hybrid} --set Coupling/Adaptive=true --set "Coupling/Refinement levels=7")
pdfe_bad_input(adaptive_refinement_negative "Coupling/Refinement levels = -1: "
  ${small} ${hybrid} --set Coupling/Adaptive=true --set "Coupling/Refinement levels=-1")
pdfe_bad_input(adaptive_refinement_consistent "Peridynamics/Stiffness correction = tensor\\+consistent: with Coupling/Refinement levels"
  ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice --set Coupling/Adaptive=true
  --set "Coupling/Refinement levels=1" --set "Peridynamics/Stiffness correction=tensor+consistent" --set "Peridynamics/Horizon factor=4")
pdfe_bad_input(hybrid_with_cg "Solver/Linear solver = cg-amg: the hybrid matrix is not symmetric"
  ${small} ${hybrid} --set "Solver/Linear solver=cg-amg")
pdfe_bad_input(hybrid_fracture_implicit "Solver/Method = implicit: fracture in the hybrid is followed by ADR"
  ${small} ${hybrid} --set "Fracture/Enabled=true")
pdfe_bad_input(gmres_on_pd "Solver/Linear solver = gmres-amg: gmres-amg is for the non-symmetric PD/FE hybrid"
  ${small} --set Solver/Method=implicit --set "Solver/Linear solver=gmres-amg")
pdfe_bad_input(hybrid_without_tensor "Peridynamics/Stiffness correction = none: the hybrid needs 'tensor'"
  ${small} ${hybrid} --set "Peridynamics/Stiffness correction=none")
pdfe_bad_input(hybrid_fe_degree "Coupling/FE degree = 3: must be 1 or 2"
  ${small} ${hybrid} --set "Coupling/FE degree=3")

# --- fracture ---------------------------------------------------------------
set(hard ${PROJECT_SOURCE_DIR}/benchmarks/hard_cases)

# B2 coarse (868 cells, m = 3, 20 load steps): two cracks from the hole along
# y = 0, then the plate separates. Bounds: every damaged particle of a straight
# crack on y = 0 lies within the horizon delta = 3.66 mm of it, so its mean |y|
# (the indicator (26), over D > 0) is about delta / 2 and below delta unless
# the crack leaves the line (measured 2.2 mm); the tip stays within the
# horizon of y = 0 (a crack that left the line would put its tip farther).
# ADR follows the cracks to both edges (|x| > 20 mm of the 25 mm half width;
# measured: the specimen fails at 0.6, last equilibrium 0.55). The implicit
# solver's sequentially linear analysis stops at the unstable growth under
# load control (doc/theory.md §12) at the same load: last equilibrium 0.55,
# its cracks from the hole edge (|x| = 5 mm) outwards on both sides.
add_test(NAME cli.b2_coarse_crack_on_y0_adr
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b2_adr
    "converged==true;specimen_failed==true;crack_deviation<0.00366;crack_x_min<-0.02;crack_x_max>0.02;crack_tip_y<0.00366;crack_tip_y>-0.00366;broken_bonds>100;largest_equilibrium_load_factor>0.54;largest_equilibrium_load_factor<0.56"
    "fields.pvd load_steps.csv crack_path.csv damage_map_final.csv summary.json"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Solver/Method=adr" --output ${work}/out_b2_adr)
add_test(NAME cli.b2_coarse_crack_on_y0_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b2_implicit
    "converged==true;specimen_failed==true;crack_deviation<0.00366;crack_x_min<-0.0055;crack_x_max>0.0055;crack_tip_y<0.00366;crack_tip_y>-0.00366;broken_bonds>20;largest_equilibrium_load_factor>0.54;largest_equilibrium_load_factor<0.56"
    "fields.pvd load_steps.csv crack_path.csv damage_map_final.csv summary.json"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Solver/Method=implicit" --output ${work}/out_b2_implicit)

# A clean stop on SIGTERM: exit status 3, a valid summary, the frames so far
add_test(NAME cli.sigterm_leaves_summary_and_frames
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sigterm.sh ${work}/out_sigterm
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Loading/Load steps=400"
    --set "Output/Frames=every step" --output ${work}/out_sigterm)

# Hard cases H1-H6: converged, or stopped with a message; no NaN/Inf, no crash
foreach(case h1_size_ratio h2_distorted h3_load_at_once h4_fragments h5_large_horizon h6_fast_rate)
  add_test(NAME cli.hard_case.${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/clean_end.sh ${work}/out_${case}
      $<TARGET_FILE:pdfe> ${hard}/${case}.prm --output ${work}/out_${case})
endforeach()

# The energy dissipated by a straight crack: the 30 mm ligament of a notched
# strip breaks under displacement control. Quasi-statically each bond breaks
# at s0, and the bonds across a line of length L then hold G0 L t = 30 J/m^2 x
# 0.03 m x 1e-3 m = 9.0e-4 J (the derivation of s0). The crack's unstable run
# breaks bonds beside the line too: fracture_work (the broken bonds' energy
# at s0) is measured 1.05e-3 J (+17 %; 1.06-1.08e-3 with the elastic shortcut
# and at ADR tolerances 1e-7 and 1e-8), and the quasi-static SLA
# (Solver/Method = implicit, bond by bond) gives 1.08e-3 J with the same 7
# bonds at load factor 0.1; so fracture_work within -10 % .. +25 %. (Before
# issue 31, ADR's relaxation after bonds broke was damped or not by the
# round-off of the relaxation before (doc/theory.md §5.2); it broke 29 bonds
# at 0.1 and ran from 9.7 MPa at 0.125: 9.1e-4 J. Now 34 bonds hold at 0.125
# and the crack runs from 12.2 MPa at 0.15.) dissipated_energy, their energy
# at the moment they broke, is larger where the crack runs unstably (measured
# 1.41e-3 J): the released elastic energy overshoots the bonds ahead. The
# strip (a square grid) separates with max damage 0.72-0.87, yet its crack
# path (the broken short bonds, doc/theory.md §13) runs from the notch tip at
# x = 10 mm to the edge at 40 mm on y = 0, and so does its tip. Separated
# means: at the end the strip carries less than 0.2 % of its peak stress. Not
# "two pieces": a ligament of a few bonds may stay, hinged so that the
# opening turns rather than stretches them (0.08-0.11 % of the peak stress
# in the four runs above, one piece; 0.03 % before issue 31).
add_test(NAME cli.dissipated_energy_of_a_straight_crack
  COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh '{ s = $col[\"stress\"]; if (s > peak) peak = s; last = s } END { print \"final stress\", last, \"Pa, peak\", peak, \"Pa\"; exit !(peak > 0 && last < 2e-3 * peak) }' ${work}/out_straight_crack/load_steps.csv"
    ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_straight_crack
    "converged==true;fracture_work>8.1e-4;fracture_work<1.125e-3;crack_x_min<0.011;crack_x_max>0.039;crack_tip_x>0.039;crack_tip_y<0.001;crack_tip_y>-0.001"
    "load_steps.csv summary.json"
    $<TARGET_FILE:pdfe> ${scenes}/straight_crack.prm --output ${work}/out_straight_crack)

# --- every run ends well (doc/theory.md §13) ---------------------------------

# --- pdfe under mpirun (doc/theory.md §18.6, MPI.md §13.2) -------------------
# pdfe_same_for_ranks(NAME PROCESSES ARGS...): pdfe ARGS alone (1 thread) and
# under mpiexec on each of PROCESSES ("2 3"): the same result files, bytes
function(pdfe_same_for_ranks name processes)
  add_test(NAME cli.same_for_ranks.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_results_for_ranks.sh ${work}/ranks_${name} ${MPIEXEC_EXECUTABLE}
      "${processes}" $<TARGET_FILE:pdfe> ${ARGN} --set Output/Plots=false)
  set_tests_properties(cli.same_for_ranks.${name} PROPERTIES PROCESSORS 2 ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")
endfunction()
set(b1_levels ${b1}/b1_locally_refined.prm)
# C1: B1 at level 2 (868 particles, pure traction)
pdfe_same_for_ranks(c1_b1_level_2 "2 3" ${b1_levels} --set "Mesh/Global refinements=2"
  --set "FE reference/Enabled=false")
# C8, C9: the implicit PD solve and the FE reference shared by the ranks (CG
# + ML), against pdfe alone to the CG tolerance: u within 1e-7 (PD; MPI.md C8)
# and 1e-8 (FE; C9), the error and the stress concentrations to 6 digits
add_test(NAME cli.agrees_for_ranks.c8_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agrees_for_ranks.sh ${work}/agrees_c8 ${MPIEXEC_EXECUTABLE} "2 3" "pd_|fe_" 1e-7
    "error_u_rel_l2 stress_concentration_pd stress_concentration_pd_points stress_concentration_fe stress_concentration_fe_points"
    $<TARGET_FILE:pdfe> ${b1_levels} --set "Mesh/Global refinements=3" --set Solver/Method=implicit
    --set Solver/Tolerance=1e-10 --set "FE reference/Refinements=0" --set Output/Plots=false)
add_test(NAME cli.agrees_for_ranks.c9_fe_reference
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agrees_for_ranks.sh ${work}/agrees_c9 ${MPIEXEC_EXECUTABLE} "2 3" fe_ 1e-8
    "error_u_rel_l2 stress_concentration_fe stress_concentration_fe_points"
    $<TARGET_FILE:pdfe> ${b1_levels} --set "Mesh/Global refinements=2" --set Output/Plots=false)
# C8 with fracture: B2 coarse in the SLA breaks the same bonds (no two
# candidates are within the CG tolerance of each other there)
add_test(NAME cli.agrees_for_ranks.c8_implicit_fracture
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agrees_for_ranks.sh ${work}/agrees_c8_fracture ${MPIEXEC_EXECUTABLE} "2" "pd_" 1e-7
    "dissipated_energy" $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=implicit --set Output/Plots=false)
set_tests_properties(cli.agrees_for_ranks.c8_implicit cli.agrees_for_ranks.c8_implicit_fracture cli.agrees_for_ranks.c9_fe_reference
  PROPERTIES PROCESSORS 2 ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")
# C2: level 4 (14,032 particles): the gauge's reductions over ranges of 4,096+
pdfe_same_for_ranks(c2_b1_level_4 "2 3" ${b1_levels} --set "Mesh/Global refinements=4"
  --set "FE reference/Enabled=false")
# C3: B2 coarse in load steps, ADR: bonds break, frames, crack path, damage maps
pdfe_same_for_ranks(c3_b2_steps "2 3" ${b2}/b2_coarse.prm --set Solver/Method=adr)
# C4: bonds break in every iteration: H3 at once, H6 on a ramp
pdfe_same_for_ranks(c4_h3_once "2" ${hard}/h3_load_at_once.prm)
pdfe_same_for_ranks(c4_h6_ramp "2" ${hard}/h6_fast_rate.prm)
# C5: H5, a large horizon (m = 6): ghosts from beyond the next rank
pdfe_same_for_ranks(c5_h5_large_horizon "3" ${hard}/h5_large_horizon.prm)
# C6: cuts at random multiples of 256 (three seeds) on level 4
foreach(seed 1 2 3)
  pdfe_same_for_ranks(c6_random_partition_${seed} "2 3" ${b1_levels} --set "Mesh/Global refinements=4"
    --set "FE reference/Enabled=false" --set Solver/Partition=random --set "Solver/Partition seed=${seed}")
endforeach()
# C10 in its rank-0 form: HDF5/XDMF output written by rank 0, the serial index
pdfe_same_for_ranks(c10_hdf5 "2" ${b2}/b2_coarse.prm --set Solver/Method=adr --set Output/Format=hdf5)
# the hybrid is not distributed: every rank solves the whole, and the results
# are the serial ones
pdfe_same_for_ranks(hybrid_b2 "2" ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice
  --set "Coupling/PD region=box -0.03, -0.015, 0.03, 0.015")
# C11: a checkpoint written at 2 ranks, continued at 3, against one process uninterrupted
add_test(NAME cli.restart_on_other_ranks
  COMMAND ${CMAKE_COMMAND} -E env "RESTART_LAUNCHER=${MPIEXEC_EXECUTABLE} -n 3" "LAUNCHER=${MPIEXEC_EXECUTABLE} -n 2"
    ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_ranks 5
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set "Output/Checkpoint every=1")
set_tests_properties(cli.restart_on_other_ranks PROPERTIES PROCESSORS 2 ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")
# C12: bad input, no convergence and SIGTERM end as in serial, one message
foreach(np 2 3)
  add_test(NAME cli.ends_under_mpirun.mpirun=${np}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ends_under_mpirun.sh ${work}/ends_mpirun_${np} ${MPIEXEC_EXECUTABLE} ${np}
      $<TARGET_FILE:pdfe> ${scenes}/negative_modulus.prm ${b2}/b2_coarse.prm --set Solver/Method=adr
      --set Output/Plots=false)
  set_tests_properties(cli.ends_under_mpirun.mpirun=${np} PROPERTIES PROCESSORS 2
    ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")
endforeach()

# the distributed ADR (doc/theory.md §18.5) on B1 at level 3 (3,496 particles,
# tensor correction, pure traction): the same bits of u for 1 rank x 2
# threads, 2 ranks x 1 thread and 3 ranks x 1 thread after 400 iterations
add_test(NAME cli.same_adr_for_threads_and_ranks
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_adr_for_ranks.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:pdfe_adr_ranks>
    ${CMAKE_SOURCE_DIR}/benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm --set "Mesh/Global refinements=3"
    --iterations 400)
set_tests_properties(cli.same_adr_for_threads_and_ranks PROPERTIES PROCESSORS 2 ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")

# a pre-crack that cuts a pure-traction body in two is refused at set-up
pdfe_bad_input(precrack_cuts_free_body "Fracture/Pre-cracks: the pre-cracks cut the body into 2 pieces"
  ${small} --set "Fracture/Enabled=true" --set "Fracture/Pre-cracks=-0.001, 0.005\; 0.011, 0.005")

# SIGTERM in every phase: set-up, FE reference, the elastic solve (B1 coarse
# with its FE reference), and a fracture protocol (B2 coarse): exit 3 and the
# complete set of outputs, status "stopped". (The first delay leaves the
# process the 0.2-0.5 s it needs to load its libraries: before its first line
# runs a signal ends any program.)
add_test(NAME cli.sigterm_in_any_phase_elastic
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_in_any_phase.sh ${work}/out_stop_elastic 0 "1,1.5,2.5,4"
    $<TARGET_FILE:pdfe> ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=3"
    --set "Output/Plots=false" --output ${work}/out_stop_elastic)
add_test(NAME cli.sigterm_in_any_phase_setup_and_solve
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_in_any_phase.sh ${work}/out_stop_setup 0 "1,3"
    $<TARGET_FILE:pdfe> ${b1}/b1_locally_refined.prm --set "Mesh/Global refinements=5"
    --set "FE reference/Enabled=false" --set "Output/Plots=false" --output ${work}/out_stop_setup)
add_test(NAME cli.sigterm_in_any_phase_fracture
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_in_any_phase.sh ${work}/out_stop_fracture 1 "1,1.5,2.5"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --output ${work}/out_stop_fracture)
add_test(NAME cli.sigterm_in_any_phase_fracture_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_in_any_phase.sh ${work}/out_stop_fracture_implicit 1 "1,1.3"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Solver/Method=implicit" --output ${work}/out_stop_fracture_implicit)

# a numerical failure inside a fracture protocol (ADR out of iterations)
# leaves the same complete set, with status "numerical_failure" and exit 1
add_test(NAME cli.numerical_failure_ends_well
  COMMAND sh -c "$<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set 'Solver/Maximum iterations=300' --output ${work}/out_nf > ${work}/out_nf.log 2>&1; s=$?; cat ${work}/out_nf.log | tail -3; test $s -eq 1 && grep -q 'numerical failure: adr did not converge' ${work}/out_nf.log && ${check_end} ${work}/out_nf numerical_failure 1")

# progress inside a load step: "step k of N", the step's own counts, time left
add_test(NAME cli.progress_inside_steps
  COMMAND sh -c "$<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set 'Output/Progress interval=0' --set 'Output/Plots=false' --output ${work}/out_progress | grep -E '^    step 3 of 20 \\(load factor 0.15\\): [0-9]+ ADR iterations, 0 bonds broken in this step, residual .* s, about .* s left$' | head -2 | grep -q step")

# a rerun into the same folder leaves nothing of the previous run; a second
# run into a folder in use is refused
add_test(NAME cli.rerun_replaces_previous_outputs
  COMMAND sh -c "$<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set 'Output/Damage maps=0.3' --set 'Loading/Load steps=5' --output ${work}/out_rerun > /dev/null && $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set 'Output/Damage maps=0.4' --set 'Loading/Load steps=4' --output ${work}/out_rerun > /dev/null; test ! -e ${work}/out_rerun/damage_map_f0.3.png && test -e ${work}/out_rerun/damage_map_f0.4.png && test ! -e ${work}/out_rerun/frames/fields_00005.vtu && ${check_end} ${work}/out_rerun specimen_failed 1")
add_test(NAME cli.output_folder_in_use
  COMMAND sh -c "rm -rf ${work}/out_lock; $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set 'Loading/Load steps=400' --output ${work}/out_lock > /dev/null 2>&1 & p=$!; for i in $(seq 100); do test -e ${work}/out_lock/parameters.prm && break; sleep 0.1; done; $<TARGET_FILE:pdfe> ${small} --output ${work}/out_lock 2> ${work}/out_lock.err; s=$?; kill $p; wait $p; cat ${work}/out_lock.err; test $s -eq 2 && grep -q 'is in use by another pdfe run' ${work}/out_lock.err")

# checkpoint and restart: stopped after step 7 of B2 coarse (20 steps),
# restarted, the same history, fields, frames and summary as one run
foreach(method adr implicit)
  add_test(NAME cli.restart_matches_uninterrupted_${method}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_${method} 7
      $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Solver/Method=${method}" --set "Output/Checkpoint every=2")
endforeach()
# a restart continues the run that wrote its checkpoint or is refused in one
# line: a damaged checkpoint (issue 31.3), one of another scene (31.4), an
# edited scene, --stop-after and --output (31.5); the output folder keeps the
# user's files (31.1)
set(small_fracture ${scenes}/small_fracture.prm)
foreach(mode damaged other_scene edited options)
  add_test(NAME cli.restart_integrity_${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_integrity.sh ${mode} $<TARGET_FILE:pdfe> ${work}/restart_integrity_${mode}
      ${small_fracture})
endforeach()
add_test(NAME cli.output_folder_keeps_user_files
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_folder_keeps_user_files.sh $<TARGET_FILE:pdfe> ${work}/user_files ${small}
    ${small_fracture})
# the hybrid restarted after bonds broke (B2 coarse, step 11 of 20: 38 bonds):
# the same rows, the same PD cells and switches (adaptive), bit for bit
add_test(NAME cli.restart_matches_uninterrupted_hybrid
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_hybrid 11
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice
    --set "Coupling/PD region=box -0.03, -0.015, 0.03, 0.015" --set "Output/Checkpoint every=1")
foreach(step 9 12)
  add_test(NAME cli.restart_matches_uninterrupted_adaptive_${step}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_adaptive_${step} ${step}
      $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice
      --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set "Output/Checkpoint every=1")
endforeach()
# the adaptive hybrid that refines its switching cells, restarted after the
# first refinement (step 5) and after the second (step 8)
foreach(step 5 8)
  add_test(NAME cli.restart_matches_uninterrupted_adaptive_refined_${step}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_adaptive_refined_${step} ${step}
      $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set Solver/Method=adr --set Coupling/Method=splice
      --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set "Mesh/Local refinement/Levels=0"
      --set "Coupling/Refinement levels=1" --set "Peridynamics/Horizon=0.0036645188392719153"
      --set "Output/Checkpoint every=1")
endforeach()
# a restart inside stable crack growth (B3 coarse, after step 15 of 20, 20
# bonds broken): the implicit solver's AMG and CHOLMOD factor live for one
# stage, so the restarted run repeats the uninterrupted one bit for bit
foreach(linear cg-amg direct)
  add_test(NAME cli.restart_matches_uninterrupted_implicit_cracked_${linear}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_cracked_${linear} 15
      $<TARGET_FILE:pdfe> ${PROJECT_SOURCE_DIR}/benchmarks/b3_precracked_hole/b3_coarse.prm --set "Solver/Method=implicit"
      --set "Solver/Linear solver=${linear}" --set "Output/Checkpoint every=1")
endforeach()

# Robustness cases a new user tries (tests/data/robustness/README.md): an
# unstructured L-panel on rollers whose loaded leg breaks off (held in y by
# the roller, free and pulled in x: the specimen has failed), the same panel
# under displacement control, an edge-notched plate (SENT) under traction and
# under displacement, a loaded corner that comes loose; with ADR and with the
# implicit solver (both linear solvers). Each must end cleanly with the
# complete set of outputs. Bounds: the fracture work of the bonds that broke
# (their energy at s0) is G0 x the crack area for a quasi-static crack; the
# leg's crack runs 50 mm (G0 L t = 5.5 mJ), the SENT ligament is 30 mm
# (3.3 mJ), and a sound run stays well within 3x of that (before the fixes
# the implicit solver "dissipated" 84 J on the L-panel and 48 kJ on the SENT
# plate, and ADR diverged); the load steps stay far from a runaway (the
# implicit solver made 872 solves in one step before).
set(robust ${PROJECT_SOURCE_DIR}/tests/data/robustness)
# pdfe_robustness(CASE STATUS ADR_CHECKS IMPLICIT_CHECKS): ADR, and the
# implicit solver with both linear solvers
function(pdfe_robustness case status adr_checks implicit_checks)
  foreach(solver adr direct cg-amg)
    if(solver STREQUAL "adr")
      set(args --set "Solver/Method=adr")
      set(checks ${adr_checks})
    else()
      set(args --set "Solver/Method=implicit" --set "Solver/Linear solver=${solver}")
      set(checks ${implicit_checks})
    endif()
    set(out ${work}/out_robust_${case}_${solver})
    add_test(NAME cli.robustness.${case}_${solver}
      COMMAND sh -c "\"$0\" \"$@\" > ${out}.log 2>&1; s=$?; tail -3 ${out}.log; test $s -eq 0 && ${check_end} ${out} ${status} 1 && cmake -DSUMMARY=${out}/summary.json \"-DCHECKS=${checks}\" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake"
        $<TARGET_FILE:pdfe> ${robust}/${case}.prm ${args} --output ${out})
  endforeach()
endfunction()
# ADR follows each crack to the end: its fracture work is G0 x the crack area
# within a factor 3; the implicit solver stops at the unstable growth under
# load control at the same last equilibrium (measured: L-panel 0.45 both,
# SENT 0.7 both), with the crack so far.
pdfe_robustness(l_panel_roller specimen_failed
  "fracture_work<0.0165;fracture_work>0.0018;largest_equilibrium_load_factor>0.4;largest_equilibrium_load_factor<0.5"
  "fracture_work<0.0165;largest_equilibrium_load_factor>0.4;largest_equilibrium_load_factor<0.5;iterations<500")
pdfe_robustness(l_panel_clamped_disp done "fracture_work<0.0165;fracture_work>0.0018"
  "fracture_work<0.0165;fracture_work>0.0018;iterations<500")
# a crack that runs within a step (the clamped L-panel): the shortcut keeps the
# onset step and the end, not the bonds of the run
add_test(NAME cli.elastic_shortcut_burst
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elastic_shortcut_burst.sh $<TARGET_FILE:pdfe> ${work} ${robust}/l_panel_clamped_disp.prm)
pdfe_robustness(sent_traction specimen_failed
  "fracture_work<0.01;fracture_work>0.0011;largest_equilibrium_load_factor>0.65;largest_equilibrium_load_factor<0.75"
  "fracture_work<0.01;largest_equilibrium_load_factor>0.65;largest_equilibrium_load_factor<0.75;iterations<500")
pdfe_robustness(sent_displacement done "fracture_work<0.01;fracture_work>0.0011"
  "fracture_work<0.01;fracture_work>0.0011;iterations<500")
pdfe_robustness(piece_comes_loose specimen_failed "pieces>0" "pieces>0")
# the adaptive hybrid from an all-FE start on the displacement-controlled
# cases, the pre-crack's cells PD from the start: the fracture work of PD everywhere
foreach(case sent_displacement l_panel_clamped_disp)
  add_test(NAME cli.robustness.${case}_adaptive
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_vs_pd.sh $<TARGET_FILE:pdfe> ${work} ${case}_adaptive ${robust}/${case}.prm)
endforeach()
# the L-panel on rollers, adaptive from an all-FE start with the switching
# cells refined once: its cracked leg is a mechanism of the linearised hybrid,
# so the specimen has failed (doc/theory.md §17.7). Before the check of the
# iteration limit by a linear solve it ended as a numerical failure (exit 1)
# after the iteration limit (a lower limit here keeps the test short); then
# ADR drifted without converging and the linear solve found the system
# singular (last equilibrium 0.60, 850-875 broken bonds, fracture work 7.0-8.0
# mJ; G0 L t 5.5 mJ). Since the layer's DoFs off its inner edge are FE
# unknowns (issue 31 item 8) ADR diverges in the failing step instead, before
# the limit: last equilibrium 0.60, 725 broken bonds, 7.0 mJ. Either is the
# mechanism of §17.7.
set(out ${work}/out_robust_l_panel_roller_adaptive_refined)
add_test(NAME cli.robustness.l_panel_roller_adaptive_refined
  COMMAND sh -c "\"$0\" \"$@\" > ${out}.log 2>&1; s=$?; tail -3 ${out}.log; test $s -eq 0 && grep -q 'the cracked body is a mechanism under the load' ${out}.log && ${check_end} ${out} specimen_failed 1 && cmake -DSUMMARY=${out}/summary.json \"-DCHECKS=fracture_work<0.0165;fracture_work>0.0018;largest_equilibrium_load_factor>0.5;largest_equilibrium_load_factor<0.7\" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake"
    $<TARGET_FILE:pdfe> ${robust}/l_panel_roller.prm --set Solver/Method=adr --set Coupling/Method=splice
    --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set "Coupling/Refinement levels=1"
    --set "Solver/Maximum iterations=20000" --output ${out})
pdfe_bad_input(robustness_precrack_cuts_free_body "Fracture/Pre-cracks: the pre-cracks cut the body into 2 pieces"
  ${robust}/precrack_cuts_free_body.prm)

# --- scene files that are not scenes (issue "bad input") ---------------------
pdfe_bad_input(device_as_scene "cannot read scene file '/dev/zero': not a regular file" /dev/zero)
add_test(NAME cli.bad_input.pipe_as_scene
  COMMAND sh -c "rm -f ${work}/pipe.prm && mkfifo ${work}/pipe.prm && timeout 20 ${expect} 2 \"cannot read scene file '${work}/pipe.prm': not a regular file\" ${work}/out_pipe $<TARGET_FILE:pdfe> --output ${work}/out_pipe ${work}/pipe.prm")
add_test(NAME cli.bad_input.scene_includes_itself
  COMMAND sh -c "printf 'include ${work}/selfinc.prm\\n' > ${work}/selfinc.prm && ${expect} 2 \"selfinc.prm:1: include .*selfinc.prm: the file includes itself\" ${work}/out_selfinc $<TARGET_FILE:pdfe> --output ${work}/out_selfinc ${work}/selfinc.prm")
# a UTF-8 byte-order mark (Notepad) is accepted
add_test(NAME cli.scene_with_byte_order_mark
  COMMAND sh -c "printf '\\357\\273\\277' > ${work}/bom.prm && cat ${small} >> ${work}/bom.prm && $<TARGET_FILE:pdfe> ${work}/bom.prm --output ${work}/out_bom > /dev/null && ${check_end} ${work}/out_bom done 0")
add_test(NAME cli.version
  COMMAND sh -c "$<TARGET_FILE:pdfe> --version | grep -Eq '^pdfe [0-9]+\\.[0-9]+\\.[0-9]+ \\(deal.II 9'")
# --print-parameters with a scene: its effective values, overrides included
add_test(NAME cli.print_parameters_of_a_scene
  COMMAND sh -c "$<TARGET_FILE:pdfe> ${small} --set 'Material/Thickness=2e-3' --print-parameters | grep -q 'set Thickness *= 2e-3'")
set_tests_properties(cli.bad_input.device_as_scene PROPERTIES TIMEOUT 30)
pdfe_bad_input(duplicate_set "duplicate_set.prm:12: Material/Thickness is set twice \\(first at .*duplicate_set.prm:11\\)"
  ${scenes}/duplicate_set.prm)
# a folder under /proc looks writable but cannot be made: refused before any work
pdfe_bad_input(output_under_proc "output directory '/proc/pdfe_x' cannot be created" ${small} --output /proc/pdfe_x)

# --- values that are out of reach, checked before anything is allocated -----
pdfe_bad_input(subdivisions_beyond_cell_indices
  "Mesh/Rectangle/Subdivisions = 100000, 100000: 1e\\+10 cells are more than the 2147483647 that deal.II's cell indices hold"
  ${small} --set "Mesh/Rectangle/Subdivisions=100000, 100000")
pdfe_bad_input(subdivisions_beyond_memory
  "Mesh/Rectangle/Subdivisions = 40000, 40000: 1.6e\\+09 cells \\(about 1500 bytes each\\) would need at least 2.4 TB of memory, more than the .* available"
  ${small} --set "Mesh/Rectangle/Subdivisions=40000, 40000")
pdfe_bad_input(horizon_larger_than_body
  "Peridynamics/Horizon factor: the horizon 705237 m \\(m = 1e\\+09\\) is larger than the body"
  ${small} --set "Peridynamics/Horizon factor=1e9")
pdfe_bad_input(bonds_beyond_memory
  "Peridynamics/Horizon factor: the horizon .* \\(m = 300\\) gives about .* bonds for 6.4e\\+05 particles, which need at least .* of memory, more than the .* available"
  ${small} --set "Mesh/Rectangle/Subdivisions=800, 800" --set "Peridynamics/Horizon factor=300")
pdfe_bad_input(traction_1e300 "Loads/Traction: the traction on 'y=max' \\(1e\\+300 Pa\\) is more than 1000 times Young's modulus"
  ${small} --set "Loads/Traction=y=max: normal 1e300\; y=min: normal 1e300")
# (these four without small.prm's tractions, which would load the held faces: traction_on_clamped_face)
pdfe_bad_input(displacement_sqrt_of_minus_one
  "Loads/Prescribed displacement: 'sqrt\\(-1\\)\\*t' is -?nan at \\(0, 0.01\\), t = 0$"
  ${small} --set "Loads/Prescribed displacement=y=max: 0, sqrt(-1)*t" --set "Loads/Traction=")
pdfe_bad_input(displacement_division_by_zero "Loads/Prescribed displacement: '1/\\(x-x\\)' is inf at"
  ${small} --set "Loads/Prescribed displacement=y=max: 0, 1/(x-x)" --set "Loads/Traction=")
pdfe_bad_input(displacement_far_too_large
  "Loads/Prescribed displacement: '1/\\(t-0.55\\)' is 20 m at \\(0, 0\\), t = 0.6, more than 1000 times the body's size"
  ${small} --set "Loads/Prescribed displacement=y=min: 0, 1/(t-0.55)" --set "Loads/Traction=")
pdfe_bad_input(edge_profile_off_the_mesh "Output/Edge profiles: no boundary face of the mesh lies on x=0.5"
  ${small} --set "Output/Edge profiles=x=0.5")
pdfe_bad_input(duplicate_traction "Loads/Traction: 'y=max' and 'y=max' both load the boundary face at"
  ${small} --set "Loads/Traction=y=max: normal 1e6\; y=max: normal 1e6\; y=min: normal 2e6")
pdfe_bad_input(overlapping_tractions "Loads/Traction: 'id 2' and 'y=min' both load the boundary face at"
  ${small} --set "Loads/Traction=y=max: normal 1e6\; id 2: normal 1e6\; y=min: normal 2e6")
pdfe_bad_input(overlapping_displacements
  "Loads/Prescribed displacement: 'y=min' and 'id 2' both prescribe u_y on the boundary face at"
  ${small} --set "Loads/Prescribed displacement=y=min: free, 0\; id 2: 0, 0")
pdfe_bad_input(unbalanced_traction_without_support
  "Loads/Traction: the tractions do not balance \\(net force \\(0, 10000\\) N/m, net moment 0 N .* nothing holds the body"
  ${small} --set "Loads/Traction=y=max: normal 1e6")
pdfe_bad_input(shear_couple_without_support "Loads/Traction: the tractions do not balance .* net moment -100 N"
  ${small} --set "Loads/Traction=y=max: 1e6, 0\; y=min: -1e6, 0")
# balanced tractions of 1e-300 Pa balance: the test is relative to the
# largest traction (issue 31, 10d; before: refused, "net force (0,
# -1.94275e-318) N/m", against a sum of face forces that underflowed to 0)
add_test(NAME cli.balanced_tiny_tractions
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/balanced_tiny_tractions.sh $<TARGET_FILE:pdfe> ${work} ${small})
# supports that leave the body a rigid motion that the load drives: refused,
# naming the motion (issue 31, 10a; before: exit 0, "specimen_failed: the body
# broke into 1 pieces", both; a pin under a normal traction on y=max ended
# "done" after 30,566 ADR iterations, the body swung round the pin)
pdfe_bad_input(pin_under_traction
  "command line \\(--set Loads/Prescribed displacement\\): Loads/Prescribed displacement: the supports leave the body free to make the rotation about \\(0.000625, 0.000625\\), and the load \\(Loads/Traction\\) drives it along that motion, so it has no equilibrium"
  ${small} --set "Loads/Prescribed displacement=point 0, 0: 0, 0" --set "Loads/Traction=x=max: 0, 1e6")
pdfe_bad_input(roller_pulled_along
  "Loads/Prescribed displacement: the supports leave the body free to make the translation along x, and the load \\(Loads/Traction\\) drives it"
  ${small} --set "Loads/Prescribed displacement=y=min: free, 0" --set "Loads/Traction=y=max: 1e6, 0")
# a traction on a face that a displacement holds in that direction would go
# into the support's reaction: refused, naming both entries (issue 31, 10b;
# before: exit 0, the load gone)
pdfe_bad_input(traction_on_clamped_face
  "command line \\(--set Loads/Traction\\): Loads/Traction: the traction on 'y=max' acts along u_y on the boundary face at \\(0.000625, 0.01\\), which command line \\(--set Loads/Prescribed displacement\\): Loads/Prescribed displacement 'y=max' holds: it would go into the support's reaction"
  ${small} --set "Loads/Traction=y=max: normal 1e6" --set "Loads/Prescribed displacement=y=min: 0, 0\; y=max: 0, 0")
pdfe_bad_input(traction_along_a_roller
  "Loads/Traction: the traction on 'y=max' acts along u_x on the boundary face at .*, which .* 'y=max' holds"
  ${small} --set "Loads/Traction=y=max: 1e6, 1e6" --set "Loads/Prescribed displacement=y=min: 0, 0\; y=max: 0, free")
pdfe_bad_input(precrack_outside_body
  "Fracture/Pre-cracks: the pre-crack from \\(0.5, 0.5\\) to \\(0.6, 0.6\\) cuts no intact bond: it lies outside the body"
  ${small} --set "Fracture/Enabled=true" --set "Fracture/Pre-cracks=0.5, 0.5\; 0.6, 0.6")
pdfe_bad_input(stress_point_outside_body
  "Postprocessing/Stress concentration points: the point \\(0.5, 0.5\\) lies outside the body"
  ${small} --set "Postprocessing/Stress concentration points=0.5, 0.5" --set "Postprocessing/Nominal stress=1e6")
pdfe_bad_input(every_dof_prescribed
  "Loads/Prescribed displacement: the prescribed displacements hold every particle \\(64 of 64\\), so nothing is left to solve"
  ${small} --set "Loads/Prescribed displacement=y=min: 0, 0" --set "Loads/Layer depth=1" --set "Loads/Traction=")
pdfe_bad_input(name_with_a_path "Name = ../../x: a scene name is a plain folder name, without '/'"
  ${small} --set "Name=../../x")
pdfe_bad_input(circular_boundary_on_a_generated_mesh
  "Mesh/Circular boundaries = 0: 0, 0: applies to a mesh file" ${small} --set "Mesh/Circular boundaries=0: 0, 0")
pdfe_bad_input(circular_boundary_that_is_not_a_circle
  "Circular boundaries = 5: 0, 0: the faces of boundary id 5 are not on a circle about that centre \\(their vertices lie 0 .. 20 m"
  ${small} --set "Mesh/Source=file" --set "Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm.msh"
  --set "Mesh/Circular boundaries=5: 0, 0" --set "Loads/Traction=x=min: normal 1e6$<SEMICOLON> x=max: normal 1e6")
pdfe_bad_input(youngs_modulus_1e308 "Material/Young's modulus = 1e308: must lie in \\[0.001, 1e\\+15\\] Pa \\(pdfe works in SI units"
  ${small} --set "Material/Young's modulus=1e308")
pdfe_bad_input(youngs_modulus_1e-300 "Material/Young's modulus = 1e-300: must lie in \\[0.001, 1e\\+15\\] Pa"
  ${small} --set "Material/Young's modulus=1e-300")
pdfe_bad_input(one_cell_mesh "the mesh has a single cell, so a single particle: PD needs particles to bond"
  ${small} --set "Mesh/Rectangle/Subdivisions=1, 1")
# a scene with no load at all is at rest: u = 0 at once (the forces of u = 0
# are round-off, which once kept ADR iterating to its limit)
add_test(NAME cli.no_load_is_rest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_no_load "converged==true;iterations==0"
    "summary.json" $<TARGET_FILE:pdfe> ${small} --set "Loads/Traction="
    --set "Loads/Prescribed displacement=y=min: 0, 0$<SEMICOLON> y=max: 0, 0" --output ${work}/out_no_load)
pdfe_bad_input(expression_error_is_one_line
  "Loads/Prescribed displacement: '2\\*\\*t' is not a valid expression in x, y, t \\(Unexpected operator \"\\*\" found at position 2\\)"
  ${small} --set "Loads/Prescribed displacement=y=min: 0, 2**t")
# a NUL byte, a 10 MB value, a truncated Abaqus file, a collapsed quad: one
# line each (it was: a message cut at the NUL, the value echoed whole, 20
# lines of deal.II's diagnosis, a cell "at (-nan, -nan)")
# pdfe_bad_file(KIND FILE REGEX ARGS...): with_bad_file.sh writes FILE, pdfe ARGS must fail as in pdfe_bad_input
function(pdfe_bad_file kind file regex)
  add_test(NAME cli.bad_input.${kind}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_bad_file.sh ${kind} ${work}/${file}
      ${expect} 2 "${regex}" ${work}/out_${kind} $<TARGET_FILE:pdfe> --output ${work}/out_${kind} ${ARGN})
endfunction()
pdfe_bad_file(nul nul.prm "nul.prm:2: a NUL byte: a scene is a text file$" ${work}/nul.prm)
pdfe_bad_file(ten_megabytes big.prm
  "big.prm>: The entry value x{60}\\.\\.\\.\\(10000000 characters\\) for the entry named Thickness does not match"
  ${work}/big.prm)
# a broken Abaqus file is named by its line (pdfe reads it where deal.II's reader fails)
pdfe_bad_file(truncated_inp truncated.inp
  "truncated.inp' .* is not a valid Abaqus file: line 84: '81, 100,' is not a node 'label, x, y'$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/truncated.inp)
pdfe_bad_file(truncated_inp_element truncated_element.inp
  "is not a valid Abaqus file: element 1462 \\(line 5407\\) has 1 node$<SEMICOLON> pdfe reads quadrilaterals of 4 nodes$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/truncated_element.inp)
pdfe_bad_file(inp_undefined_node undefined_node.inp
  "is not a valid Abaqus file: element 6 \\(line 22\\) refers to node 12, which no \\*NODE line defines$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/undefined_node.inp)
pdfe_bad_file(collapsed_quad collapsed.msh
  "collapsed.msh.*: 1 of 6 cells are inverted or not convex .* the first is cell 0 at \\(2.5, 5\\)$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/collapsed.msh
  --set "Loads/Traction=x=min: normal 1e6\\; x=max: normal 1e6")
# a mesh file cut short is named so (issue 31, 9). Before: the Abaqus
# rectangle cut inside its *PART loaded as half the mesh (exit 0, 48 of 96
# cells refined twice); the Gmsh files gave deal.II's "While creating cell 13
# ..., you are referencing a vertex with index -1" and "The string <$Nodes> is
# not recognized at the present position"
pdfe_bad_file(inp_cut_in_part cut_in_part.inp
  "cut_in_part.inp' .* is cut short: \\*PART \\(line 3\\) has no \\*END PART: the file ends in line 20, 3 lines into the \\*ELEMENT block of line 17$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/cut_in_part.inp --set "Mesh/Global refinements=2"
  --set "Loads/Traction=x=min: normal 1e6\\; x=max: normal 1e6")
pdfe_bad_file(msh_cut_in_elements cut_in_elements.msh
  "cut_in_elements.msh' .* is cut short: \\$Elements declares 16 elements, the file ends after 13 of them \\(in line 41\\)$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/cut_in_elements.msh
  --set "Loads/Traction=x=min: normal 1e6\\; x=max: normal 1e6")
pdfe_bad_file(msh41_cut_in_nodes cut_in_nodes.msh
  "cut_in_nodes.msh' .* is cut short: \\$Nodes declares 15 nodes, the file ends after 6 of them \\(in line 44\\)$"
  ${small} --set Mesh/Source=file --set Mesh/File=${work}/cut_in_nodes.msh
  --set "Loads/Traction=x=min: normal 1e6\\; x=max: normal 1e6")

# the macroscopic strain (27) of a bar held at y = min and pulled at y = max by
# 1e-5 m over L = 0.01 m is 1e-3 exactly (the held and pulled layers follow the
# prescribed values); the paper's 2 Delta / L read 0 here (gauge: the held edge)
# and 2e-3 from the pulled one
foreach(gauge y=min y=max)
  add_test(NAME cli.strain_of_a_one_sided_test_${gauge}
    COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh 'NR == 2 { e = $col[\"strain\"]; d = e - 1e-3; if (d < 0) d = -d; print \"strain\", e; exit !(d < 1e-12) }' ${work}/out_one_sided_${gauge}/load_steps.csv"
      $<TARGET_FILE:pdfe> ${small} --set "Loads/Traction=" --set "Postprocessing/Stress-strain boundary=${gauge}"
      --set "Loads/Prescribed displacement=y=min: 0, 0$<SEMICOLON> y=max: free, 1e-5*t" --output ${work}/out_one_sided_${gauge})
endforeach()
# the reaction of every support: the bar above, held at y = min and pulled at
# y = max, is in equilibrium (R(y=min) + R(y=max) = 0 to the solver
# tolerance), pulled back at the held edge (R_y < 0) and without shear
add_test(NAME cli.reactions_balance
  COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh 'NR == 2 { xl = $col[\"reaction_x(y=min)\"]; yl = $col[\"reaction_y(y=min)\"]; yh = $col[\"reaction_y(y=max)\"]; s = (yl + yh) / yh; if (s < 0) s = -s; if (xl < 0) xl = -xl; print \"R_y(y=min)\", yl, \"R_y(y=max)\", yh, \"relative sum\", s; exit !(yl < -100 && yh > 100 && s < 1e-4 && xl < 1e-6) }' ${work}/out_reactions/load_steps.csv && grep -q '\"reaction(y=min)\": \\[' ${work}/out_reactions/summary.json"
    $<TARGET_FILE:pdfe> ${small} --set "Loads/Traction="
    --set "Loads/Prescribed displacement=y=min: 0, 0$<SEMICOLON> y=max: free, 1e-5*t" --output ${work}/out_reactions)
# issue 31: a support's reaction is K q - f on its held rows of the very
# system the solver solved (doc/theory.md §4, §9), and reaction_imbalance
# says by how much the reactions and the load fail to sum to zero
# (reactions_balance.sh: the bound, and that the run's own figures are the
# sum the test computes from the reactions and the applied load). With the
# momentum-conserving partial volume they balance to 1e-6 for every solver.
# Before, the reactions were the PD kernel (13) at the held particles and
# reaction_imbalance did not exist: the implicit beam 39.914 N of 40 (R_x
# -0.091 N), the hybrid plate on rollers (uniform stress) 44.8 N of 30, the
# adaptive hybrid that switches to all PD -448 N of 300 before the switch;
# the hybrid's momentum_imbalance said 0. ADR's reactions were the same as
# now: its figure is the free rows' residual, up to sqrt(n) x Solver/Tolerance
# (1.3e-5 at 1e-6 on the beam), hence 1e-8 here.
set(reactions ${CMAKE_CURRENT_SOURCE_DIR}/reactions_balance.sh)
set(uniform_stress "Loads/Prescribed displacement=y=min: free, 0$<SEMICOLON> point 0, 0: 0, 0")
set(strip "Coupling/PD region=box 0, 0.006, 0.03, 0.014")
add_test(NAME cli.reactions.beam_adr
  COMMAND ${reactions} ${work}/out_reactions_beam_adr 0 -40 1e-6 $<TARGET_FILE:pdfe> ${scenes}/beam.prm
    --set Solver/Tolerance=1e-8)
foreach(linear cg-amg direct)
  add_test(NAME cli.reactions.beam_implicit_${linear}
    COMMAND ${reactions} ${work}/out_reactions_beam_${linear} 0 -40 1e-6 $<TARGET_FILE:pdfe> ${scenes}/beam.prm
      --set Solver/Method=implicit --set "Solver/Linear solver=${linear}")
endforeach()
# the hybrid under uniform stress (a roller under the plate: the splice
# passes the patch test there, doc/theory.md §17.3), implicit and ADR
add_test(NAME cli.reactions.hybrid_uniform_stress_implicit
  COMMAND ${reactions} ${work}/out_reactions_hybrid_implicit 0 30 1e-6 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set Solver/Method=implicit --set "Solver/Linear solver=direct" --set Coupling/Method=splice --set ${strip}
    --set ${uniform_stress})
add_test(NAME cli.reactions.hybrid_uniform_stress_adr
  COMMAND ${reactions} ${work}/out_reactions_hybrid_adr 0 30 1e-6 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set Solver/Tolerance=1e-9 --set Coupling/Method=splice --set ${strip} --set ${uniform_stress})
# the adaptive hybrid from an all-FE start under 10 MPa steps: at 40 MPa the
# FE strain passes 0.5 s0 everywhere and every cell switches to PD
add_test(NAME cli.reactions.hybrid_adaptive_uniform_stress
  COMMAND ${reactions} ${work}/out_reactions_hybrid_adaptive 0 300 1e-6 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set ${uniform_stress} --set "Loads/Traction=y=max: normal 1e7" --set Fracture/Enabled=true
    --set Loading/Protocol=steps --set "Loading/Load steps=4" --set "Loading/Final load factor=4"
    --set Coupling/Method=splice --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set Solver/Tolerance=1e-8)
# where the field is not affine the splice does not conserve momentum: the
# issue's clamped plate (-45.04 N before) carries -30.22 N, and its
# reaction_imbalance and momentum_imbalance say 0.0074 (0 before); the
# adaptive three-point bend of the notched beam, which switches cells (4
# switches) and breaks 28 bonds, misses by 0.31-0.78 in its 4 states (the
# kernel at the held particles before: 0.31-0.59, momentum_imbalance 0),
# and the log names the splice as the cause
add_test(NAME cli.reactions.hybrid_clamped_plate
  COMMAND sh -c "\"$0\" \"$@\" && grep -q 'they do not balance it: the model does not conserve momentum, by up to .* (the splice coupling' ${work}/out_reactions_hybrid_clamped.log"
    ${reactions} ${work}/out_reactions_hybrid_clamped 0 30 0.01 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set Solver/Method=implicit --set "Solver/Linear solver=direct" --set Coupling/Method=splice --set ${strip})
add_test(NAME cli.reactions.hybrid_adaptive_bend
  COMMAND sh -c "\"$0\" \"$@\" && grep -q 'switched to PD' ${work}/out_reactions_bend.log && grep -q 'the model does not conserve momentum, by up to .* (the splice coupling' ${work}/out_reactions_bend.log"
    ${reactions} ${work}/out_reactions_bend 0 0 1 $<TARGET_FILE:pdfe> ${scenes}/notched_beam.prm)
# the macroscopic stress (28) of a pulled edge is its support's reaction over
# W t (doc/theory.md §9): the hybrid plate pulled by 0.01 mm gives 15.32 MPa,
# within 1 % of the FE reference's reaction, 460.4 N / 3e-5 m^2 = 15.35 MPa
# (before: the kernel at the FE cells' particles, 22.90 MPa)
add_test(NAME cli.reactions.hybrid_stress_is_the_reaction
  COMMAND sh -c "\"$0\" \"$@\" > /dev/null && python3 -c \"import json, sys; s = json.load(open(sys.argv[1])); fe = s['fe_reaction(y=max)'][1] / 3e-5; print('stress', s['peak_stress'], 'FE reaction / (W t)', fe); sys.exit(abs(s['peak_stress'] - fe) > 0.01 * fe)\" ${work}/out_reactions_stress/summary.json"
    $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm --set "Loads/Traction=" --set "Postprocessing/Stress-strain boundary=y=max"
    --set "Loads/Prescribed displacement=y=min: 0, 0$<SEMICOLON> y=max: free, 1e-5*t" --set Solver/Method=implicit
    --set "Solver/Linear solver=direct" --set Coupling/Method=splice --set ${strip} --set "FE reference/Enabled=true"
    --set "FE reference/Refinements=0" --output ${work}/out_reactions_stress)
# the FE reference alone (Peridynamics/Enabled = false): fe_reaction(y=min)
# and fe_reaction_imbalance in summary.json (before: none)
add_test(NAME cli.reactions.fe_only
  COMMAND ${reactions} ${work}/out_reactions_fe 0 30 fe_1e-6 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set Peridynamics/Enabled=false --set "FE reference/Enabled=true" --set "FE reference/Refinements=0")
# Partial volume = paper on a distorted mesh: ADR's bonds do not conserve
# momentum, and the log says so with the figure, 0.0014 (before: -30.042 N
# and nothing said); `symmetric` balances to 3e-8
add_test(NAME cli.reactions.paper_partial_volume
  COMMAND sh -c "\"$0\" \"$@\" && grep -q 'reactions: with the load they sum to 0.001.* they do not balance it: the model does not conserve momentum, by up to .* (Peridynamics/Partial volume = paper' ${work}/out_reactions_paper.log && cmake -DSUMMARY=${work}/out_reactions_paper/summary.json \"-DCHECKS=reaction_imbalance>1e-4\" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake"
    ${reactions} ${work}/out_reactions_paper 0 30 1 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set "Mesh/Random distortion=0.2" --set "Peridynamics/Partial volume=paper" --set Solver/Tolerance=1e-8)
add_test(NAME cli.reactions.symmetric_partial_volume
  COMMAND ${reactions} ${work}/out_reactions_symmetric 0 30 1e-6 $<TARGET_FILE:pdfe> ${scenes}/clamped_plate.prm
    --set "Mesh/Random distortion=0.2" --set Solver/Tolerance=1e-8)
# every frame carries the displacement as a vector at the vertices (ParaView's
# Warp By Vector) and the damage of each particle
add_test(NAME cli.frames_have_a_displacement_vector
  COMMAND sh -c "$0 \"$@\" > /dev/null && grep -q '<DataArray[^>]* Name=\"pd_nodal_displacement\" NumberOfComponents=\"3\"' ${work}/out_frames/frames/fields_00002.vtu && grep -q 'Name=\"pd_damage\"' ${work}/out_frames/frames/fields_00002.vtu && grep -q 'frames/fields_00002.vtu' ${work}/out_frames/fields.pvd"
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Loading/Load steps=3" --set "Output/Frames=every step"
    --set "Output/Plots=false" --output ${work}/out_frames)
# Gmsh physical groups by name, for supports and loads (names with blanks too)
add_test(NAME cli.gmsh_physical_names_as_boundaries
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_named "converged==true;status==done" "summary.json profile_left.csv"
    $<TARGET_FILE:pdfe> ${small} --set Mesh/Source=file --set Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm_named.msh
    --set "Loads/Traction=top edge: normal 1e6" --set "Loads/Prescribed displacement=bottom: 0, 0"
    --set "Output/Edge profiles=left" --set "Output/Plots=false" --output ${work}/out_named)
# Abaqus *NSET / *SURFACE names (any case) select the same boundaries as the
# Gmsh physical groups of the same rectangle: the two runs agree to the last digit
add_test(NAME cli.abaqus_set_names_as_boundaries
  COMMAND sh -c "$0 \"$@\" > /dev/null && $0 ${small} --set Mesh/Source=file --set Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm_named.msh --set \"Loads/Traction=top edge: normal 1e6\" --set \"Loads/Prescribed displacement=bottom: 0, 0\" --set \"Output/Edge profiles=left\" --set Output/Plots=false --output ${work}/out_gmsh_names > /dev/null && tail -n +2 ${work}/out_abaqus_names/load_steps.csv | grep -q . && for f in load_steps.csv:load_steps.csv profile_Left.csv:profile_left.csv; do a=${work}/out_abaqus_names/\${f%%:*} b=${work}/out_gmsh_names/\${f#*:} && test -s \$a && test -s \$b || exit 1; diff \$a \$b | grep '^[<>]' | grep -v '^[<>] step,\\|^[<>] x,y,pd_u' && exit 1; done; echo same results"
    $<TARGET_FILE:pdfe> ${small} --set Mesh/Source=file --set Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm_sets.inp
    --set "Loads/Traction=topedge: normal 1e6" --set "Loads/Prescribed displacement=BOTTOM: 0, 0"
    --set "Output/Edge profiles=Left" --set "Output/Plots=false" --output ${work}/out_abaqus_names)
# Fracture/No-fail zones by Gmsh physical group and Abaqus set (issue 31,
# 10g; before: refused, "boundary 'left' is not 'id N', 'x=min', ...")
add_test(NAME cli.no_fail_zones_by_name
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_fail_zones_by_name.sh $<TARGET_FILE:pdfe> ${work} ${small}
    ${PROJECT_SOURCE_DIR}/tests/data)
pdfe_bad_input(abaqus_set_without_a_boundary_face
  "Loads/Prescribed displacement: no boundary face of the mesh is an edge of the mesh file's set 'Corner'"
  ${small} --set Mesh/Source=file --set Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm_sets.inp
  --set "Loads/Prescribed displacement=corner: 0, 0")
pdfe_bad_input(unknown_boundary_name
  "Loads/Traction: boundary 'lft' is not .* or a boundary name of the mesh file \\(bottom, left, right, top edge\\)"
  ${small} --set Mesh/Source=file --set Mesh/File=${PROJECT_SOURCE_DIR}/tests/data/rectangle_3x2_mm_named.msh
  --set "Loads/Traction=lft: normal 1e6")
# supports on points, as a user of Abaqus sets a pin and a roller: a block on
# a pin at (0, 0) and a roller at (0.01, 0) under 1 MPa on its top (10 N) is in
# equilibrium, each support taking half the load by symmetry (to the solver
# tolerance), the roller no horizontal force; the FE reference solves with
# the same supports at the nearest vertices
add_test(NAME cli.point_supports
  COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh 'NR == 2 { a = $col[\"reaction_y(point 0 0)\"]; b = $col[\"reaction_y(point 0.01 0)\"]; print \"R_y\", a, b; d = a + 5; if (d < 0) d = -d; e = b + 5; if (e < 0) e = -e; exit !(d < 1e-4 && e < 1e-4) }' ${work}/out_points/load_steps.csv && grep -q '\"status\": \"done\"' ${work}/out_points/summary.json"
    $<TARGET_FILE:pdfe> ${small} --set "Loads/Traction=y=max: normal 1e6" --set "FE reference/Enabled=true"
    --set "Loads/Prescribed displacement=point 0, 0: 0, 0$<SEMICOLON> point 0.01, 0: free, 0" --output ${work}/out_points)
pdfe_bad_input(point_support_outside_body "Loads/Prescribed displacement: the point \\(0.5, 0\\) lies outside the body"
  ${small} --set "Loads/Prescribed displacement=point 0.5, 0: 0, 0")
pdfe_bad_input(point_support_syntax "'point 0.5' is not 'point X, Y' \\[m\\]"
  ${small} --set "Loads/Prescribed displacement=point 0.5: 0, 0")
# the solver figures of summary.json are over the whole protocol: its
# iterations are those of every step (the load history counts them so far),
# not of the last relaxation
add_test(NAME cli.solver_figures_over_the_whole_protocol
  COMMAND sh -c "$0 \"$@\" > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.sh 'NR > 1 { if (NR == 2) first = $col[\"iterations\"]; last = $col[\"iterations\"] } END { print first, last; exit !(last > first) }' ${work}/out_totals/load_steps.csv && total=$(grep -o '\"iterations\": [0-9]*' ${work}/out_totals/summary.json | grep -o '[0-9]*$') && last=$(tail -1 ${work}/out_totals/load_steps.csv | awk -F, '{ print $3 }') && echo \"summary $total, last row $last\" && test \"$total\" = \"$last\""
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Loading/Load steps=4" --set "Output/Plots=false" --output ${work}/out_totals)
# the inputs the fuzz test found (tests/data/fuzz/findings/README.md), kept as a regression test
add_test(NAME cli.fuzz_findings COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_findings.sh $<TARGET_FILE:pdfe> ${work})
set_tests_properties(cli.fuzz_findings PROPERTIES TIMEOUT 600)

# --- the bond law (issue "calibrated quasi-brittle bond", doc/theory.md §3.2, §3.3) ---
set(b5 ${PROJECT_SOURCE_DIR}/benchmarks/b5_griffith)
set(bilinear --set "Fracture/Bond law=bilinear" --set "Fracture/Critical stretch=discrete")
pdfe_bad_input(bilinear_hybrid "Fracture/Bond law = bilinear: bilinear bonds are followed by all-PD ADR and the all-PD implicit solver; the PD/FE hybrid"
  ${b5}/b5_coarse.prm ${bilinear} --set Coupling/Method=splice)
pdfe_bad_input(teeth_adr "Fracture/Teeth = 16: applies to the implicit solver \\(Solver/Method = implicit\\); ADR follows"
  ${b5}/b5_coarse.prm ${bilinear} --set "Fracture/Teeth=16")
pdfe_bad_input(teeth_brittle "Fracture/Teeth = 16: applies to Bond law = bilinear only"
  ${b5}/b5_coarse.prm --set Solver/Method=implicit --set "Fracture/Teeth=16")
pdfe_bad_input(teeth_one "command line \\(--set Fracture/Teeth\\): The string <1> does not match the given pattern <\\[Integer range 2"
  ${b5}/b5_coarse.prm ${bilinear} --set Solver/Method=implicit --set "Fracture/Teeth=1")
pdfe_bad_input(teeth_typo "command line \\(--set Fracture/Teeth\\): The string <3x> does not match"
  ${b5}/b5_coarse.prm ${bilinear} --set Solver/Method=implicit --set "Fracture/Teeth=3x")
pdfe_bad_input(softening_ratio_one "Fracture/Softening ratio = 1: must lie in \\(0, 1\\)"
  ${b5}/b5_coarse.prm ${bilinear} --set "Fracture/Softening ratio=1")
pdfe_bad_input(softening_ratio_negative "Fracture/Softening ratio = -0.5: must lie in \\(0, 1\\)"
  ${b5}/b5_coarse.prm ${bilinear} --set "Fracture/Softening ratio=-0.5")
pdfe_bad_input(softening_ratio_brittle "Fracture/Softening ratio = 0.3: applies to Bond law = bilinear only"
  ${b5}/b5_coarse.prm --set "Fracture/Softening ratio=0.3")
pdfe_bad_input(tensile_strength_brittle "Fracture/Tensile strength = 3e6: applies to Bond law = bilinear only"
  ${b5}/b5_coarse.prm --set "Fracture/Tensile strength=3e6")
# s_p = f_t / E = 1.67e-2 above every s* (about 1e-3): the bond would break before it softens
pdfe_bad_input(tensile_strength_too_high "Fracture/Tensile strength = 5e\\+08 Pa gives s_p = f_t / E = 0.0166667, not below the smallest critical stretch"
  ${b5}/b5_coarse.prm ${bilinear} --set "Fracture/Tensile strength=5e8")
pdfe_bad_input(bond_law_typo "Fracture/Bond law"
  ${b5}/b5_coarse.prm --set "Fracture/Bond law=bilinaer")
# the energy of a crack that grows quasi-statically, brittle at the discrete
# s* and bilinear, m = 3, 4: G0 within 5 % (stable_crack_energy.sh)
add_test(NAME cli.stable_crack_energy
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stable_crack_energy.sh $<TARGET_FILE:pdfe> ${work})
# B5 coarse (60 x 60 cells, m = 3, steps of 0.025 sigma_c): the calibrated
# bilinear bond starts the crack at the LEFM load within 10 % (measured 0.925
# at ADR tolerance 1e-8; brittle at the continuum s0 1.625, at the discrete
# s* 1.425), along y = 0. Looser tolerances depend on round-off: 1e-6 reads
# 0.975 (a creeping softening zone passes the convergence test, doc/theory.md
# §3.2), 1e-7 read 0.925 and, since the sums are exact (§18.2), 0.875
add_test(NAME cli.b5_bilinear_onset
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b5_bilinear
    "status==specimen_failed;largest_equilibrium_load_factor>0.9;largest_equilibrium_load_factor<1.1;crack_deviation<0.003"
    "load_steps.csv summary.json"
    $<TARGET_FILE:pdfe> ${b5}/b5_coarse.prm ${bilinear} --set "Loading/Load steps=80" --set "Solver/Tolerance=1e-8"
    --output ${work}/out_b5_bilinear)
# the same with the implicit solver's saw-tooth (doc/theory.md §3.4, 32 teeth,
# CHOLMOD with rank-one downdates): measured 0.85 (64 teeth 0.85, 128 teeth
# 0.875; ADR at tolerance 1e-7 and 1e-8 0.925). On this coarse mesh (a / delta = 2) the
# softening zone is long against the crack and the onset lies below LEFM;
# the brittle bond's 1.425-1.625 shows the trapping the saw-tooth removes
# softening bonds under mpirun: kappa and the stiffness on every rank's share
# as on the whole model (B5 coarse, the bilinear law, 40 steps)
pdfe_same_for_ranks(c4_b5_bilinear "2" ${b5}/b5_coarse.prm ${bilinear} --set "Loading/Load steps=40")
add_test(NAME cli.b5_bilinear_onset_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.sh 0 ${work}/out_b5_bilinear_implicit
    "status==specimen_failed;largest_equilibrium_load_factor>0.8;largest_equilibrium_load_factor<1.05;crack_deviation<0.003"
    "load_steps.csv summary.json"
    $<TARGET_FILE:pdfe> ${b5}/b5_coarse.prm ${bilinear} --set "Loading/Load steps=80" --set Solver/Method=implicit
    --set "Solver/Linear solver=direct" --output ${work}/out_b5_bilinear_implicit)
# a restart in the middle of the softening (step 36 of 80, 0.9 sigma_c: bonds
# at the tips partly softened, their kappa in the checkpoint) ends as the run
# without a stop, bit for bit
add_test(NAME cli.restart_matches_uninterrupted_bilinear
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_bilinear 36
    $<TARGET_FILE:pdfe> ${b5}/b5_coarse.prm ${bilinear} --set "Loading/Load steps=80" --set "Output/Checkpoint every=4")
# the same for the implicit solver's saw-tooth: kappa holds the tooth (doc/theory.md §3.4)
add_test(NAME cli.restart_matches_uninterrupted_bilinear_implicit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_bilinear_implicit 32
    $<TARGET_FILE:pdfe> ${b5}/b5_coarse.prm ${bilinear} --set "Loading/Load steps=80" --set Solver/Method=implicit
    --set "Solver/Linear solver=direct" --set "Output/Checkpoint every=4")
# ADR restarted after bonds broke (B2 coarse, step 11 of 20): its densities,
# from the intact bonds, come from the checkpoint
add_test(NAME cli.restart_matches_uninterrupted_adr_cracked
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches.sh ${work}/restart_adr_cracked 11
    $<TARGET_FILE:pdfe> ${b2}/b2_coarse.prm --set "Solver/Method=adr" --set "Output/Checkpoint every=1")
# without --threads pdfe uses every core, as its help says (it used one before 2026-12-21)
add_test(NAME cli.threads_default_all_cores
  COMMAND sh -c "$0 \"$@\" > ${work}/out_threads_default.log 2>&1 && grep -q \"\\\"threads\\\": $(nproc)\" ${work}/out_threads_default/summary.json"
    $<TARGET_FILE:pdfe> ${small} --output ${work}/out_threads_default)
