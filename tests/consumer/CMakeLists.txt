# A project outside mps2d's source tree, built against an installed mps2d
# (tests/CMakeLists.txt, test install_consumer): the README's find_package
# example, plus a body model registered from outside (main.cpp).
cmake_minimum_required(VERSION 3.25)
# C as well as C++: mps2d's package finds HDF5, whose FindHDF5 probes the C wrapper.
project(mps2d_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mps2d 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mps2d::app mps2d::bodies)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic)
