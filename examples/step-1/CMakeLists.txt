# step-1 against an installed pdfe:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<pdfe's install prefix> && cmake --build build && build/step-1
cmake_minimum_required(VERSION 3.18)
project(step-1 LANGUAGES CXX)
find_package(pdfe REQUIRED)
add_executable(step-1 step-1.cc)
target_link_libraries(step-1 PRIVATE pdfe::pdfe)
