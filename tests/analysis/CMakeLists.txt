# The analysis layer: subdivision matrices, spectra, stencils, characteristic maps and the
# tuner against closed forms, published values and the quad path itself; the CLI's analyze and
# tune commands (pytest, with scipy reading the MatrixMarket export when it is installed).
add_executable(analysis_tests analysis_test.cpp tune_test.cpp boundary_analysis_test.cpp)
target_link_libraries(analysis_tests PRIVATE nurbsub_analysis GTest::gtest_main nurbsub_warnings)
# Boundary vertices at degree 3 against OpenSubdiv's Far (osdCPU); skipped without it.
find_path(NURBSUB_ANALYSIS_OSD_INCLUDE_DIR NAMES opensubdiv/far/topologyRefiner.h)
find_library(NURBSUB_ANALYSIS_OSD_CPU_LIBRARY NAMES osdCPU)
if(NURBSUB_ANALYSIS_OSD_INCLUDE_DIR AND NURBSUB_ANALYSIS_OSD_CPU_LIBRARY)
  target_include_directories(analysis_tests SYSTEM PRIVATE ${NURBSUB_ANALYSIS_OSD_INCLUDE_DIR})
  target_link_libraries(analysis_tests PRIVATE ${NURBSUB_ANALYSIS_OSD_CPU_LIBRARY})
  target_compile_definitions(analysis_tests PRIVATE NURBSUB_ANALYSIS_HAVE_OSD=1)
else()
  message(STATUS "analysis: OpenSubdiv not found; the boundary vertex's degree-3 oracle is skipped")
  target_compile_definitions(analysis_tests PRIVATE NURBSUB_ANALYSIS_HAVE_OSD=0)
endif()
if(NURBSUB_SANITIZE)
  # The whole multiplier table is checked in the release build; the sanitized one samples it.
  target_compile_definitions(analysis_tests PRIVATE NURBSUB_SANITIZED_TESTS)
endif()
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME AnalysisCli
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis_cli.py)
set_tests_properties(AnalysisCli PROPERTIES ENVIRONMENT "NURBSUB_EXE=$<TARGET_FILE:nurbsub>" TIMEOUT 600)
