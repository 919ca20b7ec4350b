# Grid meshes: recovering a quad grid from connectivity, knot data as OpenMesh properties,
# mesh files (OBJ, OFF, OM, PLY) and sampled limit surfaces. Depends on the surface layer and
# OpenMesh (not on io: the mesh formats carry their own knot data).
add_library(nurbsub_mesh grid_mesh.cpp knot_properties.cpp sample.cpp mesh_text.cpp mesh_build.cpp
                         mesh_ply.cpp mesh_om.cpp mesh_writers.cpp mesh_files.cpp)
target_link_libraries(nurbsub_mesh
  PUBLIC nurbsub_surface OpenMeshCore
  PRIVATE nlohmann_json::nlohmann_json nurbsub_warnings)
