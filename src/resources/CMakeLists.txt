# What a subdivision job will need and the path a mesh takes, from the input alone: the
# pipeline's resource check, a layer of its own without validation (no CGAL), so that the
# Python module runs the same check as the CLI.
nurbsub_layer(resources
  SOURCES resources.cpp
  PUBLIC_DEPS nurbsub_formats nurbsub_quad)
