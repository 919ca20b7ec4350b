#pragma once
// The subdivision matrix around an isolated extraordinary vertex (odd degree) or extraordinary
// face (even degree, the uniform dual scheme), read off the quad path (plan_quad_level) by
// position on a closed sector mesh, with the invariance of the neighbourhood checked; its
// Fourier blocks, eigen-structure (lambda, mu0, mu2) and limit stencils. docs/spec/quad-meshes.md
// §3 is the background; docs/analysis.md defines every quantity precisely.
#include <Eigen/Dense>
#include <array>
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub {

// A closed all-quad mesh (topology and uniform knots, interval 1, midpoints) with an isolated
// vertex `ev` of valence n: a spinning top (a cylinder of 2n vertices around, capped at each
// end by a pole of valence n; the cap rings alternate valences 3 and 4) refined linearly
// `spread_levels` times, so that the other extraordinary vertices are 2^spread_levels edges
// from `ev`. n >= 3.
struct SectorMesh {
  PolyTopology topology;
  EdgeKnots knots;
  Index ev = 0;
  int valence = 0;  // boundary: the number of faces (sectors) at ev
  bool boundary = false;
  std::vector<std::array<double, 3>> points;  // a geometric embedding (unit cylinder), for tests
};
SectorMesh sector_mesh(int valence, int spread_levels);

// A half-disc of `faces` (k >= 1) sectors around a boundary vertex `ev` with k + 1 edges: sector
// s lies between edge s and edge s + 1 out of ev, edges 0 and k are boundary edges, and each
// sector is a `rings` x `rings` grid of quads (uniform knots), so that every vertex within
// rings - 1 edges of ev other than ev itself is regular (interior valence 4, boundary 3). The
// embedding is planar: edge e at angle e pi / k (k = 1: the sector spans pi / 2). k = 2 is a
// regular boundary vertex, k = 1 a boundary vertex of two edges (a corner under
// edge-and-corner). rings >= 1.
SectorMesh boundary_sector_mesh(int faces, int rings);

struct SchemeOptions {
  int degree = 3;
  int valence = 5;
  std::shared_ptr<const EvRule> rule;  // null: default_ev_rule(degree)
  // Rings of the neighbourhood; 0: the smallest invariant one, R = (d - 1)/2 for odd d
  // (2 at valence 3 when the rule has a final stage), d/2 - 1 for even d.
  int rings = 0;
  // Set: a boundary vertex with `valence` faces (1 .. 64; k + 1 edges) under this boundary rule
  // (edge-only or edge-and-corner; odd degree), read off the quad path's walls on
  // boundary_sector_mesh; R = (d - 1)/2 by default. Unset: an interior EV of `valence` edges.
  std::optional<BoundaryRule> boundary = std::nullopt;
};

// The vertices around an EV x by position: x itself, then sector by sector (sector k between
// the k-th and (k+1)-th edge out of x, starting at `first` and turning as PolyTopology::rotate),
// positions (i, j) with i = 1..R along the k-th edge, j = 0..R across (position (0, j) of
// sector k is (j, 0) of sector k + 1). Throws InputError when the R-ring is not regular.
std::vector<Index> ev_neighbourhood(const PolyTopology& t, Index first_halfedge, int rings);
// The vertices around an n-gon face by position: sector k is the quadrant at the face's k-th
// corner c_k (corner of halfedge first + k), positions (i, j), i, j = 0..r, (0, 0) = c_k, i
// along the corner's first outward edge (whose face is diagonal to the face), j along the
// second (beside the face's k-th edge).
std::vector<Index> face_neighbourhood(const PolyTopology& t, Index first_halfedge, int rings);
// The vertices around a boundary vertex x with k faces by position: x, sectors 0 .. k - 1 as
// ev_neighbourhood lists them (sector 0 starts at `first_halfedge`, x's outgoing boundary
// halfedge, the one with no twin), then the R points (0, j), j = 1..R, of sector k - 1, which
// lie on edge k. Size 1 + k R (R + 1) + R. Throws InputError when the R-ring is not regular
// (every vertex but x of valence 4, or 3 on the boundary).
std::vector<Index> boundary_neighbourhood(const PolyTopology& t, Index first_halfedge, int rings);

struct SubdivisionMatrix {
  int degree = 3, valence = 5, rings = 1;
  std::string rule;
  bool face_centred = false;  // even degree: around an extraordinary face, no centre point
  // Rows and columns: the centre (odd degree only) at 0, then sector k's positions at
  // centre + k * per_sector + p, position p = (i, j) as `positions` lists them.
  int centre = 1, per_sector = 0;
  std::vector<std::array<int, 2>> positions;
  Eigen::MatrixXd S;
  // The checks made while reading it: largest |row sum - 1|, and the largest weight a
  // neighbourhood row puts outside the neighbourhood (0 up to rounding: invariant).
  double row_sum_error = 0, outside_weight = 0;
  int spread_levels = 0;  // of the sector mesh it was read from
  // Only the rows of the centre and of sector 0 were read (S is (1 + per_sector) x size()):
  // enough for fourier_block and ev_spectrum, by the rotation symmetry; odd degree only.
  bool sector_rows_only = false;
  // Set: the matrix of a boundary vertex with `valence` faces under this rule: no rotation
  // symmetry, and after the sectors come the `rings` points on edge k (boundary_neighbourhood);
  // boundary_spectrum reads it (the Fourier blocks, ev_spectrum, the limit stencil and the
  // characteristic map refuse it).
  std::optional<BoundaryRule> boundary = std::nullopt;
  Index size() const { return S.cols(); }
};

// Reads the matrix off the quad path on sector_mesh(valence, L) with L the smallest spread that
// keeps the neighbourhood invariant (tried upwards); throws InputError when no spread up to 6
// does (more rings than the mesh holds) or the rule refuses.
// sector_rows_only: read only the centre's and sector 0's rows (large neighbourhoods).
SubdivisionMatrix subdivision_matrix(const SchemeOptions& opt, bool sector_rows_only = false);
// The same on a given sector mesh (tests: the mesh the quad path is compared on).
SubdivisionMatrix subdivision_matrix(const SectorMesh& m, const SchemeOptions& opt,
                                     bool sector_rows_only = false);

// The sector rotation as a permutation matrix on the neighbourhood (sector k -> k + 1).
Eigen::MatrixXd rotation_matrix(const SubdivisionMatrix& m);

// Fourier block of frequency k (0 <= k < n): with C_s(p, q) = S(sector 0 position p, sector s
// position q), B_k = sum_s C_s omega^(k s), omega = exp(2 pi i / n); block 0 has the centre in
// front (its row and the column of sums over the sectors). S v = mu v for v = (omega^(k a) u_p)
// iff B_k u = mu u.
Eigen::MatrixXcd fourier_block(const SubdivisionMatrix& m, int k);

struct BlockSpectrum {
  int frequency = 0;
  Eigen::VectorXcd values;   // by decreasing modulus
  Eigen::MatrixXcd vectors;  // right eigenvectors of the block, columns in the same order
};

struct EvSpectrum {
  std::vector<BlockSpectrum> blocks;  // frequencies 0 .. n/2
  // All eigenvalues of S with multiplicity (blocks 0 < k < n/2 count twice, as k and n - k
  // have conjugate blocks), by decreasing modulus.
  std::vector<std::complex<double>> values;
  double lambda = 0;  // leading eigenvalue of block 1 (subdominant)
  // mu0: the largest-modulus eigenvalue of block 0 after the eigenvalue 1 (the constant
  // eigenvector), NaN when block 0 has no second eigenvalue (d = 2). mu2: the leading
  // eigenvalue of block 2 for n >= 4; at n = 3 frequency 2 is frequency -1, so mu2 is block 1's
  // second eigenvalue by modulus.
  double mu0 = 0, mu2 = 0;
  double residual0() const { return lambda * lambda - mu0; }
  double residual2() const { return lambda * lambda - mu2; }
};
EvSpectrum ev_spectrum(const SubdivisionMatrix& m);

// The eigenvalues of a boundary vertex's matrix. Its rows split into the boundary curve's (x
// and the points on edges 0 and k: 2R + 1 rows, which under edge-only and edge-and-corner read
// only each other: the degree-d B-spline curve rule of the boundary polygon, whose eigenvalues are
// 1, 1/2, .., 1/2^(2R) (k = 1 under edge-and-corner: x is a corner and keeps its place)) and the
// interior points' (the rest); the matrix is block lower triangular in that order, so its
// spectrum is the union of the two diagonal blocks'.
struct BoundarySpectrum {
  // Of S, by decreasing modulus: the union of the blocks' (each solved by Eigen's dense solver;
  // where the blocks share an eigenvalue S may have a Jordan block, which a solve of the whole
  // S would split by about 1e-8).
  std::vector<std::complex<double>> values;
  std::vector<std::complex<double>> curve;     // of the boundary curve's block
  std::vector<std::complex<double>> interior;  // of the interior block
  std::vector<Index> curve_rows;               // rows (and columns) of the curve's block, in order
  // Largest weight a curve row puts on an interior point (0: block triangular, as it must be).
  double curve_coupling = 0;
  // The leading (largest-modulus) eigenvalue of the interior block (real part); NaN if empty.
  // It belongs to the eigenvector across the boundary: C1 needs it and the curve's 1/2 to be the
  // subdominant pair.
  double lambda_interior = 0;
  // The largest |imaginary part| among the values.
  double max_imag = 0;
};
BoundarySpectrum boundary_spectrum(const SubdivisionMatrix& m);

// The limit stencil at the centre from the left eigenvector of the eigenvalue 1 (weights sum to
// 1): `centre` (odd degree; 0 for even), `sector[p]` the weight of position p in each sector.
// Tangent stencils from block 1's left eigenvector of lambda: the limit tangents are
// sum t1 P and sum t2 P (full-length vectors over the neighbourhood; defined up to scale).
struct LimitStencil {
  double centre = 0;
  std::vector<double> sector;
  Eigen::VectorXd full;                // over the whole neighbourhood
  Eigen::VectorXd tangent1, tangent2;  // over the whole neighbourhood
};
LimitStencil limit_stencil(const SubdivisionMatrix& m);

}  // namespace nurbsub

namespace nurbsub {

// Limit positions of every vertex of a closed quad (or polygon) mesh with uniform knots (one
// interval everywhere, midpoints) and odd degree, so that a user can put a control mesh on its
// limit surface: the mesh is subdivided by the quad path until every input vertex's
// neighbourhood is regular apart from itself and far enough from other extraordinary points for
// the stencil of its valence to hold (at most 8 levels), then each input vertex gets the limit
// stencil of the matrix of its valence (limit_stencil; valence 4: the tensor product of the
// B-spline's values at the knots). Throws InputError for even degree, non-uniform knots, or
// extraordinary points too close to separate within 8 levels.
struct LimitPositionsOptions {
  int degree = 3;
  std::shared_ptr<const EvRule> rule;  // null: default_ev_rule(degree)
};
std::vector<std::array<double, 3>> limit_positions(const Mesh& mesh, const LimitPositionsOptions& opt);

}  // namespace nurbsub
