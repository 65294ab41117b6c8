# step-4 against an installed pdfe:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdfe's install prefix> && cmake --build build && cd build && ./step-4
cmake_minimum_required(VERSION 3.18)
project(step-4 LANGUAGES CXX)
find_package(pdfe REQUIRED)
add_executable(step-4 step-4.cc)
target_link_libraries(step-4 PRIVATE pdfe::pdfe)
# the scene, beside the program
configure_file(step-4.prm ${CMAKE_CURRENT_BINARY_DIR}/step-4.prm COPYONLY)
