# The library's layers, each a folder and a target, dependencies one way only:
#
#   kernel (Eigen) <- surface <- mesh (OpenMesh) <- quad (any quad mesh, extraordinary vertices)
#                                             \  <- validate (CGAL)
#   quad <- formats (nlohmann-json; the knot data of grids and of quad meshes in every format)
#   quad <- analysis (subdivision matrices, spectra, tuning at extraordinary vertices)
#   formats, validate <- pipeline (one subdivision job, document to document)
#
# Each layer keeps its public headers in <layer>/include/nurbsub/<layer>/ and exposes only that
# folder; internal headers sit beside the sources. A layer can therefore include the public
# headers of the layers it links and nothing else (tests/layering checks the sources too).

# nurbsub_layer(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...]) defines nurbsub_NAME and
# its alias nurbsub::NAME, and installs it: the library into the `nurbsubTargets` export set
# (imported as nurbsub::NAME through find_package(nurbsub)), its public headers
# include/nurbsub/NAME/*.hpp under <prefix>/include/nurbsub/NAME. Templates beside the public
# headers, include/nurbsub/NAME/X.in, are configured into the build tree as nurbsub/NAME/X (with
# @PROJECT_VERSION@ and the like) and installed with them. Internal headers (beside the sources)
# are neither exposed nor installed.
function(nurbsub_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(nurbsub_${name} ${L_SOURCES})
  add_library(nurbsub::${name} ALIAS nurbsub_${name})
  set_target_properties(nurbsub_${name} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  # The Python module links the layers' static libraries into a shared object.
  if(NURBSUB_BUILD_PYTHON)
    set_target_properties(nurbsub_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/include)
  file(GLOB templates RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include
       ${CMAKE_CURRENT_SOURCE_DIR}/include/nurbsub/${name}/*.in)
  foreach(t ${templates})
    string(REGEX REPLACE "\\.in$" "" out "${t}")
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/include/${t} ${generated}/${out} @ONLY)
  endforeach()
  target_include_directories(nurbsub_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(templates)
    target_include_directories(nurbsub_${name} PUBLIC $<BUILD_INTERFACE:${generated}>)
  endif()
  target_link_libraries(nurbsub_${name} PUBLIC ${L_PUBLIC_DEPS} PRIVATE ${L_PRIVATE_DEPS})
  # The warning flags are the project's own, taken from nurbsub_warnings as options rather than
  # linked: a link, even a private one, would be part of a static library's exported interface.
  target_compile_options(nurbsub_${name} PRIVATE
                         $<TARGET_PROPERTY:nurbsub_warnings,INTERFACE_COMPILE_OPTIONS>)
  install(TARGETS nurbsub_${name} EXPORT nurbsubTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
  if(templates)
    install(DIRECTORY ${generated}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  # Recorded for tests/layering, which checks every source's includes against these links.
  set(layer_deps "")
  foreach(dep ${L_PUBLIC_DEPS} ${L_PRIVATE_DEPS})
    if(dep MATCHES "^nurbsub_(.*)$")
      list(APPEND layer_deps ${CMAKE_MATCH_1})
    endif()
  endforeach()
  list(JOIN layer_deps "," layer_deps)
  set_property(GLOBAL APPEND PROPERTY NURBSUB_LAYERS "${name}:${layer_deps}")
endfunction()

add_subdirectory(kernel)
add_subdirectory(surface)
add_subdirectory(mesh)
add_subdirectory(quad)
add_subdirectory(formats)
add_subdirectory(validate)
add_subdirectory(analysis)
add_subdirectory(resources)
add_subdirectory(pipeline)

# The one way for the tests and the benchmark to reach the layers' internal headers, included as
# "LAYER/NAME.hpp" (tests/layering refuses them elsewhere). Neither installed nor exported.
add_library(nurbsub_test_support INTERFACE)
target_include_directories(nurbsub_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
