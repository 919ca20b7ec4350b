#pragma once
// The exact limit surface sampled on a parameter grid (de Boor along v, then along u), and grids
// of points as plain quad meshes a viewer can open.
#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

// su x sv samples over the parameter domain: open directions from the first to the last
// parameter inclusive (at least 2 samples), periodic ones over one period without repeating
// its start (at least 1). Rational surfaces are evaluated in homogeneous form and divided
// through. Sample (k, l) is stored at point(k, l) with the surface's dimension.
Grid sample_surface(const Surface& s, Index su, Index sv);

// A quad mesh on the grid's points: vertex i * nv + j is point (i, j) (missing coordinates are
// zero), faces (i,j), (i+1,j), (i+1,j+1), (i,j+1), wrapping around in periodic directions.
// Throws InputError for more than 3 coordinates, fewer than 2 points in an open direction or
// fewer than 3 in a periodic one.
Mesh grid_to_plain_mesh(const Grid& g, bool periodic_u, bool periodic_v);

}  // namespace nurbsub
