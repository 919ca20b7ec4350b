# The command-line tool: argument parsing (CLI11) over the library layers.
add_executable(nurbsub main.cpp commands.cpp analysis_commands.cpp messages.cpp)
target_link_libraries(nurbsub PRIVATE nurbsub_pipeline nurbsub_analysis CLI11::CLI11 nurbsub_warnings)
