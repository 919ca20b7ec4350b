# Tensor-product surfaces on structured grids. Depends on the kernel only (and, for the optional
# threads of apply_tensor, on the platform's thread library).
find_package(Threads REQUIRED)
nurbsub_layer(surface
  SOURCES surface.cpp tensor.cpp
  PUBLIC_DEPS nurbsub_kernel
  PRIVATE_DEPS Threads::Threads)
