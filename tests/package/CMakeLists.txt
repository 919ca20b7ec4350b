# The installed package, proven: install this build to a fresh prefix, then build and run
# examples/subdivide-curve against it through find_package(nurbsub) and, separately, through
# pkg-config (nurbsub.pc). Not in sanitizer or fuzz builds: their libraries need the sanitizer
# runtime, which the installed package does not ask for.
if(NURBSUB_SANITIZE OR NURBSUB_FUZZ)
  return()
endif()
find_program(NURBSUB_PKG_CONFIG pkg-config REQUIRED)
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(common -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${prefix} -DWORK=${work}
           -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/subdivide-curve
           -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
           -DPKG_CONFIG=${NURBSUB_PKG_CONFIG} -DVERSION=${PROJECT_VERSION})
add_test(NAME package_install
         COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=install -P ${CMAKE_CURRENT_SOURCE_DIR}/package.cmake)
add_test(NAME package_example_cmake
         COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=cmake -P ${CMAKE_CURRENT_SOURCE_DIR}/package.cmake)
add_test(NAME package_example_pkgconfig
         COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=pkgconfig -P ${CMAKE_CURRENT_SOURCE_DIR}/package.cmake)
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP nurbsub_installed)
set_tests_properties(package_example_cmake package_example_pkgconfig PROPERTIES
                     FIXTURES_REQUIRED nurbsub_installed TIMEOUT 300)
