# The Python module's tests (pytest), run on the module in the build tree
# (${PROJECT_BINARY_DIR}/python/nurbsub) with the interpreter it was built for. The CLI is the
# oracle for the file formats and the error messages; geomdl for evaluation; exact knot insertion
# in fractions, written in the tests, for subdivision.
if(NOT NURBSUB_BUILD_PYTHON OR NOT TARGET nurbsub_python)
  return()
endif()
add_test(NAME python
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;NURBSUB_CLI=$<TARGET_FILE:nurbsub>;NURBSUB_DATA_DIR=${NURBSUB_DATA_DIR};PYTHONDONTWRITEBYTECODE=1")

# `pip install .` proven the way a user runs it (without build isolation or downloads: the
# backend comes from .ci/install-deps), into a fresh folder; then the same tests on the
# installed module. Builds the libraries again in scikit-build-core's own tree: about two
# minutes on two cores.
add_test(NAME python_pip_install
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python_EXECUTABLE} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DTARGET=${CMAKE_CURRENT_BINARY_DIR}/pip-target -DTESTS=${CMAKE_CURRENT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.cmake)
set_tests_properties(python_pip_install PROPERTIES
  TIMEOUT 900
  ENVIRONMENT "NURBSUB_CLI=$<TARGET_FILE:nurbsub>;NURBSUB_DATA_DIR=${NURBSUB_DATA_DIR};PYTHONDONTWRITEBYTECODE=1")
