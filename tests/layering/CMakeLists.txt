# The layering as CMake links it, checked against what the sources include: a layer may include
# the public headers of the layers it links (directly or through them) and its own internal
# headers, nothing else.
get_property(layers GLOBAL PROPERTY NURBSUB_LAYERS)
string(REPLACE ";" "\n" layers_text "${layers}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layers.txt "${layers_text}\n")
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layering
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py
                 ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/layers.txt)
add_test(NAME layering_selftest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)
