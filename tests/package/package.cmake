# The steps of tests/package, one per STEP (cmake -P): install, cmake, pkgconfig. Each fails
# with the output of the command that failed.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

if(STEP STREQUAL "install")
  # A fresh prefix each time, so nothing from an earlier install can hide a missing rule.
  file(REMOVE_RECURSE ${PREFIX} ${WORK})
  run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
  # What must be there, and what must not: public headers only, the generated version header,
  # the CMake package, nurbsub.pc, the CLI.
  foreach(f include/nurbsub/kernel/curve.hpp include/nurbsub/kernel/version.hpp
            include/nurbsub/formats/documents.hpp include/nurbsub/validate/validate_mesh.hpp
            lib/cmake/nurbsub/nurbsubConfig.cmake lib/cmake/nurbsub/nurbsubConfigVersion.cmake
            lib/cmake/nurbsub/nurbsubTargets.cmake lib/pkgconfig/nurbsub.pc bin/nurbsub)
    if(NOT EXISTS ${PREFIX}/${f})
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  file(GLOB_RECURSE internal ${PREFIX}/include/*mesh_text.hpp ${PREFIX}/include/*plain_checks.hpp
       ${PREFIX}/include/*.in)
  if(internal)
    message(FATAL_ERROR "internal headers or templates installed: ${internal}")
  endif()
  # The installed CLI reports the version of project(VERSION).
  run("nurbsub --version" ${PREFIX}/bin/nurbsub --version)
  if(NOT last_output MATCHES "^nurbsub ${VERSION}\n$")
    message(FATAL_ERROR "nurbsub --version printed '${last_output}', expected 'nurbsub ${VERSION}'")
  endif()
elseif(STEP STREQUAL "cmake")
  set(b ${WORK}/cmake)
  file(REMOVE_RECURSE ${b})
  run("configuring the example" ${CMAKE_COMMAND} -S ${EXAMPLE} -B ${b} -G ${GENERATOR}
      -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${PREFIX})
  run("building the example" ${CMAKE_COMMAND} --build ${b})
  run("running the example" ${b}/subdivide-curve ${b}/fine.json)
  message("${last_output}")
  if(NOT last_output MATCHES "nurbsub ${VERSION}: 7 -> 19 control points")
    message(FATAL_ERROR "unexpected output: ${last_output}")
  endif()
  # The JSON it wrote is read back by the installed CLI.
  run("nurbsub info" ${PREFIX}/bin/nurbsub info ${b}/fine.json)
  if(NOT last_output MATCHES "curve, 19 points, 2D")
    message(FATAL_ERROR "nurbsub info: ${last_output}")
  endif()
elseif(STEP STREQUAL "pkgconfig")
  set(b ${WORK}/pkgconfig)
  file(REMOVE_RECURSE ${b})
  file(MAKE_DIRECTORY ${b})
  set(ENV{PKG_CONFIG_PATH} ${PREFIX}/lib/pkgconfig)
  run("pkg-config" ${PKG_CONFIG} --cflags --libs nurbsub)
  string(STRIP "${last_output}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run("pkg-config --modversion" ${PKG_CONFIG} --modversion nurbsub)
  if(NOT last_output STREQUAL "${VERSION}\n")
    message(FATAL_ERROR "pkg-config --modversion nurbsub: '${last_output}'")
  endif()
  run("compiling the example with pkg-config's flags"
      ${CXX} -std=c++20 -O1 ${EXAMPLE}/main.cpp -o ${b}/subdivide-curve ${flags})
  run("running the example" ${b}/subdivide-curve)
  message("${last_output}")
  if(NOT last_output MATCHES "7 -> 19 control points")
    message(FATAL_ERROR "unexpected output: ${last_output}")
  endif()
else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()
