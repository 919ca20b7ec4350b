# Mesh layer tests. The sample meshes in data/ are made by make_sample_meshes (not a test:
# run it with the data directory as argument to regenerate them).
add_library(nurbsub_sample_meshes STATIC sample_meshes.cpp)
target_link_libraries(nurbsub_sample_meshes PUBLIC nurbsub_formats PRIVATE nurbsub_warnings)

add_executable(make_sample_meshes make_sample_meshes.cpp)
target_link_libraries(make_sample_meshes PRIVATE nurbsub_sample_meshes nurbsub_warnings)

add_executable(mesh_tests grid_recovery_test.cpp knot_properties_test.cpp mesh_build_test.cpp
                          sample_test.cpp sample_data_test.cpp)
# mesh_build_test reads face lists with the formats layer's internal text reader.
target_link_libraries(mesh_tests PRIVATE nurbsub_test_support)
target_link_libraries(mesh_tests PRIVATE nurbsub_mesh nurbsub_sample_meshes OpenMeshCore
                      nlohmann_json::nlohmann_json GTest::gtest_main nurbsub_warnings)
target_compile_definitions(mesh_tests PRIVATE NURBSUB_DATA_DIR="${NURBSUB_DATA_DIR}")
gtest_discover_tests(mesh_tests DISCOVERY_TIMEOUT 60)
