# A program built against the installed nurbsub package:
#   cmake -S examples/subdivide-curve -B build-example -DCMAKE_PREFIX_PATH=<nurbsub's prefix>
#   cmake --build build-example && build-example/subdivide-curve
cmake_minimum_required(VERSION 3.25)
project(subdivide-curve LANGUAGES CXX)

find_package(nurbsub 0.1 REQUIRED)

add_executable(subdivide-curve main.cpp)
target_compile_features(subdivide-curve PRIVATE cxx_std_20)
# nurbsub::formats brings the layers it builds on (mesh, surface, kernel) with it.
target_link_libraries(subdivide-curve PRIVATE nurbsub::formats)
