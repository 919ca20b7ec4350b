# The quad layer: regular meshes against the exact oracle and the grid path, rules and
# refusals, and whole meshes with extraordinary vertices against OpenSubdiv and CGAL.
add_executable(quad_tests quad_regular_test.cpp quad_rules_test.cpp custom_rule_test.cpp
                          even_degree_test.cpp exact_rules_test.cpp level_output_test.cpp
                          boundary_test.cpp tiles_review_test.cpp)
target_link_libraries(quad_tests PRIVATE nurbsub_quad nurbsub_surface nurbsub_oracle
                      GTest::gtest_main nurbsub_warnings)
# exact_rules_test builds the internal per-face rules (quad/point_rules.hpp) in rationals.
target_link_libraries(quad_tests PRIVATE nurbsub_test_support)
gtest_discover_tests(quad_tests DISCOVERY_TIMEOUT 60)

find_path(NURBSUB_QUAD_OSD_INCLUDE_DIR NAMES opensubdiv/far/topologyRefiner.h)
find_library(NURBSUB_QUAD_OSD_CPU_LIBRARY NAMES osdCPU)
add_executable(quad_peer_tests quad_peer_test.cpp)
target_link_libraries(quad_peer_tests PRIVATE nurbsub_quad CGAL::CGAL GTest::gtest_main
                      nurbsub_warnings)
if(NURBSUB_QUAD_OSD_INCLUDE_DIR AND NURBSUB_QUAD_OSD_CPU_LIBRARY)
  target_include_directories(quad_peer_tests SYSTEM PRIVATE ${NURBSUB_QUAD_OSD_INCLUDE_DIR})
  target_link_libraries(quad_peer_tests PRIVATE ${NURBSUB_QUAD_OSD_CPU_LIBRARY})
  target_compile_definitions(quad_peer_tests PRIVATE NURBSUB_QUAD_HAVE_OSD=1)
else()
  message(STATUS "quad peers: OpenSubdiv not found; its cases are skipped")
  target_compile_definitions(quad_peer_tests PRIVATE NURBSUB_QUAD_HAVE_OSD=0)
endif()
gtest_discover_tests(quad_peer_tests DISCOVERY_TIMEOUT 60)
