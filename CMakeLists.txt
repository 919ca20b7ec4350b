cmake_minimum_required(VERSION 3.25)
# The version is set here only: the package version file, nurbsub.pc, pyproject (through
# scikit-build-core's regex on this line) and nurbsub/kernel/version.hpp (the CLI's --version)
# all take it from here.
project(nurbsub VERSION 0.1.0
        DESCRIPTION "Non-uniform, general-degree B-spline subdivision (refine and smooth)"
        LANGUAGES CXX)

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
# Tests and the benchmark by default only when nurbsub is the project being built, not when it
# is a subproject (add_subdirectory, FetchContent) of another one.
option(NURBSUB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(NURBSUB_BUILD_BENCH "Build the benchmark (needs OCCT and OpenSubdiv)" ${PROJECT_IS_TOP_LEVEL})
option(NURBSUB_BUILD_APPS "Build the nurbsub command-line tool" ON)
option(NURBSUB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NURBSUB_FUZZ "Build the libFuzzer targets (clang)" OFF)
# The Python module (python/, pybind11). Off by default in sanitizer and fuzz builds: an
# instrumented module cannot be loaded into an uninstrumented interpreter. With it the layers'
# libraries are built position-independent (the module is a shared object that links them).
# `pip install .` (pyproject.toml) builds the libraries and the module only.
if(PROJECT_IS_TOP_LEVEL AND NOT NURBSUB_SANITIZE AND NOT NURBSUB_FUZZ)
  set(_nurbsub_python_default ON)
else()
  set(_nurbsub_python_default OFF)
endif()
option(NURBSUB_BUILD_PYTHON "Build the Python module nurbsub (pybind11)" ${_nurbsub_python_default})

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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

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
# PNG pictures (src/formats/png_cairo.cpp) through cairo (Debian's libcairo2-dev), on when found.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(NURBSUB_CAIRO QUIET IMPORTED_TARGET cairo)
endif()
option(NURBSUB_WITH_CAIRO "PNG pictures through cairo" ${NURBSUB_CAIRO_FOUND})
if(NURBSUB_WITH_CAIRO AND NOT NURBSUB_CAIRO_FOUND)
  message(FATAL_ERROR "NURBSUB_WITH_CAIRO is on, but cairo was not found: install libcairo2-dev")
endif()

add_subdirectory(src)
if(NURBSUB_BUILD_APPS)
  add_subdirectory(apps)
  if(TARGET nurbsub)
    install(TARGETS nurbsub RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
if(NURBSUB_BUILD_PYTHON)
  # Found here, not in python/, so that the tests (tests/python) run the same interpreter.
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

# The CMake package: nurbsub::NAME for every layer (installed by nurbsub_layer), a config file
# that finds the dependencies the layers' interfaces name, and a version file. export() makes
# the same targets usable from this build tree (find_package with nurbsub_DIR set to it).
set(NURBSUB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/nurbsub)
install(EXPORT nurbsubTargets NAMESPACE nurbsub:: DESTINATION ${NURBSUB_CMAKE_DIR})
export(EXPORT nurbsubTargets NAMESPACE nurbsub:: FILE ${PROJECT_BINARY_DIR}/nurbsubTargets.cmake)
configure_package_config_file(cmake/nurbsubConfig.cmake.in ${PROJECT_BINARY_DIR}/nurbsubConfig.cmake
                              INSTALL_DESTINATION ${NURBSUB_CMAKE_DIR})
# Before 1.0 a minor release may break the API: SameMinorVersion; from 1.0 on, SameMajorVersion.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/nurbsubConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/nurbsubConfig.cmake ${PROJECT_BINARY_DIR}/nurbsubConfigVersion.cmake
        DESTINATION ${NURBSUB_CMAKE_DIR})

# pkg-config: one nurbsub.pc for all layers, libraries listed dependents first (the order
# static linking needs; layers are recorded in dependency order, so reversed).
get_property(_nurbsub_layers GLOBAL PROPERTY NURBSUB_LAYERS)
set(NURBSUB_PC_LIBS "")
foreach(_entry ${_nurbsub_layers})
  string(REGEX REPLACE ":.*" "" _layer "${_entry}")
  string(PREPEND NURBSUB_PC_LIBS " -lnurbsub_${_layer}")
endforeach()
if(BUILD_SHARED_LIBS)
  set(NURBSUB_PC_REQUIRES "eigen3 openmesh")
  set(NURBSUB_PC_REQUIRES_PRIVATE "gmp mpfr")
  set(NURBSUB_PC_LIBS_PRIVATE "-pthread")
else()
  # Static libraries: their dependencies are the user's to link as well.
  set(NURBSUB_PC_REQUIRES "eigen3 openmesh gmp mpfr")
  if(NURBSUB_WITH_CAIRO)
    string(APPEND NURBSUB_PC_REQUIRES " cairo")
  endif()
  set(NURBSUB_PC_REQUIRES_PRIVATE "")
  if(NURBSUB_WITH_OCCT)
    # OCCT ships no pkg-config file: its libraries by name, from Debian's library folder.
    string(APPEND NURBSUB_PC_LIBS " -lTKSTEP -lTKSTEPBase -lTKIGES -lTKXSBase -lTKTopAlgo -lTKBRep -lTKGeomBase -lTKG3d -lTKMath -lTKernel")
  endif()
  string(APPEND NURBSUB_PC_LIBS " -pthread")
  set(NURBSUB_PC_LIBS_PRIVATE "")
endif()
configure_file(cmake/nurbsub.pc.in ${PROJECT_BINARY_DIR}/nurbsub.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/nurbsub.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(NURBSUB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(NURBSUB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
