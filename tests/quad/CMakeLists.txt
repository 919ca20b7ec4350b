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

# Boundaries, creases and corners at degree 3 against OpenSubdiv's Far: its regression shapes
# (regression/shapes/catmark_*.h of OpenSubdiv 3.5.0, Apache-2.0, not vendored: .ci/install-deps
# extracts them from Debian's source tarball into the cache directory below) and random sharp
# features on closed meshes. Without the shapes the test fails saying to run .ci/install-deps.
if(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
  set(_nurbsub_cache "$ENV{XDG_CACHE_HOME}")
else()
  set(_nurbsub_cache "$ENV{HOME}/.cache")
endif()
set(NURBSUB_OSD_SHAPES_DIR "${_nurbsub_cache}/nurbsub/opensubdiv-3.5.0/shapes" CACHE PATH
    "OpenSubdiv 3.5.0's regression/shapes (extracted by .ci/install-deps)")
if(NOT IS_DIRECTORY "${NURBSUB_OSD_SHAPES_DIR}")
  message(WARNING "OpenSubdiv's regression shapes not found at ${NURBSUB_OSD_SHAPES_DIR}: run "
                  ".ci/install-deps; quad_osd_tests will fail until then")
endif()
if(NURBSUB_QUAD_OSD_INCLUDE_DIR AND NURBSUB_QUAD_OSD_CPU_LIBRARY)
  add_executable(quad_osd_tests osd_shapes_test.cpp osd_random_test.cpp)
  target_link_libraries(quad_osd_tests PRIVATE nurbsub_quad GTest::gtest_main nurbsub_warnings)
  target_compile_definitions(quad_osd_tests PRIVATE NURBSUB_OSD_SHAPES_DIR="${NURBSUB_OSD_SHAPES_DIR}")
  target_include_directories(quad_osd_tests SYSTEM PRIVATE ${NURBSUB_QUAD_OSD_INCLUDE_DIR})
  target_link_libraries(quad_osd_tests PRIVATE ${NURBSUB_QUAD_OSD_CPU_LIBRARY})
  gtest_discover_tests(quad_osd_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
else()
  # The oracle is the point of the test: without OpenSubdiv it fails rather than skips.
  message(WARNING "OpenSubdiv (libosd-dev) not found: quad_osd_tests fails until .ci/install-deps is run")
  add_test(NAME OsdShapes.OpenSubdivMissing COMMAND ${CMAKE_COMMAND} -E false)
endif()

# The walls (boundaries under edge-only and edge-and-corner, sharp edges) against independent
# oracles: exact knot insertion in rationals (tests/oracle) on boundary loops, reflected-ghost
# tensor products on grids, and the rows of the walled levels.
add_executable(quad_walls_tests walls_oracle_test.cpp)
target_link_libraries(quad_walls_tests PRIVATE nurbsub_quad nurbsub_surface nurbsub_oracle
                      nurbsub_test_support GTest::gtest_main nurbsub_warnings)
gtest_discover_tests(quad_walls_tests DISCOVERY_TIMEOUT 60)
