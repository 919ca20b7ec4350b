# Grid meshes: recovering a quad grid from connectivity, knot data as OpenMesh properties,
# building meshes from face lists, sampled limit surfaces. Depends on the surface layer and
# OpenMesh. No file formats here: they are the formats layer's.
nurbsub_layer(mesh
  SOURCES grid_mesh.cpp knot_properties.cpp sample.cpp mesh_build.cpp sharp_features.cpp
  PUBLIC_DEPS nurbsub_surface OpenMeshCore)
