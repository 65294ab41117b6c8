# Benchmark programs (speed); scenes, scripts and results live in benchmarks/<name>/.
find_package(CLI11 2.1 REQUIRED CONFIG)  # their command lines (libcli11-dev, header-only)
add_executable(pdfe_kernel_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/kernel/kernel_benchmark.cc)
target_link_libraries(pdfe_kernel_benchmark PRIVATE pdfe_core CLI11::CLI11)
target_precompile_headers(pdfe_kernel_benchmark REUSE_FROM pdfe_core)

add_executable(pdfe_speed_vs_error ${CMAKE_CURRENT_SOURCE_DIR}/speed_vs_error/speed_vs_error.cc)
target_link_libraries(pdfe_speed_vs_error PRIVATE pdfe_core CLI11::CLI11)
target_precompile_headers(pdfe_speed_vs_error REUSE_FROM pdfe_core)

add_executable(pdfe_fe_matrix_free_vmult ${CMAKE_CURRENT_SOURCE_DIR}/fe_reference/matrix_free_vmult.cc)
target_link_libraries(pdfe_fe_matrix_free_vmult PRIVATE pdfe_core)
target_precompile_headers(pdfe_fe_matrix_free_vmult REUSE_FROM pdfe_core)

add_executable(pdfe_adr_ranks ${CMAKE_CURRENT_SOURCE_DIR}/parallel/adr_ranks.cc)
target_link_libraries(pdfe_adr_ranks PRIVATE pdfe_core CLI11::CLI11)
target_precompile_headers(pdfe_adr_ranks REUSE_FROM pdfe_core)
