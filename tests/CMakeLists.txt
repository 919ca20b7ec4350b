# Tests mirror the layers. Each folder builds its own GoogleTest executables and registers them
# with ctest. Assets are found through NURBSUB_DATA_DIR, fixed at compile time.
set(NURBSUB_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
foreach(dir oracle kernel surface mesh formats validate quad analysis pipeline peers cli figures fuzz layering docs package python)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
