# tests/python's python_pip_install: pip install SOURCE into a fresh TARGET folder, then pytest
# on TESTS with only TARGET on the path (not the build tree's module).
file(REMOVE_RECURSE ${TARGET})
execute_process(COMMAND ${PYTHON} -m pip install --no-build-isolation --no-deps --no-index
                        --disable-pip-version-check --target ${TARGET} ${SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pip install failed (${rc}):\n${out}\n${err}")
endif()
message("${out}")
if(NOT EXISTS ${TARGET}/nurbsub/__init__.py OR NOT EXISTS ${TARGET}/nurbsub/_core.pyi)
  message(FATAL_ERROR "pip install did not install the package files into ${TARGET}/nurbsub")
endif()
set(ENV{PYTHONPATH} ${TARGET})
execute_process(COMMAND ${PYTHON} -c "import nurbsub, sys; assert nurbsub.__file__.startswith(sys.argv[1]), nurbsub.__file__" ${TARGET}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module is not the one imported")
endif()
execute_process(COMMAND ${PYTHON} -m pytest -q -p no:cacheprovider ${TESTS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the tests failed on the pip-installed module")
endif()
