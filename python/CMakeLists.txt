# The Python module: nurbsub._core (pybind11) inside the pure-Python package nurbsub/, which
# re-exports it (and will hold submodules such as nurbsub.analysis). In the build tree the
# package is assembled in ${PROJECT_BINARY_DIR}/python/nurbsub, where tests/python imports it.
# The module links only the layers it binds (no validate: no CGAL Polygon_mesh_processing, so
# the module is not under the GPL).
pybind11_add_module(nurbsub_python MODULE
  src/module.cpp src/arrays.cpp src/curve.cpp src/surface.cpp src/mesh.cpp src/mesh_files.cpp src/documents.cpp)
set(NURBSUB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/nurbsub)
set_target_properties(nurbsub_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${NURBSUB_PYTHON_PACKAGE_DIR})
target_link_libraries(nurbsub_python PRIVATE nurbsub_resources nurbsub_formats nurbsub_mesh nurbsub_quad nurbsub_warnings)
target_compile_definitions(nurbsub_python PRIVATE NURBSUB_PYTHON_VERSION="${PROJECT_VERSION}")

set(package_files __init__.py _core.pyi py.typed)
foreach(f ${package_files})
  configure_file(nurbsub/${f} ${NURBSUB_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Under scikit-build-core (pip install .) into the wheel's nurbsub/; otherwise into the
# prefix's site-packages. Component `python`: pyproject.toml installs only that.
if(SKBUILD)
  set(NURBSUB_PYTHON_INSTALL_DIR nurbsub)
else()
  set(NURBSUB_PYTHON_INSTALL_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/nurbsub)
endif()
install(TARGETS nurbsub_python LIBRARY DESTINATION ${NURBSUB_PYTHON_INSTALL_DIR} COMPONENT python)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/nurbsub/)
install(FILES ${package_files} DESTINATION ${NURBSUB_PYTHON_INSTALL_DIR} COMPONENT python)
