# The library's layers, each a folder and a target, dependencies one way only:
#
#   kernel (Eigen) <- surface <- mesh (OpenMesh) <- formats (nlohmann-json)
#                                             \  <- validate (CGAL)
#
# Each layer keeps its public headers in <layer>/include/nurbsub/<layer>/ and exposes only that
# folder; internal headers sit beside the sources. A layer can therefore include the public
# headers of the layers it links and nothing else (tests/layering checks the sources too).

# nurbsub_layer(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...]) defines nurbsub_NAME and
# its alias nurbsub::NAME.
function(nurbsub_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(nurbsub_${name} ${L_SOURCES})
  add_library(nurbsub::${name} ALIAS nurbsub_${name})
  set_target_properties(nurbsub_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(nurbsub_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(nurbsub_${name} PUBLIC ${L_PUBLIC_DEPS} PRIVATE ${L_PRIVATE_DEPS} nurbsub_warnings)
  # Recorded for tests/layering, which checks every source's includes against these links.
  set(layer_deps "")
  foreach(dep ${L_PUBLIC_DEPS} ${L_PRIVATE_DEPS})
    if(dep MATCHES "^nurbsub_(.*)$")
      list(APPEND layer_deps ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY NURBSUB_LAYERS "${name}:${layer_deps}")
endfunction()

add_subdirectory(kernel)
add_subdirectory(surface)
add_subdirectory(mesh)
add_subdirectory(formats)
add_subdirectory(validate)
add_subdirectory(quad)
