# step-2 against an installed pdfe:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdfe's install prefix> && cmake --build build && cd build && ./step-2
cmake_minimum_required(VERSION 3.18)
project(step-2 LANGUAGES CXX)
find_package(pdfe REQUIRED)
add_executable(step-2 step-2.cc)
target_link_libraries(step-2 PRIVATE pdfe::pdfe)
# the scene, beside the program
configure_file(step-2.prm ${CMAKE_CURRENT_BINARY_DIR}/step-2.prm COPYONLY)
