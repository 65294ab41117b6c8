# Unit and physics tests: one GoogleTest executable per folder tests/<area>/,
# each test case one ctest ("area.Suite.Case"); command-line tests in tests/cli/.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(pdfe_test_main STATIC common/test_main.cc)
target_link_libraries(pdfe_test_main PUBLIC pdfe_core GTest::gtest)
target_include_directories(pdfe_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(pdfe_test_main PUBLIC
  PDFE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_precompile_headers(pdfe_test_main REUSE_FROM pdfe_core)

file(GLOB test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${test_areas})
  get_filename_component(area ${area_dir} NAME)
  if(IS_DIRECTORY ${area_dir} AND NOT area MATCHES "^(common|data|mpi)$")
    file(GLOB sources CONFIGURE_DEPENDS ${area_dir}/*.cc)
    if(sources)
      add_executable(test_${area} ${sources})
      target_link_libraries(test_${area} PRIVATE pdfe_test_main)
      target_precompile_headers(test_${area} REUSE_FROM pdfe_core)
      # the fuzz test runs thousands of scenes: under a minute, with room for a slow machine
      set(properties)
      if(area STREQUAL "fuzz" AND PDFE_SANITIZE)
        set(properties PROPERTIES TIMEOUT 1200)  # AddressSanitizer: 3-10 times slower, forks slower still
      elseif(area STREQUAL "fuzz")
        set(properties PROPERTIES TIMEOUT 180)
      endif()
      gtest_discover_tests(test_${area} TEST_PREFIX "${area}." DISCOVERY_TIMEOUT 120
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} ${properties})
    endif()
  endif()
endforeach()

# pdfe_add_mpi_test(NAME NP COMMAND...): the ctest NAME.mpirun=NP runs COMMAND
# under mpiexec on NP ranks of one thread each, as deal.II names its MPI
# tests. Open MPI refuses to run as root (CI) and more ranks than cores
# unless told by these variables (MPICH ignores them; it would reject the
# equivalent flags).
set(PDFE_MPI_ENVIRONMENT
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;DEAL_II_NUM_THREADS=1")
function(pdfe_add_mpi_test name np)
  add_test(NAME ${name}.mpirun=${np}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS} ${ARGN} ${MPIEXEC_POSTFLAGS})
  set_tests_properties(${name}.mpirun=${np} PROPERTIES PROCESSORS ${np} TIMEOUT 300
    ENVIRONMENT "${PDFE_MPI_ENVIRONMENT}")
endfunction()

# the MPI unit tests: one executable, run whole at 1, 2 and 3 ranks
file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cc)
add_executable(test_mpi ${mpi_sources})
target_link_libraries(test_mpi PRIVATE pdfe_core GTest::gtest)
target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(test_mpi PRIVATE PDFE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_precompile_headers(test_mpi REUSE_FROM pdfe_core)
foreach(np 1 2 3)
  pdfe_add_mpi_test(mpi.unit ${np} $<TARGET_FILE:test_mpi>)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

add_subdirectory(library)
