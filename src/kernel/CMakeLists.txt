# The kernel: knots, stages, level plans, stencils, curves. Depends on nothing heavier than Eigen.
nurbsub_layer(kernel
  SOURCES knots.cpp level.cpp stencil.cpp stencil_kernels.cpp curve.cpp evaluate.cpp memory.cpp
  PUBLIC_DEPS Eigen3::Eigen)
# No contraction into fused multiply-adds in the inner loops, whatever -march says: the vector
# and scalar paths must give the same bits.
set_source_files_properties(stencil_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
