# Fuzz targets. With NURBSUB_FUZZ (clang) they are libFuzzer executables; otherwise each target
# is linked with a replay driver and ctest runs it over its seed corpus and regression inputs.
# A target is one line below: nurbsub_fuzz_target(NAME LIBRARIES...) builds fuzz_NAME.cpp into
# fuzz_NAME, with seeds in corpus/NAME and inputs that once failed in regressions/NAME.
set(nurbsub_fuzz_targets "")
function(nurbsub_fuzz_target t)
  if(NURBSUB_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${t}
             COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${ARGN})
  target_link_libraries(fuzz_${t} PRIVATE nurbsub_test_support)  # internal text readers
  set(nurbsub_fuzz_targets ${nurbsub_fuzz_targets} fuzz_${t} PARENT_SCOPE)
endfunction()

nurbsub_fuzz_target(kernel nurbsub_kernel)
nurbsub_fuzz_target(json_model nurbsub_formats)
nurbsub_fuzz_target(charted_level nurbsub_quad)
nurbsub_fuzz_target(obj_freeform nurbsub_formats)
nurbsub_fuzz_target(obj_mesh nurbsub_formats)
nurbsub_fuzz_target(off_mesh nurbsub_formats)
nurbsub_fuzz_target(om_mesh nurbsub_formats)
nurbsub_fuzz_target(ply_mesh nurbsub_formats)
nurbsub_fuzz_target(python_entry nurbsub_resources)
if(NURBSUB_WITH_OCCT)
  nurbsub_fuzz_target(step nurbsub_formats)  # STEP needs OCCT
endif()

# The fuzz targets as libFuzzer builds them (clang-14, ASan, UBSan), so that they keep compiling:
# a second build tree, fuzz-check/, with the fuzz targets and the libraries they link only
# (docs/robustness.md). Skipped when clang-14 or its libFuzzer runtime is missing. Registered in
# the plain build only: the sanitizer build would build the same thing again.
if(NOT NURBSUB_FUZZ AND NOT NURBSUB_SANITIZE)
  add_test(NAME fuzz_targets_build
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DBINARY_DIR=${PROJECT_BINARY_DIR}/fuzz-check
                   "-DTARGETS=${nurbsub_fuzz_targets}"
                   -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build_fuzz_targets.cmake)
  set_tests_properties(fuzz_targets_build PROPERTIES
                       SKIP_REGULAR_EXPRESSION "fuzz targets not built:" TIMEOUT 1500)
endif()
