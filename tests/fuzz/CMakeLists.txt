# Fuzz targets. With NURBSUB_FUZZ (clang) they are libFuzzer executables; otherwise each target
# is linked with a replay driver and ctest runs it over its seed corpus and regression inputs.
set(fuzz_kernel_libs nurbsub_kernel)
set(fuzz_json_model_libs nurbsub_formats)
set(fuzz_charted_level_libs nurbsub_quad)
set(fuzz_obj_freeform_libs nurbsub_formats)
set(fuzz_obj_mesh_libs nurbsub_formats)
set(fuzz_off_mesh_libs nurbsub_formats)
set(fuzz_om_mesh_libs nurbsub_formats)
set(fuzz_ply_mesh_libs nurbsub_formats)
set(fuzz_step_libs nurbsub_formats)
set(fuzz_python_entry_libs nurbsub_resources)
set(fuzz_targets kernel json_model charted_level obj_freeform obj_mesh off_mesh om_mesh ply_mesh
    python_entry)
if(NURBSUB_WITH_OCCT)
  list(APPEND fuzz_targets step)  # STEP needs OCCT
endif()
foreach(t ${fuzz_targets})
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp")
    continue()
  endif()
  if(NURBSUB_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${t}
             COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${fuzz_${t}_libs})
  target_link_libraries(fuzz_${t} PRIVATE nurbsub_test_support)  # internal text readers
endforeach()
