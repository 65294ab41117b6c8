# pdfe: peridynamic fracture on the barycentres of a deal.II quad mesh.
cmake_minimum_required(VERSION 3.18)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release or Debug)" FORCE)
endif()

project(pdfe VERSION 0.9.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(PDFE_NATIVE "Compile for the host CPU (-march=native)" ON)
option(PDFE_AVX512 "With PDFE_NATIVE: use AVX-512 where the host has it (the AVX-512 force kernel; other last bits than an AVX2 host)" OFF)
option(PDFE_WERROR "Treat warnings as errors" ON)
option(PDFE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (make sanitize)" OFF)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG})  # the imported targets deal.ii and deal.ii.g
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_program(GNUPLOT_EXECUTABLE gnuplot)
# the direct solver of the implicit method: CHOLMOD (SuiteSparse, as deal.II's UMFPACK)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# zlib: the VTK CellData that pdfe writes next to deal.II's arrays (source/simulator/output.cc)
find_package(ZLIB REQUIRED)

foreach(feature TRILINOS P4EST MPI HDF5 TBB)
  if(NOT DEAL_II_WITH_${feature})
    message(FATAL_ERROR "pdfe needs deal.II configured with ${feature}")
  endif()
endforeach()

# deal.II and its dependencies, as system headers so that their warnings stay theirs.
add_library(pdfe_dependencies INTERFACE)
target_include_directories(pdfe_dependencies SYSTEM INTERFACE
  ${DEAL_II_INCLUDE_DIRS} ${NANOFLANN_INCLUDE_DIR} ${EIGEN3_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR})
# deal.II's debug library with a Debug build, its release library otherwise.
# The choice is made here, not by the configuration of a program built
# against the installed pdfe: a Debug program must not load both libraries.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(PDFE_DEAL_II_TARGET ${DEAL_II_TARGET_DEBUG})
  set(PDFE_DEAL_II_DEFINITIONS ${DEAL_II_USER_DEFINITIONS_DEBUG})
else()
  set(PDFE_DEAL_II_TARGET ${DEAL_II_TARGET_RELEASE})
  set(PDFE_DEAL_II_DEFINITIONS ${DEAL_II_USER_DEFINITIONS_RELEASE})
endif()
target_compile_definitions(pdfe_dependencies INTERFACE
  ${DEAL_II_USER_DEFINITIONS} OMPI_SKIP_MPICXX ${PDFE_DEAL_II_DEFINITIONS})
target_link_libraries(pdfe_dependencies INTERFACE
  ${PDFE_DEAL_II_TARGET} MPI::MPI_CXX Eigen3::Eigen ${CHOLMOD_LIBRARY})
target_link_options(pdfe_dependencies INTERFACE -fuse-ld=gold)
# Through pdfe_dependencies every target of pdfe gets them: pdfe_core, the
# executables, the tests and benchmarks (one set of flags, so that they share
# the precompiled header). The third-party libraries stay uninstrumented.
if(PDFE_SANITIZE)
  set(PDFE_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_compile_options(pdfe_dependencies INTERFACE ${PDFE_SANITIZE_FLAGS})
  target_link_options(pdfe_dependencies INTERFACE ${PDFE_SANITIZE_FLAGS})
endif()

set(PDFE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wold-style-cast
                  -Woverloaded-virtual -Wnull-dereference)
if(PDFE_WERROR)
  list(APPEND PDFE_WARNINGS -Werror)
endif()

# The core library: mesh -> particles, PD, FE, solvers, io, scene, and coupling/.
file(GLOB_RECURSE PDFE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc ${CMAKE_SOURCE_DIR}/coupling/source/*.cc)
list(REMOVE_ITEM PDFE_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)
# shared: the models that register themselves (base/registry.h) are all kept
add_library(pdfe_core SHARED ${PDFE_SOURCES})
# no pdfe_core_EXPORTS macro: the executables reuse the library's precompiled header
set_target_properties(pdfe_core PROPERTIES DEFINE_SYMBOL "")
target_include_directories(pdfe_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/coupling/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# the installed package's target is pdfe::pdfe
set_target_properties(pdfe_core PROPERTIES EXPORT_NAME pdfe VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_libraries(pdfe_core PUBLIC pdfe_dependencies PRIVATE ZLIB::ZLIB)
# -fPIC for every target: the executables reuse the shared library's precompiled header
# -ffp-contract=off: GCC fuses a * b + c into one FMA where it chooses, and it
# chooses differently in different inlined copies of the same source (a TBB
# body run by the calling thread and by a worker), which made block sums
# depend on the thread that ran them (doc/theory.md §15)
# -mno-avx512f with -march=native unless PDFE_AVX512: with AVX-512 the same
# source gives other last bits than on an AVX2 host (the AVX-512 force
# kernel, the vector width of the omp simd reductions): B2 coarse's first
# load step took 272 ADR iterations against 234, and five tests tuned on the
# AVX2 host failed (doc/theory.md §15).
set(PDFE_MARCH)
if(PDFE_NATIVE)
  set(PDFE_MARCH -march=native)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mno-avx512f PDFE_HAS_NO_AVX512)
  if(PDFE_HAS_NO_AVX512 AND NOT PDFE_AVX512)
    list(APPEND PDFE_MARCH -mno-avx512f)
  endif()
endif()
# A program built against the installed package gets -fopenmp-simd and
# -ffp-contract=off (pdfe's inline functions round as in the library), not
# pdfe's warnings, -march or precompiled header.
target_compile_options(pdfe_core PUBLIC -fopenmp-simd -fno-math-errno -ffp-contract=off
  $<BUILD_INTERFACE:${PDFE_WARNINGS} -fPIC $<$<CONFIG:Release>:-O3> ${PDFE_MARCH}>)
target_compile_definitions(pdfe_core PUBLIC $<BUILD_INTERFACE:
  PDFE_GNUPLOT="${GNUPLOT_EXECUTABLE}"
  PDFE_VERSION="${PROJECT_VERSION}"
  PDFE_SOURCE_DIR="${CMAKE_SOURCE_DIR}">)
target_precompile_headers(pdfe_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include/pdfe/base/precompiled.h>)

add_executable(pdfe ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(pdfe PRIVATE pdfe_core)
target_precompile_headers(pdfe REUSE_FROM pdfe_core)
set_target_properties(pdfe PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# install and cpack take what is built (ctest packs and installs the tree it tests; they never rebuild)
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
# Installation: `cmake --install build --prefix DIR` gives DIR/bin/pdfe, the
# library, the headers and the CMake package (find_package(pdfe) with the
# target pdfe::pdfe); `cpack -G DEB` packs the same tree (README.md).
install(TARGETS pdfe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pdfe_core pdfe_dependencies EXPORT pdfeTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/ ${CMAKE_SOURCE_DIR}/coupling/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/doc/theory.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(PDFE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pdfe)
install(EXPORT pdfeTargets NAMESPACE pdfe:: DESTINATION ${PDFE_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/pdfeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pdfeConfig.cmake INSTALL_DESTINATION ${PDFE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pdfeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pdfeConfig.cmake ${CMAKE_BINARY_DIR}/pdfeConfigVersion.cmake
  DESTINATION ${PDFE_CMAKE_DIR})

# The Debian package: pdfe and the development files, depending on the
# Debian packages pdfe was built with (scripts/install-dependencies).
set(CPACK_PACKAGE_NAME pdfe)
set(CPACK_PACKAGE_VENDOR "pdfe developers")
set(CPACK_PACKAGE_CONTACT "pdfe developers <pdfe@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "peridynamic fracture on the barycentres of a deal.II quad mesh, coupled with FE")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "libdeal.ii-dev (>= 9.4), libeigen3-dev, libnanoflann-dev, libsuitesparse-dev, libopenmpi-dev, openmpi-bin")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
include(CPack)

# make doc: the API documentation with Doxygen (doc/Doxyfile.in), in build/doc/html
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  configure_file(${CMAKE_SOURCE_DIR}/doc/Doxyfile.in ${CMAKE_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/Doxyfile
    COMMENT "API documentation: ${CMAKE_BINARY_DIR}/doc/html/index.html" VERBATIM)
else()
  message(STATUS "Doxygen not found (Debian: doxygen): no doc target")
endif()

# make format / make format-check: the C++ layout of .clang-format (clang-format 14)
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format-14 clang-format)
if(CLANG_FORMAT_EXECUTABLE)
  add_custom_target(format COMMAND ${CMAKE_SOURCE_DIR}/tests/library/check_format.sh ${CMAKE_SOURCE_DIR}
    ${CLANG_FORMAT_EXECUTABLE} -i VERBATIM)
  add_custom_target(format-check COMMAND ${CMAKE_SOURCE_DIR}/tests/library/check_format.sh ${CMAKE_SOURCE_DIR}
    ${CLANG_FORMAT_EXECUTABLE} VERBATIM)
else()
  message(STATUS "clang-format not found (Debian: clang-format): no format targets")
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
