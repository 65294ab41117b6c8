# step-3 against an installed pdfe:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdfe's install prefix> && cmake --build build && cd build && ./step-3
cmake_minimum_required(VERSION 3.18)
project(step-3 LANGUAGES CXX)
find_package(pdfe REQUIRED)
add_executable(step-3 step-3.cc)
target_link_libraries(step-3 PRIVATE pdfe::pdfe)
# the scene, beside the program
configure_file(step-3.prm ${CMAKE_CURRENT_BINARY_DIR}/step-3.prm COPYONLY)
