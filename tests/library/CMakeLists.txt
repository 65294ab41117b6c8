# pdfe as a library (README.md, "pdfe as a library"): the installed tree and
# the Debian package, each with the examples built against it as outside
# projects. Not under the sanitizers (Makefile): the examples would inherit
# the instrumentation through pdfe::pdfe.
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(examples ${CMAKE_SOURCE_DIR}/examples)

add_test(NAME library.install
  COMMAND sh -c "rm -rf '${work}/prefix' && '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix '${work}/prefix' > '${work}/install.log'")
set_tests_properties(library.install PROPERTIES FIXTURES_SETUP pdfe_installed)

# each example: built against the installed tree and run on its small case;
# step-1 as a developer builds it, in Debug (one deal.II library all the same)
foreach(step step-1 step-2 step-3 step-4)
  set(type Release)
  if(step STREQUAL "step-1")
    set(type Debug)
  endif()
  add_test(NAME library.${step}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_example.sh ${work}/prefix ${examples}/${step} ${work}/${step})
  set_tests_properties(library.${step} PROPERTIES FIXTURES_REQUIRED pdfe_installed PROCESSORS 2
    ENVIRONMENT "DEAL_II_NUM_THREADS=2;BUILD_TYPE=${type}")
endforeach()

# step-1 on 2 ranks: the same ADR iterations and, to the FE solver's tolerance, the same error as on one
add_test(NAME library.step-1.mpirun=2
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/step_1_on_ranks.sh ${work}/prefix ${examples}/step-1 ${work}/step-1-mpi
    ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
set_tests_properties(library.step-1.mpirun=2 PROPERTIES FIXTURES_REQUIRED pdfe_installed PROCESSORS 2
  ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")

# the Debian package: pdfe --version, and every example from the unpacked package alone
add_test(NAME library.deb_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh ${CMAKE_BINARY_DIR} ${work}/deb)
set_tests_properties(library.deb_package PROPERTIES PROCESSORS 2 ENVIRONMENT "DEAL_II_NUM_THREADS=2")

# make doc: Doxygen fails on any warning (an undocumented public class, function or member)
if(TARGET doc)
  add_test(NAME library.api_documentation
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target doc)
endif()

# the layout of .clang-format: fails on any file clang-format would change
if(TARGET format-check)
  add_test(NAME library.clang_format COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target format-check)
endif()
