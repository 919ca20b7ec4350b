#pragma once
// Matching a Catmull-Clark result on the n x n torus to our grid by topology: the peers keep
// the original vertices (index i * n + j, moved to their vertex points) and add edge and face
// points; an edge point is identified by the two original vertices it joins, a face point by
// the four corners its edge points join.
#include <array>
#include <string>
#include <vector>

#include "bench.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace bench {

struct CcMesh {
  std::vector<std::array<double, 3>> pos;
  std::vector<int> nbr_start{0};  // CSR neighbours
  std::vector<int> nbr;
};

// An OpenMesh mesh's positions and neighbours (vertex order kept).
CcMesh cc_mesh_of(const nurbsub::Mesh& m);

// Their positions in our 2n x 2n grid order (3 doubles per point); "" or why not.
std::string place_cc(Index n, const CcMesh& m, std::vector<double>& theirs);

// Compares; returns the check text and sets `ok`.
std::string match_cc(Index n, const nurbsub::Grid& ours, const CcMesh& m, bool& ok);

}  // namespace bench
