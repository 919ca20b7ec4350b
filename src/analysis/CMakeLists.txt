# Research tools at extraordinary points (docs/spec/quad-meshes.md §3, docs/analysis.md): the
# subdivision matrix of an EV (or extraordinary-face) neighbourhood read off the quad path, its
# Fourier blocks and eigen-structure, limit stencils, the characteristic map, multiplier tuning.
# On the quad layer (and through it mesh, surface, kernel and Eigen); no file I/O: the text
# producers return strings that the caller writes.
nurbsub_layer(analysis
  SOURCES subdivision_matrix.cpp characteristic_map.cpp tune.cpp text.cpp
  PUBLIC_DEPS nurbsub_quad)
