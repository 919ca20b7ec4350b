# docs/figures/make-figures.py regenerates every picture of the docs at small sizes in a
# temporary folder; the test checks that each is a well-formed image (pytest).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME figures
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(figures PROPERTIES ENVIRONMENT "NURBSUB_EXE=$<TARGET_FILE:nurbsub>" TIMEOUT 300)
