add_executable(kernel_tests oracle_test.cpp periodic_test.cpp masks_test.cpp stages_test.cpp accuracy_test.cpp
                            point_types_test.cpp memory_test.cpp)
target_link_libraries(kernel_tests PRIVATE nurbsub_surface nurbsub_oracle OpenMeshCore
                      GTest::gtest_main)
gtest_discover_tests(kernel_tests DISCOVERY_TIMEOUT 60)
