# Tests of the validate layer. Meshes are built programmatically (no assets).
add_executable(validate_tests validate_tests.cpp)
target_link_libraries(validate_tests PRIVATE nurbsub_test_support)  # plain_checks.hpp (internal)
target_link_libraries(validate_tests PRIVATE nurbsub_validate GTest::gtest_main nurbsub_warnings)
gtest_discover_tests(validate_tests)

# The plain scan against CGAL as the oracle (this test includes CGAL itself).
if(NOT TARGET CGAL::CGAL)
  find_package(CGAL REQUIRED)
endif()
add_executable(validate_scan_oracle_tests scan_oracle_tests.cpp)
target_link_libraries(validate_scan_oracle_tests PRIVATE nurbsub_test_support)
target_link_libraries(validate_scan_oracle_tests PRIVATE nurbsub_validate CGAL::CGAL GTest::gtest_main nurbsub_warnings)
gtest_discover_tests(validate_scan_oracle_tests)
