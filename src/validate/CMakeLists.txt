# The validate layer: validity checks for output meshes, using CGAL's BGL adaptors for OpenMesh.
# All CGAL headers are confined to validate_mesh.cpp; the public header needs only OpenMesh.
#
# CGAL Polygon_mesh_processing (self-intersections, non-manifold vertices), with Surface_mesh and
# Box_intersection_d that it needs here, is GPL-3.0-or-later or commercial. With NURBSUB_WITH_PMP=OFF only the LGPL BGL helpers are used: the manifold check
# falls back to a plain implementation and the self-intersection check reports "not available".
option(NURBSUB_WITH_PMP "Use CGAL Polygon_mesh_processing (GPL) in the validate layer" ON)

nurbsub_layer(validate
  SOURCES validate_mesh.cpp plain_checks.cpp report.cpp
  PUBLIC_DEPS nurbsub_mesh
  PRIVATE_DEPS CGAL::CGAL)
if(NURBSUB_WITH_PMP)
  target_compile_definitions(nurbsub_validate PRIVATE NURBSUB_WITH_PMP=1)
else()
  target_compile_definitions(nurbsub_validate PRIVATE NURBSUB_WITH_PMP=0)
endif()
