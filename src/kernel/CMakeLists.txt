# The kernel: knots, stages, level plans, stencils, curves. Depends on nothing heavier than Eigen.
add_library(nurbsub_kernel knots.cpp level.cpp stencil.cpp stencil_kernels.cpp curve.cpp evaluate.cpp
                           memory.cpp)
target_include_directories(nurbsub_kernel PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(nurbsub_kernel PUBLIC Eigen3::Eigen PRIVATE nurbsub_warnings)
# No contraction into fused multiply-adds in the inner loops, whatever -march says: the vector
# and scalar paths must give the same bits.
set_source_files_properties(stencil_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
