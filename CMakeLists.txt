cmake_minimum_required(VERSION 3.25)
project(nurbsub VERSION 0.1.0 LANGUAGES CXX)

# Layers, each its own target, dependencies one way only (src/CMakeLists.txt):
#   kernel (Eigen) <- surface <- mesh (OpenMesh) <- formats (nlohmann-json), validate (CGAL) <- apps
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NURBSUB_WERROR "Treat warnings as errors" OFF)
option(NURBSUB_BUILD_TESTS "Build the test suite" ON)
option(NURBSUB_BUILD_BENCH "Build the benchmark (needs OCCT and OpenSubdiv)" ON)
option(NURBSUB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NURBSUB_FUZZ "Build the libFuzzer targets (clang)" OFF)

add_library(nurbsub_warnings INTERFACE)
target_compile_options(nurbsub_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(NURBSUB_WERROR)
  target_compile_options(nurbsub_warnings INTERFACE -Werror)
endif()
if(NURBSUB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NURBSUB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)

# STEP and IGES (src/formats/cad_occt.cpp) need OCCT's data exchange (Debian's
# libocct-data-exchange-dev); OCCT 7.6's CMake package lives in .../cmake/opencascade. On by
# default when found; off, the STEP/IGES functions throw a UsageError saying so.
find_package(OpenCASCADE CONFIG QUIET HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/opencascade)
set(_nurbsub_occt_found OFF)
if(OpenCASCADE_FOUND AND TARGET TKSTEP AND TARGET TKIGES)
  set(_nurbsub_occt_found ON)
endif()
option(NURBSUB_WITH_OCCT "STEP and IGES input and output through OCCT" ${_nurbsub_occt_found})
if(NURBSUB_WITH_OCCT AND NOT _nurbsub_occt_found)
  message(FATAL_ERROR "NURBSUB_WITH_OCCT is on, but OCCT's data exchange (TKSTEP, TKIGES) was not found: install libocct-data-exchange-dev")
endif()

add_subdirectory(src)
add_subdirectory(apps)

if(NURBSUB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(NURBSUB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
