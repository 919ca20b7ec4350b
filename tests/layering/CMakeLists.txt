# The layering of docs/architecture.md's table, checked against what every source of src/, apps/,
# python/, bench/ and tests/ includes and against the links CMake records for the layers.
get_property(layers GLOBAL PROPERTY NURBSUB_LAYERS)
string(REPLACE ";" "\n" layers_text "${layers}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layers.txt "${layers_text}\n")
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layering
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/layers.txt)
add_test(NAME layering_selftest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)
