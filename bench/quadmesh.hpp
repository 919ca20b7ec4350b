#pragma once
// The quadmesh case (quadmesh.cpp): closed quad meshes with extraordinary vertices through the
// quad path against OpenMesh, CGAL and OpenSubdiv, and a grid through the quad path against the
// grid path.
#include <ostream>
#include <vector>

#include "bench.hpp"

namespace bench {

// A cube refined linearly `cube_levels` times (6 * 4^cube_levels quads), and a torus_n^2 torus.
void job_quadmesh(Runner& r, int cube_levels, Index torus_n, int threads);
// Its table and targets, if the case ran.
void report_quadmesh(std::ostream& o, const std::vector<Record>& rs);
// The creased case: the cube of `cube_levels` with one boundary loop and 1 % of its edges
// sharp, against OpenSubdiv with the same tags, and the closed cube per output point.
void job_creased(Runner& r, int cube_levels);
void report_creased(std::ostream& o, const std::vector<Record>& rs);

}  // namespace bench
