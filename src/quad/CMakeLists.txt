# Arbitrary closed quad (and, for the first level, polygon) meshes with extraordinary vertices:
# flat topology, strips and knot data from OpenMesh properties, per-face refine-and-smooth
# stages, pluggable rules at extraordinary vertices. Depends on the mesh layer (and through it
# on surface and kernel; only one nurbsub dependency is named because nurbsub_layer() records a
# list of several as separate entries of NURBSUB_LAYERS).
nurbsub_layer(quad
  SOURCES topology.cpp quad_mesh.cpp ev_rules.cpp quad_level.cpp charted_level.cpp regular_tiles.cpp
    crease_rules.cpp walls.cpp
  PUBLIC_DEPS nurbsub_mesh)
