# The subdivision job from document to document: the resource check before anything is
# allocated, the levels (the grid path for grid meshes, the quad-mesh path for the others),
# validation against what the input's topology promises. The CLI, the benchmark and library
# callers share it.
nurbsub_layer(pipeline
  SOURCES job.cpp
  PUBLIC_DEPS nurbsub_resources nurbsub_formats nurbsub_validate nurbsub_quad)
