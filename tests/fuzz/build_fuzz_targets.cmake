# Configures SOURCE_DIR in BINARY_DIR as the fuzz preset does (clang++-14, libFuzzer, ASan and
# UBSan) but unoptimised (-O0, no debug information: the check is that the code compiles and
# links, and -O0 compiles fastest), and builds TARGETS only (the fuzz targets and the libraries
# they link); run by the ctest test fuzz_targets_build. The tree is kept, so a second run
# rebuilds only what changed.
# Prints "fuzz targets not built: ..." (ctest's skip pattern) when the compiler is missing.
find_program(clang clang++-14)
if(NOT clang)
  message("fuzz targets not built: clang++-14 not found (Debian: apt-get install clang-14 libclang-rt-14-dev)")
  return()
endif()
execute_process(COMMAND ${clang} -print-file-name=libclang_rt.fuzzer-x86_64.a
                OUTPUT_VARIABLE runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${runtime}")
  message("fuzz targets not built: clang++-14 has no libFuzzer runtime (Debian: apt-get install libclang-rt-14-dev)")
  return()
endif()
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BINARY_DIR} -G Ninja
                        -DCMAKE_CXX_COMPILER=${clang} -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O0"
                        -DNURBSUB_FUZZ=ON -DNURBSUB_BUILD_TESTS=ON -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE
                        -DNURBSUB_BUILD_BENCH=OFF -DNURBSUB_BUILD_PYTHON=OFF ${launcher}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configuring the fuzz targets in ${BINARY_DIR} failed")
endif()
cmake_host_system_information(RESULT jobs QUERY NUMBER_OF_LOGICAL_CORES)
string(REPLACE ";" " " names "${TARGETS}")
message("building ${names} with clang++-14 and libFuzzer")
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY_DIR} --target ${TARGETS} --parallel ${jobs}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "building the fuzz targets with clang++-14 failed (the fuzz preset would too)")
endif()
