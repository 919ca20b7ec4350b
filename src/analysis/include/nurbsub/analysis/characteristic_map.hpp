#pragma once
// The characteristic map of a subdivision matrix: the planar control net given by the real and
// imaginary parts of block 1's eigenvector of lambda, and its checks. characteristic_map checks
// the piecewise-bilinear net of rings 1..R (the cells of the neighbourhood), a proxy;
// characteristic_map_patches (below) checks the map itself (docs/analysis.md). The net's
// checks: regular = every cell's four corner triangles turn the same way as every other cell's
// (so each bilinear cell has a Jacobian of one sign, the same for all); injective = regular and
// the outer boundary polygon simple, which for a local homeomorphism of a disk means one-to-one.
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

// The characteristic map itself (odd degree, uniform knots), not its net: block 1's eigenvector
// of lambda on the neighbourhood of 3m + 2 rings (d = 2m + 1; only sector 0's rows are read),
// evaluated as the regular degree-d tensor B-spline patches of the cells (i, j), i in [a, 2a),
// j in [-2a, 2a), a = m + 1 (the patches whose control points avoid the centre). By the rotation
// symmetry and the self-similarity (one step maps the parameter square of radius 2a onto that of
// radius a), these patches cover the whole punctured disk. regular: the Jacobian has one sign at
// every sample (5 x 5 per patch, corners included); injective: regular, and the image of the
// boundary square of radius 2a (sampled 4 times per unit, over all sectors) is a simple polygon
// winding once around the centre.
struct PatchCheck {
  bool regular = false, injective = false;
  int rings = 0, patches = 0, samples = 0;
  double winding = 0;  // of the sampled boundary around the centre
};
PatchCheck characteristic_map_patches(const SchemeOptions& opt);

}  // namespace nurbsub
