# nurbsub-bench: our kernel against the peers (OCCT, OpenSubdiv, OpenMesh, CGAL) in one run.
# Built with everything else, run on demand (the full run and its table: docs/performance.md);
# ctest runs its smoke size (--quick) so that it cannot rot.

# OCCT 7.6 (Debian's libocct-*-dev): its CMake package lives in .../cmake/opencascade.
find_package(OpenCASCADE REQUIRED CONFIG
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/opencascade)
# OpenSubdiv 3.5 (Debian's libosd-dev): its CMake config names static libraries Debian does not
# ship, so find the shared CPU library directly.
find_path(NURBSUB_OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(NURBSUB_OSD_LIBRARY NAMES osdCPU REQUIRED)

add_executable(nurbsub-bench main.cpp runner.cpp data.cpp kernel.cpp cc_match.cpp peer_occt.cpp
                             peer_opensubdiv.cpp peer_openmesh.cpp peer_cgal.cpp cli.cpp
                             quadmesh.cpp)
target_include_directories(nurbsub-bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR} ${NURBSUB_OSD_INCLUDE_DIR})
# validate/plain_checks.hpp (internal): the CGAL validation path, timed beside validate_mesh.
target_link_libraries(nurbsub-bench PRIVATE nurbsub_test_support)
target_link_libraries(nurbsub-bench PRIVATE
  nurbsub_surface nurbsub_formats nurbsub_quad nurbsub_validate OpenMeshCore OpenMeshTools CGAL::CGAL
  TKG3d TKGeomBase TKMath TKernel ${NURBSUB_OSD_LIBRARY} nurbsub_warnings)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _nurbsub_bench_cfg)
target_compile_definitions(nurbsub-bench PRIVATE
  "NURBSUB_BENCH_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_nurbsub_bench_cfg}} (${CMAKE_BUILD_TYPE})\"")
if(TARGET nurbsub)
  # The end-to-end case runs the CLI built alongside.
  add_dependencies(nurbsub-bench nurbsub)
  target_compile_definitions(nurbsub-bench PRIVATE "NURBSUB_BENCH_CLI=\"$<TARGET_FILE:nurbsub>\"")
endif()

if(BUILD_TESTING OR NURBSUB_BUILD_TESTS)
  add_test(NAME bench_quick COMMAND nurbsub-bench --quick)
  set_tests_properties(bench_quick PROPERTIES TIMEOUT 300)
endif()
