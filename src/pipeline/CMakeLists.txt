# The subdivision job from document to document: the resource check before anything is
# allocated, the levels (the mesh path for meshes), validation against what the input's topology
# promises. The CLI, the benchmark and library callers share it.
nurbsub_layer(pipeline
  SOURCES job.cpp
  PUBLIC_DEPS nurbsub_formats nurbsub_validate)
