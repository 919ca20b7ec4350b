#pragma once
// The sample meshes of data/, made here so that they can be regenerated and checked.
#include <string>

#include "nurbsub/surface/surface.hpp"

namespace nurbsub::samples {

// Open bicubic 8 x 7, non-uniform, with one zero-length u strip (a double knot): a ridge.
Surface crease_grid();
// Cubic, periodic around (12 points, u) and non-uniform along x (6 points, v).
Surface tube();
// 16 x 8 torus, cubic, uniform, periodic in u and v.
Surface torus();
// A 10 x 6 wavy grid of points, written without knot data.
Grid plain_grid();
// A full NURBS cylinder: u a rational quadratic circle (9 points, double interior knots,
// weights 1 and sqrt(2)/2), v cubic Bezier along z; open in both (first and last u columns
// coincide).
Surface nurbs_cylinder();

// Writes grid-crease.obj, tube.obj, torus.off, plain-grid.obj and nurbs-cylinder.obj.
void write_sample_meshes(const std::string& dir);

}  // namespace nurbsub::samples
