# The command-line tool: argument parsing (CLI11) over the library layers.
add_executable(nurbsub main.cpp commands.cpp)
target_link_libraries(nurbsub PRIVATE nurbsub_pipeline CLI11::CLI11 nurbsub_warnings)
