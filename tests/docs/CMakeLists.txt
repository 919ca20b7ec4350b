# The docs stand alone: no tracked file points outside the repository, and every relative link of
# the Markdown docs reaches a file that exists (pytest).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME docs_links
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES ENVIRONMENT "NURBSUB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
