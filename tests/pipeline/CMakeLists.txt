# Tests of the pipeline layer: the job's choice of path, its resource estimate and its checks, as
# a C++ caller sees them.
add_executable(pipeline_tests job_test.cpp)
target_link_libraries(pipeline_tests PRIVATE nurbsub_pipeline GTest::gtest_main nurbsub_warnings)
target_compile_definitions(pipeline_tests PRIVATE NURBSUB_DATA_DIR="${NURBSUB_DATA_DIR}")
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60)
