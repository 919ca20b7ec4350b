#pragma once
// The characteristic map of a subdivision matrix: the planar control net given by the real and
// imaginary parts of block 1's eigenvector of lambda, and its checks. What is checked is the
// piecewise-bilinear net of rings 1..R (the cells of the neighbourhood), not the limit map
// itself (see docs/analysis.md): regular = every cell's four corner triangles turn the same way
// as every other cell's (so each bilinear cell has a Jacobian of one sign, the same for all);
// injective = regular and the outer boundary polygon simple, which for a local homeomorphism of
// a disk means one-to-one.
#include <complex>
#include <string>
#include <vector>

#include "nurbsub/analysis/subdivision_matrix.hpp"

namespace nurbsub {

struct CharacteristicMap {
  std::vector<std::complex<double>> points;  // per neighbourhood row; the centre at 0
  std::vector<std::vector<int>> cells;       // corner rows, in the mesh's orientation
  std::vector<int> boundary;                 // the outer ring, in order
  bool regular = false, injective = false;
  int orientation = 0;  // +1 / -1: the common sign of the cells' Jacobians (0: mixed)
};
CharacteristicMap characteristic_map(const SubdivisionMatrix& m);

// The checks alone, on points, cells and boundary as given (sets regular, injective,
// orientation): for nets made elsewhere, and for tests.
void check_characteristic_net(CharacteristicMap& cm);

}  // namespace nurbsub
