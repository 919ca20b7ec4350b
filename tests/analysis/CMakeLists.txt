# The analysis layer: subdivision matrices, spectra, stencils, characteristic maps and the
# tuner against closed forms, published values and the quad path itself; the CLI's analyze and
# tune commands (pytest, with scipy reading the MatrixMarket export when it is installed).
add_executable(analysis_tests analysis_test.cpp tune_test.cpp)
target_link_libraries(analysis_tests PRIVATE nurbsub_analysis GTest::gtest_main nurbsub_warnings)
if(NURBSUB_SANITIZE)
  # The whole multiplier table is checked in the release build; the sanitized one samples it.
  target_compile_definitions(analysis_tests PRIVATE NURBSUB_SANITIZED_TESTS)
endif()
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME AnalysisCli
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis_cli.py)
set_tests_properties(AnalysisCli PROPERTIES ENVIRONMENT "NURBSUB_EXE=$<TARGET_FILE:nurbsub>" TIMEOUT 600)
