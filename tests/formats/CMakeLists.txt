# Tests of the formats layer: JSON and OBJ free-form round trips and errors, atomic files, SVG,
# samples, and the mesh formats (OBJ, OFF, PLY, .om) with their parsers' errors.
add_executable(formats_tests json_model_test.cpp obj_freeform_test.cpp atomic_file_test.cpp svg_test.cpp
                             samples_test.cpp mesh_files_test.cpp mesh_om_test.cpp parser_errors_test.cpp
                             text_read_test.cpp quad_knots_test.cpp sharp_features_test.cpp)
# Some tests reach the layer's internal text reader (formats/mesh_text.hpp).
target_link_libraries(formats_tests PRIVATE nurbsub_test_support)
target_link_libraries(formats_tests PRIVATE nurbsub_formats nurbsub_sample_meshes OpenMeshCore
                      nlohmann_json::nlohmann_json GTest::gtest_main nurbsub_warnings)
target_compile_definitions(formats_tests PRIVATE NURBSUB_DATA_DIR="${NURBSUB_DATA_DIR}"
                           NURBSUB_LEGACY_DIR="${CMAKE_CURRENT_SOURCE_DIR}/legacy")
gtest_discover_tests(formats_tests DISCOVERY_TIMEOUT 60)

# STEP and IGES, with OCCT's own readers as the oracle (so the test links OCCT itself).
if(NURBSUB_WITH_OCCT)
  add_executable(cad_tests cad_test.cpp)
  target_include_directories(cad_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(cad_tests PRIVATE nurbsub_formats GTest::gtest_main nurbsub_warnings
                        TKSTEP TKSTEPBase TKIGES TKXSBase TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
  target_compile_definitions(cad_tests PRIVATE NURBSUB_DATA_DIR="${NURBSUB_DATA_DIR}")
  # GCC 12 misreads OCCT's 1-based NCollection_Array2 indexing once inlined (a false positive).
  target_compile_options(cad_tests PRIVATE -Wno-array-bounds)
  gtest_discover_tests(cad_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "cad.")
endif()
